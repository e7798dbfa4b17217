#pragma once
/// @file pictures.hpp
/// The session's pictures (host side, double): the camera view with the overlays drawn in at the estimated pose
/// (the paper's Figure 8a), the view through each eyepiece (scene rendered from the eye, dimmed as by the
/// see-through optics, plus the eye's display buffer in green: Figures 7b, 8b), the raw display buffers, and the
/// GIF frames. RGB images are width * height * 3 bytes.
#include <cstdint>
#include <vector>

#include "core/image_view.hpp"
#include "overlay/eye.hpp"
#include "overlay/model.hpp"
#include "sim/session_model.hpp"

namespace arreg::session {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// One overlay model at a pose (camera_T_object).
struct PosedModel {
  const overlay::OverlayModel* model = nullptr;
  sim::Pose cameraFromObject;
};

/// Grey camera frame with the models' edges drawn in green through the camera model (with its distortion).
RgbImage cameraViewWithOverlays(ConstGreyView frame, const sim::CameraModel& cam,
                                const std::vector<PosedModel>& models);

/// What one eye sees through the HMD at time tS: the scene (true poses) rendered through the eye's display pinhole
/// at 60% brightness, plus the display buffer in green.
RgbImage seeThroughView(const sim::SessionModel& world, double tS, const overlay::EyeCalibration& eye,
                        ConstGreyView displayBuffer);

/// A display buffer as green on black.
RgbImage displayView(ConstGreyView displayBuffer);

/// One GIF frame: camera view with overlays | left display | right display, each box-filtered down by `scale`,
/// as palette indices of gifPalette() (0..127 grey, 128..255 green ramp).
std::vector<std::uint8_t> gifFrame(const RgbImage& camera, ConstGreyView left, ConstGreyView right, int scale,
                                   int& width, int& height);

/// Draws a segment (any endpoints; clipped to the view first) into `layer` with the overlay rasteriser.
void drawClipped(GreyView layer, double x0, double y0, double x1, double y1, std::uint8_t intensity);

}  // namespace arreg::session
