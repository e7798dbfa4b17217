// Area-averaged albedo rendering. Every pixel's footprint on each plate is bounded from the rays through its four
// corners; pixels whose footprint crosses no edge (plate border, circle edge, clutter edge) take one sample, the
// others take supersample^2 samples, each undistorted to an exact ray.
#include "sim/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace arreg::sim {
namespace {

enum class Cover { Outside, Inside, Mixed };

/// Per-plate data for the pixel loop: plane, rectangle, circles, and the model points of all pixel corners.
struct PlateCache {
  const Plate* plate = nullptr;
  PlateRect rect;
  Eigen::Vector3d normal;                 // plate normal in the camera frame
  double offset = 0.0;                    // normal . t
  std::vector<Eigen::Vector2d> cornerMm;  // (W+1) x (H+1) pixel-corner rays hit on the plane, mm
  std::vector<std::uint8_t> cornerValid;  // hit in front of the camera
  std::vector<std::pair<Eigen::Vector2d, std::vector<double>>> edges;  // circle centre, its edge radii
};

/// Intersects the ray (xn, 1) with the plate plane; false if parallel or behind the camera.
bool hitPlane(const PlateCache& pc, const Eigen::Vector2d& xn, Eigen::Vector2d& modelMm, double& depth) {
  const Eigen::Vector3d dir(xn.x(), xn.y(), 1.0);
  const double denom = pc.normal.dot(dir);
  if (std::abs(denom) < 1e-12) {
    return false;
  }
  depth = pc.offset / denom;  // z of the hit, since dir.z = 1
  if (depth <= 1e-6) {
    return false;
  }
  const Eigen::Vector3d m = pc.plate->pose.R.transpose() * (depth * dir - pc.plate->pose.t);
  modelMm = m.head<2>();
  return true;
}

PlateCache makeCache(const Plate& plate, const std::vector<Eigen::Vector2d>& cornerRays) {
  PlateCache pc;
  pc.plate = &plate;
  pc.rect = plateRect(plate);
  pc.normal = plate.pose.R.col(2);
  pc.offset = pc.normal.dot(plate.pose.t);
  pc.cornerMm.resize(cornerRays.size());
  pc.cornerValid.resize(cornerRays.size());
  for (std::size_t i = 0; i < cornerRays.size(); ++i) {
    double depth = 0.0;
    pc.cornerValid[i] = hitPlane(pc, cornerRays[i], pc.cornerMm[i], depth) ? 1 : 0;
  }
  const CccSpec& c = plate.ccc;
  for (const auto& w : plate.whiteCccsMm) {
    pc.edges.push_back({w, {c.innerRadiusMm, c.outerRadiusMm}});
  }
  for (const auto& b : plate.blackCccsMm) {
    pc.edges.push_back({b, {c.innerRadiusMm, c.outerRadiusMm, blackSurroundRadiusMm(c)}});
  }
  return pc;
}

/// Classifies a pixel footprint (corner indices idx) against one plate.
Cover classify(const PlateCache& pc, const std::array<std::size_t, 4>& idx, Eigen::Vector2d& centreMm) {
  int valid = 0;
  for (auto i : idx) {
    valid += pc.cornerValid[i];
  }
  if (valid == 0) {
    return Cover::Outside;
  }
  if (valid < 4) {
    return Cover::Mixed;
  }
  centreMm = 0.25 * (pc.cornerMm[idx[0]] + pc.cornerMm[idx[1]] + pc.cornerMm[idx[2]] + pc.cornerMm[idx[3]]);
  double rho = 0.0;
  for (auto i : idx) {
    rho = std::max(rho, (pc.cornerMm[i] - centreMm).norm());
  }
  rho = rho * 1.05 + 1e-9;  // the footprint is a slightly curved quad; 5 % covers the sag of its sides
  const Eigen::Vector2d& lo = pc.rect.minMm;
  const Eigen::Vector2d& hi = pc.rect.maxMm;
  if (centreMm.x() + rho < lo.x() || centreMm.y() + rho < lo.y() || centreMm.x() - rho > hi.x() ||
      centreMm.y() - rho > hi.y()) {
    return Cover::Outside;
  }
  if (centreMm.x() - rho < lo.x() || centreMm.y() - rho < lo.y() || centreMm.x() + rho > hi.x() ||
      centreMm.y() + rho > hi.y()) {
    return Cover::Mixed;
  }
  for (const auto& [c, radii] : pc.edges) {
    const double d = (centreMm - c).norm();
    if (d - radii.back() > rho) {
      continue;
    }
    for (double r : radii) {
      if (std::abs(d - r) <= rho) {
        return Cover::Mixed;
      }
    }
  }
  return Cover::Inside;
}

/// Background texture and clutter at image point px.
double backgroundAt(const Scene& scene, const std::array<Eigen::Vector3d, 3>& waves, const Eigen::Vector2d& px) {
  double value = scene.albedos.background;
  if (scene.texture.amplitude != 0.0) {
    double sum = 0.0;
    for (const auto& w : waves) {
      sum += std::sin(w.x() * px.x() + w.y() * px.y() + w.z());
    }
    value *= 1.0 + scene.texture.amplitude * sum / 3.0;
  }
  for (const auto& s : scene.clutter) {
    if (const auto a = clutterAlbedoAt(s, px)) {
      value = *a;
    }
  }
  return value;
}

std::array<Eigen::Vector3d, 3> textureWaves(const BackgroundTexture& tex) {
  Rng rng(tex.seed);
  std::array<Eigen::Vector3d, 3> waves;
  for (auto& w : waves) {
    const double k = 2.0 * std::numbers::pi / rng.uniform(60.0, 200.0);
    const double dir = rng.uniform(0.0, 2.0 * std::numbers::pi);
    w = {k * std::cos(dir), k * std::sin(dir), rng.uniform(0.0, 2.0 * std::numbers::pi)};
  }
  return waves;
}

struct Context {
  const CameraModel& cam;
  const Scene& scene;
  std::vector<PlateCache> plates;
  std::array<Eigen::Vector3d, 3> waves;
};

/// Albedo seen along the exact ray through image point px: nearest plate in front, else background.
double sampleAt(const Context& ctx, const Eigen::Vector2d& px) {
  const Eigen::Vector2d xn = ctx.cam.undistortPixel(px);
  double bestDepth = std::numeric_limits<double>::infinity();
  double value = 0.0;
  for (const auto& pc : ctx.plates) {
    Eigen::Vector2d m;
    double depth = 0.0;
    if (hitPlane(pc, xn, m, depth) && depth < bestDepth) {
      if (const auto a = plateAlbedoAt(*pc.plate, pc.rect, m, ctx.scene.albedos)) {
        bestDepth = depth;
        value = *a;
      }
    }
  }
  return std::isfinite(bestDepth) ? value : backgroundAt(ctx.scene, ctx.waves, px);
}

double supersamplePixel(const Context& ctx, int u, int v, int s) {
  double sum = 0.0;
  for (int j = 0; j < s; ++j) {
    for (int i = 0; i < s; ++i) {
      sum += sampleAt(ctx, {u - 0.5 + (i + (j + 0.5) / s) / s, v - 0.5 + (j + (i + 0.5) / s) / s});
    }
  }
  return sum / (s * s);
}

double renderPixel(const Context& ctx, int u, int v, int s) {
  const std::size_t stride = static_cast<std::size_t>(ctx.cam.width) + 1;
  const std::size_t i0 = static_cast<std::size_t>(v) * stride + u;
  const std::array<std::size_t, 4> idx = {i0, i0 + 1, i0 + stride, i0 + stride + 1};
  const PlateCache* inside = nullptr;
  Eigen::Vector2d insideMm;
  for (const auto& pc : ctx.plates) {
    Eigen::Vector2d centreMm;
    const Cover cover = classify(pc, idx, centreMm);
    if (cover == Cover::Mixed || (cover == Cover::Inside && inside != nullptr)) {
      return supersamplePixel(ctx, u, v, s);  // an edge, or two plates overlapping here
    }
    if (cover == Cover::Inside) {
      inside = &pc;
      insideMm = centreMm;
    }
  }
  if (inside != nullptr) {
    return *plateAlbedoAt(*inside->plate, inside->rect, insideMm, ctx.scene.albedos);
  }
  const Eigen::Vector2d px(u, v);
  constexpr double kHalfDiagonalPx = 0.7072;  // sqrt(2) / 2, rounded up
  for (const auto& c : ctx.scene.clutter) {
    if (clutterEdgeNear(c, px, kHalfDiagonalPx)) {
      return supersamplePixel(ctx, u, v, s);
    }
  }
  return backgroundAt(ctx.scene, ctx.waves, px);
}

}  // namespace

