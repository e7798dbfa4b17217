#include "sim/session_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace arreg::sim {
namespace {

Pose compose(const Pose& a, const Pose& b) {
  Pose p;
  p.R = a.R * b.R;
  p.t = a.R * b.t + a.t;
  return p;
}

Pose inverse(const Pose& a) {
  Pose p;
  p.R = a.R.transpose();
  p.t = -(p.R * a.t);
  return p;
}

}  // namespace

SessionModel::SessionModel(Scenario scenario) : scenario_(std::move(scenario)) {
  if (scenario_.render.clutterCount > 0) {
    ClutterOptions co;
    co.count = scenario_.render.clutterCount;
    co.seed = scenario_.render.clutterSeed;
    clutter_ = makeClutter(scenario_.camera.width, scenario_.camera.height, {}, co);
  }
}

Pose SessionModel::cameraFromObject(std::size_t object, double tS) const {
  const Pose worldFromCamera = scenario_.head.at(tS);
  const Pose worldFromPc = scenario_.pc.at(tS);
  const Pose pcFromObject = scenario_.objects[object].poseInPc.at(tS);
  return compose(inverse(worldFromCamera), compose(worldFromPc, pcFromObject));
}

bool SessionModel::visible(std::size_t object, double tS) const {
  const ObjectSpec& o = scenario_.objects[object];
  return tS >= o.visibleFromS && tS < o.visibleUntilS;
}

Scene SessionModel::sceneAt(double tS, std::vector<int>* plateObject) const {
  Scene scene;
  scene.albedos = scenario_.render.albedos;
  scene.texture = scenario_.render.texture;
  scene.clutter = clutter_;
  if (plateObject != nullptr) plateObject->clear();
  for (std::size_t i = 0; i < scenario_.objects.size(); ++i) {
    if (!visible(i, tS)) continue;
    const ObjectSpec& o = scenario_.objects[i];
    Plate plate;
    plate.pose = cameraFromObject(i, tS);
    plate.ccc = scenario_.ccc;
    const TargetPattern* p = scenario_.pattern(o.patternId);
    plate.whiteCccsMm.assign(p->pointsMm.begin(), p->pointsMm.end());
    plate.blackCccsMm = o.fiducialsMm;
    scene.plates.push_back(std::move(plate));
    if (plateObject != nullptr) plateObject->push_back(int(i));
  }
  return scene;
}

std::uint64_t SessionModel::noiseSeed(int k) const {
  // One noise sequence per frame, decorrelated by mixing the frame index into the seed.
  return scenario_.seed * 0x9E3779B97F4A7C15ull + std::uint64_t(k) * 0xBF58476D1CE4E5B9ull + 1;
}

RenderResult SessionModel::renderFrame(int k) const {
  const double tS = double(scenario_.frameTimeNs(k)) * 1e-9;
  RenderOptions o = scenario_.render.options;
  o.noiseSeed = noiseSeed(k);
  return render(scenario_.camera, sceneAt(tS), o);
}

Image SessionModel::renderImage(int k, LinearCache& cache) const {
  const double tS = double(scenario_.frameTimeNs(k)) * 1e-9;
  std::vector<int> objects;
  const Scene scene = sceneAt(tS, &objects);
  bool same = cache.valid && objects == cache.objects;
  for (std::size_t i = 0; same && i < scene.plates.size(); ++i)
    same = scene.plates[i].pose.R == cache.poses[i].R && scene.plates[i].pose.t == cache.poses[i].t;
  const CameraModel& cam = scenario_.camera;
  const RenderOptions& o = scenario_.render.options;
  if (!same) {
    // The same steps as sim::render(), so the bytes are the same.
    cache.linear = renderAlbedo(cam, scene, o.supersample);
    applyIllumination(cache.linear, cam.width, cam.height, o.illumination);
    gaussianBlur(cache.linear, cam.width, cam.height, o.blurSigmaPx);
    cache.objects = objects;
    cache.poses.clear();
    for (const Plate& p : scene.plates) cache.poses.push_back(p.pose);
    cache.valid = true;
  }
  return expose(cache.linear, cam.width, cam.height, o.exposure, o.noiseSigma, noiseSeed(k));
}

