// The camera-IMU calibration estimator (cli/calibrate_imu.hpp: method and contract).
#include "cli/calibrate_imu.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "fusion/imu_clock.hpp"

namespace arreg::cli {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNsPerTick = 1e5;  // SampleTimeFine counts 10 kHz ticks
constexpr int kBiasIterations = 6;

/// The gyro on the frame clock, seconds: piecewise linear through the samples, with its running integral.
class GyroTrack {
 public:
  void add(double tS, const Eigen::Vector3d& w) {
    if (!t_.empty()) {
      if (tS <= t_.back()) return;
      integral_.push_back(integral_.back() + 0.5 * (tS - t_.back()) * (w + w_.back()));
    } else {
      integral_.push_back(Eigen::Vector3d::Zero());
    }
    t_.push_back(tS);
    w_.push_back(w);
  }
  bool covers(double a, double b) const { return !t_.empty() && a >= t_.front() && b <= t_.back(); }
  /// Mean rate over [a, b] (covers(a, b), a < b).
  Eigen::Vector3d mean(double a, double b) const { return (integralAt(b) - integralAt(a)) / (b - a); }
  std::size_t size() const { return t_.size(); }

 private:
  Eigen::Vector3d integralAt(double t) const {
    std::size_t j = std::size_t(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
    j = std::clamp<std::size_t>(j, 1, t_.size() - 1) - 1;
    const double h = t_[j + 1] - t_[j], u = t - t_[j];
    return integral_[j] + u * w_[j] + (u * u / (2.0 * h)) * (w_[j + 1] - w_[j]);
  }
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> w_, integral_;
};

/// One pair of consecutive frames: the interval and the camera's mean rate over it (rad/s, camera frame).
struct VisionRate {
  double aS = 0.0, bS = 0.0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
};

std::vector<VisionRate> visionRates(const ImuRecording& rec, double t0Ns, double maxGapS) {
  std::vector<RecordedFrame> frames = rec.frames;
  std::stable_sort(frames.begin(), frames.end(), [](const auto& x, const auto& y) { return x.frameNs < y.frameNs; });
  std::vector<VisionRate> out;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const RecordedFrame &p = frames[k - 1], &q = frames[k];
    const double dt = double(q.frameNs - p.frameNs) * 1e-9;
    if (dt <= 0.0 || dt > maxGapS || p.pattern != q.pattern) continue;
    const Eigen::AngleAxisd step(Eigen::Matrix3d(q.R * p.R.transpose()));
    VisionRate v;
    v.aS = (double(p.frameNs) - t0Ns) * 1e-9;
    v.bS = (double(q.frameNs) - t0Ns) * 1e-9;
    v.w = -step.angle() / dt * step.axis();
    out.push_back(v);
  }
  return out;
}

/// The samples on the frame clock (seconds from t0Ns) as the firmware's ImuClock puts them with `linkDelayNs`,
/// using the offset it holds after the whole recording. Returns that offset, frame minus device clock, ns.
int64_t gyroTrack(const ImuRecording& rec, uint64_t linkDelayNs, double t0Ns, GyroTrack& track) {
  std::vector<double> deviceNs;
  uint64_t ticks = 0;
  for (std::size_t i = 0; i < rec.samples.size(); ++i) {
    const RecordedSample& s = rec.samples[i];
    ticks = i == 0 ? s.sampleTimeFine : ticks + uint32_t(s.sampleTimeFine - rec.samples[i - 1].sampleTimeFine);
    deviceNs.push_back(double(ticks) * kNsPerTick);
  }
  const int64_t offset = recordedClockOffsetNs(rec, linkDelayNs);
  for (std::size_t i = 0; i < rec.samples.size(); ++i)
    track.add((deviceNs[i] + double(offset) - t0Ns) * 1e-9, rec.samples[i].gyroRadPerS);
  return offset;
}

/// The pairs the gyro covers for every shift in +-maxShiftS.
std::vector<VisionRate> covered(const std::vector<VisionRate>& rates, const GyroTrack& gyro, double maxShiftS) {
  std::vector<VisionRate> out;
  for (const VisionRate& v : rates)
    if (gyro.covers(v.aS - maxShiftS, v.bS + maxShiftS)) out.push_back(v);
  return out;
}

/// Minimum of f on [lo, hi] (unimodal there) to within tol.
double goldenSection(const std::function<double(double)>& f, double lo, double hi, double tol) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > tol) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