std::vector<double> renderAlbedo(const CameraModel& cam, const Scene& scene, int supersample, bool adaptive) {
  const int s = std::max(1, supersample);
  std::vector<Eigen::Vector2d> cornerRays;
  cornerRays.reserve(static_cast<std::size_t>(cam.width + 1) * (cam.height + 1));
  for (int v = 0; v <= cam.height; ++v) {
    for (int u = 0; u <= cam.width; ++u) {
      cornerRays.push_back(cam.undistortPixel({u - 0.5, v - 0.5}));
    }
  }
  Context ctx{cam, scene, {}, textureWaves(scene.texture)};
  for (const auto& plate : scene.plates) {
    ctx.plates.push_back(makeCache(plate, cornerRays));
  }
  std::vector<double> img(static_cast<std::size_t>(cam.width) * cam.height);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      img[static_cast<std::size_t>(v) * cam.width + u] =
          adaptive ? renderPixel(ctx, u, v, s) : supersamplePixel(ctx, u, v, s);
    }
  }
  return img;
}

RenderResult render(const CameraModel& cam, const Scene& scene, const RenderOptions& options) {
  std::vector<double> img = renderAlbedo(cam, scene, options.supersample);
  applyIllumination(img, cam.width, cam.height, options.illumination);
  gaussianBlur(img, cam.width, cam.height, options.blurSigmaPx);
  RenderResult out;
  out.image = expose(img, cam.width, cam.height, options.exposure, options.noiseSigma, options.noiseSeed);
  out.cccs = computeTruth(cam, scene);
  for (const auto& p : scene.plates) {
    out.platePoses.push_back(p.pose);
  }
  return out;
}

}  // namespace arreg::sim
