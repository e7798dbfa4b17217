#pragma once
/// @file firmware_setup.hpp
/// Turns a scenario into what the firmware is configured with at init on the board: camera intrinsics, the target
/// model, the overlay models (built with firmware/overlay's builders from the scenario's primitives) and the stereo
/// calibration, all in fixed point. Host side.
#include <memory>
#include <string>

#include "app/frame_loop.hpp"
#include "core/geometry.hpp"
#include "overlay/pc_models.hpp"
#include "sim/scenario.hpp"

namespace arreg::session {

/// Nearest Q31.32 to d.
Q32 toQ32(double d);
double toDouble(Q32 q);

struct FirmwareSetup {
  TargetModel target;
  overlay::OverlayLibrary overlays;
  app::FrameLoopConfig loop;
};

/// Fills `out` (loop.target and loop.overlays point into it, so it must not move afterwards). False with a
/// message when an overlay primitive does not build (unknown glyph, too many vertices) or the display is invalid.
bool buildFirmwareSetup(const sim::Scenario& scenario, FirmwareSetup& out, std::string& error);

}  // namespace arreg::session
