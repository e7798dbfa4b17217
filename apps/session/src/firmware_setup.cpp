#include "session/firmware_setup.hpp"

#include <cmath>
#include <numbers>

#include "overlay/model.hpp"

namespace arreg::session {

Q32 toQ32(double d) { return Q32::fromRaw(int64_t(std::llround(d * 4294967296.0))); }
double toDouble(Q32 q) { return double(q.raw()) / 4294967296.0; }

namespace {

overlay::Vec3 v3(const Eigen::Vector3d& p) { return {toQ32(p.x()), toQ32(p.y()), toQ32(p.z())}; }

Status<overlay::OverlayError> buildPrimitive(overlay::OverlayModel& m, const sim::OverlayPrimitiveSpec& p) {
  using K = sim::OverlayPrimitiveSpec::Kind;
  switch (p.kind) {
    case K::kLine: return overlay::addLine(m, v3(p.pointsMm[0]), v3(p.pointsMm[1]));
    case K::kArrow: return overlay::addArrow(m, v3(p.pointsMm[0]), v3(p.pointsMm[1]), toQ32(p.sizeMm));
    case K::kOutline: {
      std::vector<overlay::Vec3> pts;
      for (const auto& q : p.pointsMm) pts.push_back(v3(q));
      return overlay::addOutline(m, pts);
    }
    case K::kRectangle: return overlay::addRectangle(m, v3(p.pointsMm[0]), toQ32(p.sizeMm), toQ32(p.size2Mm));
    case K::kCircle: return overlay::addCircle(m, v3(p.pointsMm[0]), toQ32(p.sizeMm), p.sides);
    case K::kLabel: {
      overlay::LabelPlacement where;
      where.originMm = v3(p.pointsMm[0]);
      where.heightMm = toQ32(p.sizeMm);
      return overlay::addLabel(m, p.text, where);
    }
  }
  return overlay::OverlayError::kDegenerate;
}

bool buildOverlays(const sim::Scenario& s, FirmwareSetup& out, std::string& error) {
  out.overlays.count = 0;
  for (const sim::ObjectSpec& o : s.objects) {
    if (o.overlay.empty() || out.overlays.find(o.patternId) != nullptr) continue;
    if (out.overlays.count == out.overlays.models.size()) {
      error = "too many overlay models";
      return false;
    }
    overlay::OverlayModel& m = out.overlays.models[out.overlays.count];
    m.reset(o.patternId);
    for (std::size_t i = 0; i < o.overlay.size(); ++i) {
      if (!buildPrimitive(m, o.overlay[i])) {
        error = "object " + o.name + ": overlay primitive " + std::to_string(i) + " does not build";
        return false;
      }
    }
    ++out.overlays.count;
  }
  return true;
}

void buildTarget(const sim::Scenario& s, TargetModel& t) {
  t.ccc.innerRadiusMm = toQ32(s.ccc.innerRadiusMm);
  t.ccc.outerRadiusMm = toQ32(s.ccc.outerRadiusMm);
  t.patterns.clear();
  for (const sim::TargetPattern& p : s.patterns) {
    PatternModel pm;
    for (std::size_t i = 0; i < p.id.size() && i + 1 < pm.id.size(); ++i) pm.id[i] = p.id[i];
    for (std::size_t i = 0; i < 5; ++i) pm.pointsMm[i] = {toQ32(p.pointsMm[i].x()), toQ32(p.pointsMm[i].y())};
    (void)t.patterns.push_back(pm);
  }
  t.fiducialsMm.clear();
  for (const sim::ObjectSpec& o : s.objects)
    for (const auto& f : o.fiducialsMm) (void)t.fiducialsMm.push_back({toQ32(f.x()), toQ32(f.y())});
}

/// The IMU mounting and link delay the firmware is configured with (the scenario's `imu.firmware`).
void configureImu(const sim::ImuFirmwareSpec& fw, app::FrameLoopConfig& c) {
  c.gyro.cameraFromImu = fusion::identity3<Q32>();
  if (!fw.cameraFromImuYprDeg.isZero(0.0)) {
    const Eigen::Matrix3d r = sim::rotationFromYpr(fw.cameraFromImuYprDeg);
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) c.gyro.cameraFromImu[i][j] = toQ32(r(int(i), int(j)));
  }
  c.imuLinkDelayNs = uint64_t(std::llround(fw.linkDelayUs * 1e3));
}

}  // namespace

bool buildFirmwareSetup(const sim::Scenario& s, FirmwareSetup& out, std::string& error) {
  buildTarget(s, out.target);
  if (!buildOverlays(s, out, error)) return false;
  app::FrameLoopConfig& c = out.loop;
  const sim::CameraModel& cam = s.camera;
  c.camera.width = cam.width;
  c.camera.height = cam.height;
  c.camera.fx = toQ32(cam.fx);
  c.camera.fy = toQ32(cam.fy);
  c.camera.cx = toQ32(cam.cx);
  c.camera.cy = toQ32(cam.cy);
  c.camera.k1 = toQ32(cam.k1);
  c.camera.k2 = toQ32(cam.k2);
  c.camera.p1 = toQ32(cam.p1);
  c.camera.p2 = toQ32(cam.p2);
  c.camera.k3 = toQ32(cam.k3);
  c.target = &out.target;
  c.overlays = &out.overlays;
  overlay::DisplayParams dp;
  dp.width = s.display.width;
  dp.height = s.display.height;
  // 30 degrees exactly: the overlay module's exact tan(15 deg); otherwise the nearest Q32.
  dp.tanHalfFovX =
      s.display.fovDeg == 30.0 ? overlay::tan15Deg() : toQ32(std::tan(s.display.fovDeg * std::numbers::pi / 360.0));
  overlay::HeadModel head;
  head.ipdMm = toQ32(s.display.ipdMm);
  head.cameraOffsetMm = v3(s.display.cameraOffsetMm);
  // eye_R_cam maps the camera's forward axis to (0, sin a, cos a) in the eye frame (y down): tilted down by a.
  const Eigen::Matrix3d tilt = sim::rotationFromYpr(Eigen::Vector3d(0.0, -s.display.cameraTiltDownDeg, 0.0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) head.eyeFromCameraR.at(i, j) = toQ32(tilt(i, j));
  const Result<overlay::StereoCalibration, overlay::OverlayError> st = overlay::makeStereo(head, dp);
  if (!st) {
    error = "display: invalid size, field of view or IPD";
    return false;
  }
  c.stereo = st.value();
  c.displayLatencyNs = uint64_t(std::llround(s.display.latencyFrames * 1e9 / s.frameRateHz));
  configureImu(s.imu.firmware, c);
  return true;
}

}  // namespace arreg::session