struct Fit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
};

double speedMisfit(const std::vector<VisionRate>& pairs, const GyroTrack& gyro, double shiftS) {
  double sum = 0.0;
  for (const VisionRate& v : pairs) {
    const double d = v.w.norm() - gyro.mean(v.aS - shiftS, v.bS - shiftS).norm();
    sum += d * d;
  }
  return sum / double(pairs.size());
}

double vectorMisfit(const std::vector<VisionRate>& pairs, const GyroTrack& gyro, const Fit& fit, double shiftS) {
  double sum = 0.0;
  for (const VisionRate& v : pairs)
    sum += (v.w - fit.R * (gyro.mean(v.aS - shiftS, v.bS - shiftS) - fit.bias)).squaredNorm();
  return sum / double(pairs.size());
}

/// Kabsch: the rotation R minimising sum |R a_k - b_k|^2.
Eigen::Matrix3d kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) H += a[k] * b[k].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

/// Rotation (from the fast pairs) and bias (from every pair), alternated, at time shift shiftS.
Fit fitRotation(const std::vector<VisionRate>& pairs, const GyroTrack& gyro, double shiftS, double minSpeed) {
  std::vector<Eigen::Vector3d> g, w;
  for (const VisionRate& v : pairs) {
    g.push_back(gyro.mean(v.aS - shiftS, v.bS - shiftS));
    w.push_back(v.w);
  }
  Fit fit;
  for (int it = 0; it < kBiasIterations; ++it) {
    std::vector<Eigen::Vector3d> a, b;
    for (std::size_t k = 0; k < g.size(); ++k)
      if (w[k].norm() >= minSpeed) a.push_back(g[k] - fit.bias), b.push_back(w[k]);
    fit.R = kabsch(a, b);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < g.size(); ++k) sum += g[k] - fit.R.transpose() * w[k];
    fit.bias = sum / double(g.size());
  }
  return fit;
}

/// The shift minimising the speed misfit: a scan in steps of `stepS`, then a golden section around the best.
double scanShift(const std::vector<VisionRate>& pairs, const GyroTrack& gyro, double maxShiftS) {
  constexpr double kStepS = 5e-4;
  double best = 0.0, bestCost = INFINITY;
  for (double d = -maxShiftS; d <= maxShiftS; d += kStepS) {
    const double c = speedMisfit(pairs, gyro, d);
    if (c < bestCost) best = d, bestCost = c;
  }
  auto f = [&](double d) { return speedMisfit(pairs, gyro, d); };
  return goldenSection(f, std::max(-maxShiftS, best - kStepS), std::min(maxShiftS, best + kStepS), 1e-7);
}

}  // namespace

Eigen::Vector3d yprDegFromRotation(const Eigen::Matrix3d& R) {
  // R = Ry(a) Rx(b) Rz(c): row 1 is (cb sc, cb cc, -sb); column 2 is (sa cb, -sb, ca cb).
  const double pitch = std::asin(std::clamp(-R(1, 2), -1.0, 1.0));
  const double yaw = std::atan2(R(0, 2), R(2, 2));
  const double roll = std::atan2(R(1, 0), R(1, 1));
  return Eigen::Vector3d(yaw, pitch, roll) * kRadToDeg;
}

int64_t recordedClockOffsetNs(const ImuRecording& rec, uint64_t linkDelayNs) {
  fusion::ImuClock clock;
  clock.configure(linkDelayNs);
  for (const RecordedSample& s : rec.samples) {
    imu::ImuSample sample;
    sample.arrivalNs = s.arrivalNs;
    sample.sampleTimeFine = s.sampleTimeFine;
    sample.fields = imu::ImuSample::kHasSampleTimeFine;
    (void)clock.sampleTimeNs(sample);
  }
  return clock.offsetNs();
}

