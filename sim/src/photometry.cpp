#include "sim/render.hpp"
#include "sim/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace arreg::sim {
namespace {

/// Symmetric reflection (edge sample repeated): ... b a | a b c ... ; valid for |overshoot| <= n.
int reflectIndex(int i, int n) {
  if (i < 0) {
    return -i - 1;
  }
  if (i >= n) {
    return 2 * n - 1 - i;
  }
  return i;
}

std::vector<double> gaussianKernel(double sigma, int radius) {
  std::vector<double> k(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    k[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
    sum += k[i + radius];
  }
  for (auto& w : k) {
    w /= sum;
  }
  return k;
}

/// One 1-D pass: count lines of n samples, sample j of line l at data[l * lineStep + j * step].
void blurPass(std::vector<double>& img, const std::vector<double>& k, int radius, int n, int count, std::size_t step,
              std::size_t lineStep) {
  std::vector<double> line(static_cast<std::size_t>(n));
  for (int l = 0; l < count; ++l) {
    const std::size_t base = l * lineStep;
    for (int j = 0; j < n; ++j) {
      line[j] = img[base + j * step];
    }
    for (int j = 0; j < n; ++j) {
      double acc = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        acc += k[i + radius] * line[reflectIndex(j + i, n)];
      }
      img[base + j * step] = acc;
    }
  }
}

/// The vertical pass, row by row so memory is read in order (a strided column walk costs ~15% of a session's time).
/// Each output pixel sums the same products in the same order as blurPass would, so the result is bit-identical.
void columnPass(std::vector<double>& img, const std::vector<double>& k, int radius, int width, int height) {
  const std::vector<double> src = img;
  const std::size_t w = static_cast<std::size_t>(width);
  for (int y = 0; y < height; ++y) {
    double* out = img.data() + static_cast<std::size_t>(y) * w;
    std::fill(out, out + w, 0.0);
    for (int i = -radius; i <= radius; ++i) {
      const double kv = k[i + radius];
      const double* in = src.data() + static_cast<std::size_t>(reflectIndex(y + i, height)) * w;
      for (std::size_t x = 0; x < w; ++x) {
        out[x] += kv * in[x];
      }
    }
  }
}

}  // namespace

void applyIllumination(std::vector<double>& img, int width, int height, const Illumination& illum) {
  const double dir = illum.directionDeg * std::numbers::pi / 180.0;
  const double halfW = width / 2.0;
  const double cornerSq = halfW * halfW + (height / 2.0) * (height / 2.0);
  // Hoisted out of the pixel loop (same values, so the same bits): sincos per pixel costs ~5% of a session's time.
  const double cosDir = std::cos(dir);
  const double sinDir = std::sin(dir);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double dx = x - halfW;
      const double dy = y - height / 2.0;
      double f = 1.0 + illum.gradient * (dx * cosDir + dy * sinDir) / halfW;
      f *= 1.0 - illum.vignette * (dx * dx + dy * dy) / cornerSq;
      img[static_cast<std::size_t>(y) * width + x] *= std::max(0.0, f);
    }
  }
}

void gaussianBlur(std::vector<double>& img, int width, int height, double sigmaPx) {
  if (sigmaPx <= 0.0) {
    return;
  }
  // 4 sigma keeps the truncated tail below 1e-4 of the weight; the reflection needs radius <= side length.
  const int radius = std::min({static_cast<int>(std::ceil(4.0 * sigmaPx)), width, height});
  const std::vector<double> k = gaussianKernel(sigmaPx, radius);
  blurPass(img, k, radius, width, height, 1, static_cast<std::size_t>(width));
  columnPass(img, k, radius, width, height);
}

Image expose(const std::vector<double>& img, int width, int height, const Exposure& exposure, double noiseSigma,
             std::uint64_t noiseSeed) {
  Image out;
  out.width = width;
  out.height = height;
  out.pixels.resize(img.size());
  Rng rng(noiseSeed);
  for (std::size_t i = 0; i < img.size(); ++i) {
    double grey = exposure.gain * 255.0 * img[i] + exposure.offset;
    if (noiseSigma > 0.0) {
      grey += noiseSigma * rng.normal();
    }
    out.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::floor(grey + 0.5), 0.0, 255.0));
  }
  return out;
}

}  // namespace arreg::sim