bool SessionModel::occluded(const Scene& scene, int plate, const Eigen::Vector3d& pointCam) const {
  for (int j = 0; j < int(scene.plates.size()); ++j) {
    if (j == plate) continue;
    const Plate& other = scene.plates[std::size_t(j)];
    const Eigen::Vector3d n = other.pose.R.col(2);
    const double denom = n.dot(pointCam);
    if (std::abs(denom) < 1e-12) continue;
    // The ray lambda * pointCam meets the other plate's plane at lambda = n.t / n.X; nearer when 0 < lambda < 1.
    const double lambda = n.dot(other.pose.t) / denom;
    if (lambda <= 0.0 || lambda >= 1.0) continue;
    const Eigen::Vector3d hitModel = other.pose.R.transpose() * (lambda * pointCam - other.pose.t);
    const PlateRect rect = plateRect(other);
    if (hitModel.x() >= rect.minMm.x() && hitModel.x() <= rect.maxMm.x() && hitModel.y() >= rect.minMm.y() &&
        hitModel.y() <= rect.maxMm.y())
      return true;
  }
  return false;
}

FrameTruth SessionModel::truthAt(double tS, double stillUntilS) const {
  FrameTruth ft;
  ft.tS = tS;
  ft.still = stillAt(tS, stillUntilS);
  ft.objects.resize(scenario_.objects.size());
  std::vector<int> plateObject;
  const Scene scene = sceneAt(tS, &plateObject);
  const std::vector<CccTruth> cccs = computeTruth(scenario_.camera, scene);
  for (std::size_t i = 0; i < scenario_.objects.size(); ++i) {
    ft.objects[i].cameraFromObject = cameraFromObject(i, tS);
    ft.objects[i].visible = visible(i, tS);
  }
  for (int p = 0; p < int(scene.plates.size()); ++p) {
    const Plate& plate = scene.plates[std::size_t(p)];
    bool full = true;
    for (const CccTruth& c : cccs)
      if (c.plateIndex == p && c.white && !c.fullyInFrame) full = false;
    // Occlusion by nearer plates: 16 samples on each white CCC's outer circle.
    for (std::size_t w = 0; w < plate.whiteCccsMm.size() && full; ++w) {
      for (int s = 0; s < 16 && full; ++s) {
        const double a = 2.0 * std::numbers::pi * s / 16.0;
        const Eigen::Vector2d m =
            plate.whiteCccsMm[w] + plate.ccc.outerRadiusMm * Eigen::Vector2d(std::cos(a), std::sin(a));
        if (occluded(scene, p, plate.pose.apply(m))) full = false;
      }
    }
    ft.objects[std::size_t(plateObject[std::size_t(p)])].fullyInView = full;
  }
  return ft;
}

bool SessionModel::stillAt(double tS, double untilS) const {
  const double t0 = tS - scenario_.stillWindowS;
  if (t0 < 0.0) return false;
  tS = std::max(tS, untilS);
  if (!scenario_.head.stillOver(t0, tS) || !scenario_.pc.stillOver(t0, tS)) return false;
  for (std::size_t i = 0; i < scenario_.objects.size(); ++i) {
    // A part that appears or disappears in the window changes the view too.
    const ObjectSpec& o = scenario_.objects[i];
    if ((o.visibleFromS > t0 && o.visibleFromS <= tS) || (o.visibleUntilS > t0 && o.visibleUntilS <= tS)) return false;
    if (visible(i, tS) && !o.poseInPc.stillOver(t0, tS)) return false;
  }
  return true;
}

}  // namespace arreg::sim
