#include "session/pictures.hpp"

#include <algorithm>
#include <cmath>

#include "overlay/raster_stage.hpp"
#include "session/firmware_setup.hpp"

namespace arreg::session {
namespace {

/// Liang-Barsky clip of a segment to [lo, hi] x [lo, hiY].
bool clip(double& x0, double& y0, double& x1, double& y1, double xMax, double yMax) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 + 0.5, xMax - x0, y0 + 0.5, yMax - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
    if (t0 > t1) return false;
  }
  const double nx0 = x0 + t0 * dx, ny0 = y0 + t0 * dy, nx1 = x0 + t1 * dx, ny1 = y0 + t1 * dy;
  x0 = nx0;
  y0 = ny0;
  x1 = nx1;
  y1 = ny1;
  return true;
}

Eigen::Vector3d toVector(const overlay::Vec3& v) { return {toDouble(v.x), toDouble(v.y), toDouble(v.z)}; }

std::uint8_t clamp8(double v) { return std::uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

}  // namespace

void drawClipped(GreyView layer, double x0, double y0, double x1, double y1, std::uint8_t intensity) {
  if (!clip(x0, y0, x1, y1, layer.width - 0.5, layer.height - 0.5)) return;
  overlay::Segment2 s;
  s.x0 = Q16::fromRaw(int32_t(std::lround(x0 * 65536.0)));
  s.y0 = Q16::fromRaw(int32_t(std::lround(y0 * 65536.0)));
  s.x1 = Q16::fromRaw(int32_t(std::lround(x1 * 65536.0)));
  s.y1 = Q16::fromRaw(int32_t(std::lround(y1 * 65536.0)));
  overlay::drawSegment(layer, s, intensity);
}

RgbImage cameraViewWithOverlays(ConstGreyView frame, const sim::CameraModel& cam,
                                const std::vector<PosedModel>& models) {
  std::vector<std::uint8_t> layerPx(std::size_t(frame.width) * std::size_t(frame.height), 0);
  GreyView layer{layerPx.data(), frame.width, frame.height, frame.width};
  for (const PosedModel& pm : models) {
    if (pm.model == nullptr) continue;
    const auto& verts = pm.model->verticesMm();
    for (const overlay::Edge& e : pm.model->edges()) {
      const Eigen::Vector3d a = pm.cameraFromObject.R * toVector(verts[e.a]) + pm.cameraFromObject.t;
      const Eigen::Vector3d b = pm.cameraFromObject.R * toVector(verts[e.b]) + pm.cameraFromObject.t;
      // Lens distortion bends straight edges: draw each as 8 pieces.
      constexpr int kPieces = 8;
      for (int i = 0; i < kPieces; ++i) {
        const Eigen::Vector3d p = a + (b - a) * (double(i) / kPieces);
        const Eigen::Vector3d q = a + (b - a) * (double(i + 1) / kPieces);
        if (p.z() < 10.0 || q.z() < 10.0) continue;
        const Eigen::Vector2d u = cam.project(p), v = cam.project(q);
        drawClipped(layer, u.x(), u.y(), v.x(), v.y(), 255);
      }
    }
  }
  RgbImage out{frame.width, frame.height, std::vector<std::uint8_t>(layerPx.size() * 3)};
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(frame.width) + std::size_t(x);
      const double a = layerPx[i] / 255.0;
      const double g = frame.at(x, y);
      out.rgb[3 * i] = clamp8(g * (1.0 - a));
      out.rgb[3 * i + 1] = clamp8(g * (1.0 - a) + 255.0 * a);
      out.rgb[3 * i + 2] = clamp8(g * (1.0 - a));
    }
  }
  return out;
}