bool calibrateImu(const ImuRecording& rec, const ImuCalibrationOptions& opt, ImuCalibration& out, std::string& error) {
  if (rec.frames.size() < 3 || rec.samples.size() < 3) {
    error = "too few frames or IMU samples";
    return false;
  }
  out.configuredLinkDelayUs = opt.linkDelayUs >= 0.0 ? opt.linkDelayUs : rec.haveConfig ? rec.linkDelayUs : 0.0;
  const double t0Ns = double(rec.frames.front().frameNs);
  GyroTrack gyro;
  const int64_t offsetNs = gyroTrack(rec, uint64_t(std::llround(out.configuredLinkDelayUs * 1e3)), t0Ns, gyro);
  const double maxShiftS = opt.maxShiftMs * 1e-3;
  const std::vector<VisionRate> pairs = covered(visionRates(rec, t0Ns, opt.maxFrameGapMs * 1e-3), gyro, maxShiftS);
  const double minSpeed = opt.minSpeedDps / kRadToDeg;
  const int fast =
      int(std::count_if(pairs.begin(), pairs.end(), [&](const auto& v) { return v.w.norm() >= minSpeed; }));
  if (fast < 10) {
    error = "too little motion: " + std::to_string(fast) + " frame pairs faster than the speed threshold (10 needed)";
    return false;
  }
  double shift = scanShift(pairs, gyro, maxShiftS);
  Fit fit = fitRotation(pairs, gyro, shift, minSpeed);
  for (int round = 0; round < 2; ++round) {
    auto f = [&](double d) { return vectorMisfit(pairs, gyro, fit, d); };
    shift = goldenSection(f, shift - 2e-3, shift + 2e-3, 1e-7);
    fit = fitRotation(pairs, gyro, shift, minSpeed);
  }
  double sum = 0.0;
  for (const VisionRate& v : pairs)
    if (v.w.norm() >= minSpeed) sum += (v.w - fit.R * (gyro.mean(v.aS - shift, v.bS - shift) - fit.bias)).squaredNorm();
  out.cameraFromImu = fit.R;
  out.yprDeg = yprDegFromRotation(fit.R);
  out.shiftUs = shift * 1e6;
  out.linkDelayUs = out.configuredLinkDelayUs - out.shiftUs;
  out.clockOffsetUs = double(offsetNs) * 1e-3 + out.shiftUs;
  out.gyroBiasDps = fit.bias * kRadToDeg;
  out.residualRmsDps = std::sqrt(sum / fast) * kRadToDeg;
  out.pairs = int(pairs.size());
  out.rotationPairs = fast;
  return true;
}

std::string calibrationJson(const ImuCalibration& c) {
  char buf[1024];
  const Eigen::Matrix3d& R = c.cameraFromImu;
  std::snprintf(buf, sizeof buf,
                "{\"camera_from_imu\": [[%.9f, %.9f, %.9f], [%.9f, %.9f, %.9f], [%.9f, %.9f, %.9f]],\n"
                " \"imu_link_delay_us\": %.0f,\n"
                " \"calibration\": {\"camera_from_imu_ypr_deg\": [%.4f, %.4f, %.4f], \"time_shift_us\": %.1f,"
                " \"configured_link_delay_us\": %.1f, \"clock_offset_us\": %.1f, \"gyro_bias_dps\": [%.4f, %.4f, %.4f],"
                " \"residual_rms_dps\": %.3f, \"pairs\": %d, \"rotation_pairs\": %d}}\n",
                R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2),
                std::max(0.0, c.linkDelayUs), c.yprDeg.x(), c.yprDeg.y(), c.yprDeg.z(), c.shiftUs,
                c.configuredLinkDelayUs, c.clockOffsetUs, c.gyroBiasDps.x(), c.gyroBiasDps.y(), c.gyroBiasDps.z(),
                c.residualRmsDps, c.pairs, c.rotationPairs);
  return buf;
}

}  // namespace arreg::cli
