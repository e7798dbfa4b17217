#pragma once
/// @file sim_display.hpp
/// The simulated see-through display: two double-buffered 8-bit eye buffers in memory. present() swaps back and
/// front; the front buffers (what the eyes see) stay readable for the session's output writer until the next
/// present(). Presents are counted and time-stamped on the virtual clock.
#include <array>
#include <cstdint>

#include "core/limits.hpp"
#include "hal/display.hpp"
#include "hal/sim/sim_clock.hpp"

namespace arreg::hal::sim {

class SimDisplay final : public Display {
 public:
  explicit SimDisplay(VirtualClock& clock) : clock_(clock) {}

  /// Sets the per-eye size (init time, before open()); false when larger than limits::kMaxDisplay*.
  [[nodiscard]] bool configure(int eyeWidth, int eyeHeight);

  Status<DisplayError> open() override;
  DisplayInfo info() const override { return DisplayInfo{width_, height_}; }
  GreyView backBuffer(Eye eye) override;
  Status<DisplayError> present() override;
  void close() override { open_ = false; }

  /// The buffer shown to `eye` since the last present() (all zero before the first).
  ConstGreyView frontBuffer(Eye eye) const;
  uint32_t presentCount() const { return presents_; }
  uint64_t lastPresentNs() const { return lastPresentNs_; }

 private:
  static constexpr std::size_t kEyePixels = std::size_t(limits::kMaxDisplayWidth) * limits::kMaxDisplayHeight;
  uint8_t* buffer(int eye, int index) {
    return pixels_.data() + (std::size_t(eye) * 2 + std::size_t(index)) * kEyePixels;
  }
  const uint8_t* buffer(int eye, int index) const {
    return pixels_.data() + (std::size_t(eye) * 2 + std::size_t(index)) * kEyePixels;
  }

  VirtualClock& clock_;
  int width_ = 0;
  int height_ = 0;
  bool open_ = false;
  int back_ = 0;  ///< index (0/1) of the back buffer of both eyes
  uint32_t presents_ = 0;
  uint64_t lastPresentNs_ = 0;
  std::array<uint8_t, kEyePixels * 4> pixels_{};  ///< [eye][buffer] planes
};

}  // namespace arreg::hal::sim