RgbImage seeThroughView(const sim::SessionModel& world, double tS, const overlay::EyeCalibration& eye,
                        ConstGreyView displayBuffer) {
  sim::CameraModel eyeCam;
  eyeCam.width = eye.display.width;
  eyeCam.height = eye.display.height;
  eyeCam.fx = eyeCam.fy = toDouble(eye.display.focalPx);
  eyeCam.cx = toDouble(eye.display.cx);
  eyeCam.cy = toDouble(eye.display.cy);
  sim::Scene scene = world.sceneAt(tS);
  scene.clutter.clear();  // clutter is drawn in camera image space; it has no place in another view
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = toDouble(eye.eyeFromCamera.r.at(i, j));
  const Eigen::Vector3d t = toVector(eye.eyeFromCamera.tMm);
  for (sim::Plate& p : scene.plates) {
    p.pose.R = r * p.pose.R;
    p.pose.t = r * p.pose.t + t;
  }
  sim::RenderOptions o = world.scenario().render.options;
  o.noiseSigma = 0.0;
  o.supersample = 2;
  const sim::RenderResult rr = sim::render(eyeCam, scene, o);
  RgbImage out{eyeCam.width, eyeCam.height, std::vector<std::uint8_t>(rr.image.pixels.size() * 3)};
  for (std::size_t i = 0; i < rr.image.pixels.size(); ++i) {
    const double g = 0.6 * rr.image.pixels[i];
    const double a = i < std::size_t(displayBuffer.width * displayBuffer.height) ? displayBuffer.data[i] / 255.0 : 0.0;
    out.rgb[3 * i] = clamp8(g);
    out.rgb[3 * i + 1] = clamp8(g + 255.0 * a);  // the display adds light
    out.rgb[3 * i + 2] = clamp8(g);
  }
  return out;
}

RgbImage displayView(ConstGreyView d) {
  RgbImage out{d.width, d.height, std::vector<std::uint8_t>(std::size_t(d.width) * std::size_t(d.height) * 3, 0)};
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x)
      out.rgb[3 * (std::size_t(y) * std::size_t(d.width) + std::size_t(x)) + 1] = d.at(x, y);
  return out;
}

std::vector<std::uint8_t> gifFrame(const RgbImage& camera, ConstGreyView left, ConstGreyView right, int scale,
                                   int& width, int& height) {
  const int cw = camera.width / scale, ch = camera.height / scale;
  const int ew = left.width / scale, eh = left.height / scale;
  width = cw + 2 * ew + 8;
  height = std::max(ch, eh);
  std::vector<std::uint8_t> out(std::size_t(width) * std::size_t(height), 0);
  const double n = double(scale * scale);
  for (int y = 0; y < ch; ++y) {
    for (int x = 0; x < cw; ++x) {
      double r = 0, g = 0;
      for (int j = 0; j < scale; ++j)
        for (int i = 0; i < scale; ++i) {
          const std::size_t k =
              3 * (std::size_t(y * scale + j) * std::size_t(camera.width) + std::size_t(x * scale + i));
          r += camera.rgb[k];
          g += camera.rgb[k + 1];
        }
      r /= n;
      g /= n;
      // Green where the overlay dominates, else grey: 128 + green level / 2, or grey / 2.
      out[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
          g - r > 24.0 ? std::uint8_t(128 + std::min(127.0, g / 2.0)) : std::uint8_t(std::min(127.0, r / 2.0));
    }
  }
  auto eyePanel = [&](ConstGreyView e, int x0) {
    for (int y = 0; y < eh; ++y)
      for (int x = 0; x < ew; ++x) {
        int m = 0;
        for (int j = 0; j < scale; ++j)
          for (int i = 0; i < scale; ++i) m = std::max<int>(m, e.at(x * scale + i, y * scale + j));
        out[std::size_t(y) * std::size_t(width) + std::size_t(x0 + x)] = m > 0 ? std::uint8_t(128 + m / 2) : 8;
      }
  };
  eyePanel(left, cw + 4);
  eyePanel(right, cw + ew + 8);
  return out;
}

}  // namespace arreg::session
