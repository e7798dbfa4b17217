#pragma once
/// @file gif_writer.hpp
/// Animated GIF output through giflib (Debian libgif-dev): a fixed 256-colour palette, frames of palette
/// indices, a per-frame delay, looping forever.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace arreg::session {

class GifWriter {
 public:
  using Palette = std::array<std::array<std::uint8_t, 3>, 256>;
  GifWriter() = default;
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  bool open(const std::string& path, int width, int height, const Palette& palette);
  /// `indices` holds width * height palette indices, row-major; delay in 1/100 s.
  bool addFrame(const std::vector<std::uint8_t>& indices, int delayCs);
  bool close();
  int frames() const { return frames_; }

 private:
  void* gif_ = nullptr;  ///< GifFileType*
  int width_ = 0;
  int height_ = 0;
  int frames_ = 0;
};

}  // namespace arreg::session
