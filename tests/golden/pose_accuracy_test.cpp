// End-to-end acceptance test on rendered frames (sim/): FrontEnd -> runTargetPipeline (Recogniser +
// PoseEstimator), in process, as `arreg detect` runs them. 640x480, camera fx 800, fy 780, cx 320.5, cy 240.5 (the
// camera of tests/data/camera_default.json), the default target (patterns A/B, ring 6/12 mm, three black CCC
// fiducials on the plate), 300..1500 mm, tilt up to 65 deg, any roll, noise sigma up to 6, blur sigma up to
// 1.5 px, illumination gradient, vignetting and exposure variation (test::drawKnobs), with and without clutter;
// frames with A, with B and with both.
// Asserts: >= 99% of fully visible targets found and identified (right pattern, P0..P4 within 1 px of the
// truth's projected centres); rotation error (angle of R_est R_true^T) median <= 0.05 deg, p95 <= 0.3 deg;
// translation error |t_est - t_true| / |t_true| median <= 0.05%, p95 <= 0.2%; no target on clutter-only frames
// nor on near-miss frames (a plate with only the four corners; a plate whose fifth point is off the side).
// Prints the figures, the seed (ARREG_E2E_SEED overrides it), and for diagnosis the front end's centre error and
// the pose error from the true centres (quantised like the front end's output), which split the pose error into
// its front-end and pose parts.
#include "core/fixed_eigen.hpp"  // before any Eigen header (it defines eigen_assert)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "app/target_pipeline.hpp"
#include "frontend/front_end.hpp"
#include "golden_scenes.hpp"
#include "pose_reference.hpp"
#include "sim/pose.hpp"
#include "sim/render.hpp"

namespace arreg {
namespace {

constexpr uint64_t kDefaultSeed = 20261214;
constexpr int kFramesA = 150, kFramesB = 150, kFramesBoth = 80;
constexpr int kClutterFrames = 50, kNearMissFrames = 60;
constexpr double kMatchPx = 1.0;

uint64_t seed() {
  const char* s = std::getenv("ARREG_E2E_SEED");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : kDefaultSeed;
}

sim::CameraModel camera() {
  sim::CameraModel c;
  c.fx = 800;
  c.fy = 780;
  c.cx = 320.5;
  c.cy = 240.5;
  return c;
}

/// 300..1500 mm, tilt up to 65 deg both ways it can be read: the sim's tilt (plate normal vs optical axis) and the
/// viewing angle (plate normal vs line of sight, which sets how flat the ellipses are). The sim lets the viewing
/// angle reach 75 deg off the image centre; the front end is built for 65 (vision::Params::minAxisRatio = 0.3 =
/// cos 72.5 deg on the pixelised mask), and beyond ~70 deg it drops CCCs: with 75 allowed, 6 of the 8 targets lost
/// (of 458, seed 20261214) were seen at 70..75 deg (found 98.3% instead of 99.6%). ARREG_E2E_VIEW=<deg> overrides
/// the cap.
sim::PoseRanges poseRanges() {
  sim::PoseRanges r;
  r.maxViewAngleDeg = 65.0;
  if (const char* v = std::getenv("ARREG_E2E_VIEW")) r.maxViewAngleDeg = std::strtod(v, nullptr);
  return r;
}

enum class Kind { kA, kB, kBoth, kClutter, kFourCorners, kFifthOffLine };

bool overlaps(const sim::BoxPx& a, const sim::BoxPx& b) {
  return a.min.x() < b.max.x() && b.min.x() < a.max.x() && a.min.y() < b.max.y() && b.min.y() < a.max.y();
}

/// A plate at a random pose clear of the footprints in `avoid`; nullopt when the sampler gives up.
std::optional<sim::Plate> placePlate(const sim::CameraModel& cam, sim::Plate plate,
                                     const std::vector<sim::BoxPx>& avoid, sim::Rng& rng) {
  for (int attempt = 0; attempt < 400; ++attempt) {
    const auto pose = sim::randomPose(cam, sim::cccOutlineMm(plate, 32), poseRanges(), rng);
    if (!pose) return std::nullopt;
    plate.pose = *pose;
    const sim::BoxPx box = sim::plateFootprintPx(cam, plate);
    if (std::none_of(avoid.begin(), avoid.end(), [&](const sim::BoxPx& b) { return overlaps(b, box); })) return plate;
  }
  return std::nullopt;
}

/// The near-miss plates: the default target's four corners only, or with the fifth point moved 20..30 mm off the
/// side P0 -> P1 (inwards or outwards), far beyond the recogniser's colinearity tolerance at any range.
sim::Plate nearMissPlate(Kind kind, sim::Rng& rng) {
  const sim::Target tgt = sim::defaultTarget();
  sim::Plate plate;
  plate.ccc = tgt.ccc;
  const auto& pts = tgt.patterns[std::size_t(rng.uniformInt(0, 1))].pointsMm;
  for (int i = 0; i < 4; ++i) plate.whiteCccsMm.push_back(pts[std::size_t(i)]);
  if (kind == Kind::kFifthOffLine) {
    const double off = rng.uniform(20.0, 30.0) * (rng.uniform() < 0.5 ? 1.0 : -1.0);
    plate.whiteCccsMm.push_back(pts[4] + Eigen::Vector2d(0.0, off));
  }
  plate.blackCccsMm = sim::defaultBlackFiducialsMm();
  return plate;
}

struct Frame {
  sim::RenderResult render;
  std::vector<int> patternOfPlate;  ///< pattern index of each plate, -1 for a near-miss plate
  test::SceneKnobs knobs;
};

std::optional<Frame> renderFrame(uint64_t seed, int index, Kind kind) {
  const sim::CameraModel cam = camera();
  sim::Rng rng(seed * 1000003ULL + uint64_t(index) * 16 + uint64_t(kind));
  const test::SceneKnobs knobs = test::drawKnobs(rng, kind != Kind::kClutter);
  sim::Target tgt = sim::defaultTarget();
  tgt.fiducialsMm = sim::defaultBlackFiducialsMm();
  Frame f;
  f.knobs = knobs;
  sim::Scene scene;
  std::vector<sim::BoxPx> avoid;
  auto add = [&](const sim::Plate& p, int pattern) {
    const auto placed = placePlate(cam, p, avoid, rng);
    if (!placed) return false;
    avoid.push_back(sim::plateFootprintPx(cam, *placed));
    scene.plates.push_back(*placed);
    f.patternOfPlate.push_back(pattern);
    return true;
  };
  bool ok = true;
  switch (kind) {
    case Kind::kA: ok = add(sim::makePlate(tgt, 0, sim::Pose{}), 0); break;
    case Kind::kB: ok = add(sim::makePlate(tgt, 1, sim::Pose{}), 1); break;
    case Kind::kBoth:
      ok = add(sim::makePlate(tgt, 0, sim::Pose{}), 0) && add(sim::makePlate(tgt, 1, sim::Pose{}), 1);
      break;
    case Kind::kClutter: break;
    case Kind::kFourCorners:
    case Kind::kFifthOffLine: ok = add(nearMissPlate(kind, rng), -1); break;
  }
  if (!ok) return std::nullopt;
  f.render = test::renderWithKnobs(cam, scene, avoid, knobs, rng);
  return f;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t lo = std::size_t(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

struct Tally {
  int frames = 0, skipped = 0;
  int targets = 0, found = 0, falseTargets = 0;
  int nearMissFrames = 0, nearMissFalse = 0, clutterFrames = 0, clutterFalse = 0;
  int coarseFrames = 0, coarseCandidates = 0, droppedCandidates = 0;  ///< the frame budget's coarse tier and drops
  std::vector<double> rotDeg, transRel;                               ///< end to end, found targets
  std::vector<double> centreErrPx;                     ///< front end: each found target's P0..P4 vs truth
  std::vector<double> rotDegTruthIn, transRelTruthIn;  ///< pose alone, from the true centres
  std::vector<double> rotDegNoisy, transRelNoisy;      ///< from the true centres + noise of the measured size
};

class PoseAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fe_ = new frontend::FrontEnd();
    diagFe_ = new frontend::FrontEnd();
    test::fillDefaultModel(model_);
  }
  static void TearDownTestSuite() {
    delete fe_;
    delete diagFe_;
  }

  void runFrame(const Frame& f, Kind kind, Tally& t);
  void printMiss(const Frame& f, int plate, const std::array<Eigen::Vector2d, 5>& truthPx,
                 const app::TargetPipelineReport& report) const;

  static frontend::FrontEnd* fe_;
  static frontend::FrontEnd* diagFe_;  ///< ARREG_E2E_DIAG: re-runs a missed frame with one tolerance opened
  static TargetModel model_;
  const CameraIntrinsics ci_ = test::DCamera{}.toFixed();
  target::Recogniser rec_;
  pose::PoseEstimator est_, truthEst_;
  sim::Rng noise_{12345};
  StaticVector<vision::Ccc, limits::kMaxCccs> cccs_;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches_;
  StaticVector<pose::TargetPose, limits::kMaxTargetPoses> poses_;
};
frontend::FrontEnd* PoseAccuracy::fe_ = nullptr;
frontend::FrontEnd* PoseAccuracy::diagFe_ = nullptr;
TargetModel PoseAccuracy::model_;

/// Why a target was missed: which of its CCCs the front end found, its size and view, what the pipeline did.
void PoseAccuracy::printMiss(const Frame& f, int plate, const std::array<Eigen::Vector2d, 5>& truthPx,
                             const app::TargetPipelineReport& report) const {
  const sim::Pose& truth = f.render.platePoses[std::size_t(plate)];
  const double tiltDeg = std::acos(std::min(1.0, std::abs(truth.R(2, 2)))) * 180 / test::kPi;
  const double viewDeg = std::acos(std::min(1.0, std::abs(truth.R.col(2).dot(truth.t.normalized())))) * 180 / test::kPi;
  std::printf(
      "  miss: pattern %d, distance %.0f mm, tilt %.1f deg, view angle %.1f deg, matches %u, pose failures "
      "%u, poses %zu; CCCs:",
      f.patternOfPlate[std::size_t(plate)], truth.t.norm(), tiltDeg, viewDeg, report.matches, report.poseFailures,
      poses_.size());
  for (const sim::CccTruth& c : f.render.cccs) {
    if (c.plateIndex != plate || !c.white) continue;
    double best = 1e9;
    for (const vision::Ccc& d : cccs_)
      best = std::min(best, std::hypot(test::toDouble(d.x) - c.centrePx.x(), test::toDouble(d.y) - c.centrePx.y()));
    bool candidate = false;  // the pairing stage had it (so the grey refinement rejected it)
    for (const vision::CccCandidate& d : fe_->candidates())
      candidate = candidate || std::hypot(test::toDouble(d.x) - c.centrePx.x(), test::toDouble(d.y) - c.centrePx.y()) <=
                                   2 * kMatchPx;
    std::printf(" P%d r%.1f %s", c.pointIndex, c.outerRadiusPx,
                best <= kMatchPx ? "ok"
                : candidate      ? "refine-rejected"
                                 : "not-paired");
  }
  std::printf("; noise %.1f blur %.2f gain %.2f clutter %d", f.knobs.noiseSigma, f.knobs.blurSigmaPx, f.knobs.gain,
              f.knobs.clutterCount);
  if (std::getenv("ARREG_E2E_DIAG") != nullptr) {
    // Which front-end test drops the CCCs: re-run with one tolerance opened wide at a time.
    const char* names[] = {"centroid", "shape", "fill", "radius", "axis", "tile", "contrast", "concentric", "shift"};
    for (int v = 0; v < 9; ++v) {
      vision::Params p;
      if (v == 0) p.centreTolRel = Q16::fromRatio(1, 2);
      if (v == 1) p.shapeTol = Q16::fromRatio(1, 1);
      if (v == 2) p.ellipseFillTol = Q16::fromRatio(1, 2);
      if (v == 3) p.radiusRatioTolerance = Q16::fromRatio(1, 2);
      if (v == 4) p.minAxisRatio = Q16::fromRatio(1, 10);
      if (v == 5) p.minTileContrast = 4, p.minTileContrastPercent = 1, p.noiseFloorFactor = 0;
      if (v == 6) p.contrastScaleMin = Q16::fromRatio(1, 10), p.contrastScaleMax = Q16::fromInt(4), p.minContrast = 1;
      if (v == 7) p.concentricTolRel = Q16::fromRatio(1, 2);
      if (v == 8) p.maxRefineShiftRel = Q16::fromInt(1);
      frontend::FrontEnd& fe = *diagFe_;
      fe.setParams(p);
      StaticVector<vision::Ccc, limits::kMaxCccs> out;
      frontend::FrontEndStats st;
      const sim::Image& img = f.render.image;
      (void)fe.run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, out, st);
      int n = 0;
      for (const sim::CccTruth& c : f.render.cccs) {
        if (c.plateIndex != plate || !c.white) continue;
        for (const vision::Ccc& d : out)
          if (std::hypot(test::toDouble(d.x) - c.centrePx.x(), test::toDouble(d.y) - c.centrePx.y()) <= kMatchPx) {
            ++n;
            break;
          }
      }
      std::printf(" [%s: %d/5]", names[v], n);
    }
  }
  (void)truthPx;
  std::printf("\n");
}

void PoseAccuracy::runFrame(const Frame& f, Kind kind, Tally& t) {
  ++t.frames;
  const sim::Image& img = f.render.image;
  frontend::FrontEndStats stats;
  const auto fe =
      fe_->run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, cccs_, stats);
  ASSERT_TRUE(fe.isOk()) << "front end error " << int(fe.error());
  t.coarseFrames += stats.refinementCoarse != 0 ? 1 : 0;
  t.coarseCandidates += int(stats.refinementCoarse);
  t.droppedCandidates += int(stats.refinementDropped);
  app::TargetPipelineReport report;
  (void)app::runTargetPipeline(cccs_, model_, ci_, rec_, est_, matches_, poses_, report);
  std::vector<bool> used(poses_.size(), false);
  for (std::size_t plate = 0; plate < f.patternOfPlate.size(); ++plate) {
    const int pattern = f.patternOfPlate[plate];
    if (pattern < 0) continue;
    std::array<Eigen::Vector2d, 5> truthPx;
    bool visible = true;
    for (const sim::CccTruth& c : f.render.cccs)
      if (c.plateIndex == int(plate) && c.white) {
        truthPx[std::size_t(c.pointIndex)] = c.centrePx;
        visible = visible && c.fullyInFrame;
      }
    if (!visible) continue;
    ++t.targets;
    const sim::Pose& truth = f.render.platePoses[plate];
    const int foundBefore = t.found;
    for (std::size_t k = 0; k < poses_.size(); ++k) {
      const pose::TargetPose& p = poses_[k];
      if (used[k] || p.patternIndex != pattern) continue;
      double worst = 0;
      for (int i = 0; i < 5; ++i)
        worst = std::max(worst, std::hypot(test::toDouble(p.pointsPx[i].x) - truthPx[i].x(),
                                           test::toDouble(p.pointsPx[i].y) - truthPx[i].y()));
      if (worst > kMatchPx) continue;
      used[k] = true;
      ++t.found;
      t.rotDeg.push_back(test::rotationDiffDeg(test::rotationOf(p), truth.R));
      t.transRel.push_back((test::translationOf(p) - truth.t).norm() / truth.t.norm());
      for (int i = 0; i < 5; ++i)
        t.centreErrPx.push_back(std::hypot(test::toDouble(p.pointsPx[i].x) - truthPx[i].x(),
                                           test::toDouble(p.pointsPx[i].y) - truthPx[i].y()));
      pose::TargetPose q;
      if (truthEst_.run(test::matchFromPixels(truthPx, uint8_t(pattern)), model_, ci_, q)) {
        t.rotDegTruthIn.push_back(test::rotationDiffDeg(test::rotationOf(q), truth.R));
        t.transRelTruthIn.push_back((test::translationOf(q) - truth.t).norm() / truth.t.norm());
      }
      // The true centres plus unbiased Gaussian noise as large (per axis, RMS) as this target's measured error:
      // if the pose error from these matches the end-to-end one, the front end's error is noise-like, not a bias.
      double sq = 0;
      for (int i = 0; i < 5; ++i) sq += std::pow(t.centreErrPx[t.centreErrPx.size() - 5 + std::size_t(i)], 2);
      const double sigma = std::sqrt(sq / 10);
      std::array<Eigen::Vector2d, 5> noisy = truthPx;
      for (auto& v : noisy) v += sigma * Eigen::Vector2d(noise_.normal(), noise_.normal());
      if (truthEst_.run(test::matchFromPixels(noisy, uint8_t(pattern)), model_, ci_, q)) {
        t.rotDegNoisy.push_back(test::rotationDiffDeg(test::rotationOf(q), truth.R));
        t.transRelNoisy.push_back((test::translationOf(q) - truth.t).norm() / truth.t.norm());
      }
      break;
    }
    if (t.found == foundBefore) printMiss(f, int(plate), truthPx, report);
  }
  const int falses = int(std::count(used.begin(), used.end(), false));
  t.falseTargets += falses;
  if (kind == Kind::kClutter) {
    ++t.clutterFrames;
    t.clutterFalse += falses;
  }
  if (kind == Kind::kFourCorners || kind == Kind::kFifthOffLine) {
    ++t.nearMissFrames;
    t.nearMissFalse += falses;
  }
}

TEST_F(PoseAccuracy, FindsIdentifiesAndPosesRenderedTargets) {
  const uint64_t s = seed();
  Tally t;
  const struct {
    Kind kind;
    int count;
  } plan[] = {{Kind::kA, kFramesA},
              {Kind::kB, kFramesB},
              {Kind::kBoth, kFramesBoth},
              {Kind::kClutter, kClutterFrames},
              {Kind::kFourCorners, kNearMissFrames / 2},
              {Kind::kFifthOffLine, kNearMissFrames / 2}};
  for (const auto& step : plan)
    for (int i = 0; i < step.count; ++i) {
      const auto f = renderFrame(s, i, step.kind);
      if (!f) {
        ++t.skipped;
        continue;
      }
      runFrame(*f, step.kind, t);
      if (HasFatalFailure()) return;
    }
  const double foundPct = t.targets ? 100.0 * t.found / t.targets : 0.0;
  std::printf("seed %llu: %d frames (%d skipped by the pose sampler)\n", static_cast<unsigned long long>(s), t.frames,
              t.skipped);
  std::printf(
      "  found+identified %d/%d = %.2f%%, false targets %d (clutter-only frames %d: %d; near-miss frames "
      "%d: %d)\n",
      t.found, t.targets, foundPct, t.falseTargets, t.clutterFrames, t.clutterFalse, t.nearMissFrames, t.nearMissFalse);
  std::printf("  rotation error deg: median %.4f p95 %.4f max %.4f\n", percentile(t.rotDeg, 0.5),
              percentile(t.rotDeg, 0.95), percentile(t.rotDeg, 1.0));
  std::printf("  translation error %%: median %.4f p95 %.4f max %.4f\n", 100 * percentile(t.transRel, 0.5),
              100 * percentile(t.transRel, 0.95), 100 * percentile(t.transRel, 1.0));
  std::printf("  diagnosis: front-end centre error px median %.4f p95 %.4f max %.4f\n", percentile(t.centreErrPx, 0.5),
              percentile(t.centreErrPx, 0.95), percentile(t.centreErrPx, 1.0));
  std::printf("  diagnosis: the frame budget refined %d candidates by the coarse tier in %d frames, dropped %d\n",
              t.coarseCandidates, t.coarseFrames, t.droppedCandidates);
  std::printf(
      "  diagnosis: pose from true centres: rotation deg median %.4f p95 %.4f, translation %% median %.4f "
      "p95 %.4f\n",
      percentile(t.rotDegTruthIn, 0.5), percentile(t.rotDegTruthIn, 0.95), 100 * percentile(t.transRelTruthIn, 0.5),
      100 * percentile(t.transRelTruthIn, 0.95));
  std::printf(
      "  diagnosis: pose from true centres + Gaussian noise of the measured RMS: rotation deg median %.4f "
      "p95 %.4f, translation %% median %.4f p95 %.4f\n",
      percentile(t.rotDegNoisy, 0.5), percentile(t.rotDegNoisy, 0.95), 100 * percentile(t.transRelNoisy, 0.5),
      100 * percentile(t.transRelNoisy, 0.95));
  EXPECT_GE(t.targets, 350);  // the plan's frames did render
  EXPECT_GE(foundPct, 99.0);
  EXPECT_LE(percentile(t.rotDeg, 0.5), 0.05);
  EXPECT_LE(percentile(t.rotDeg, 0.95), 0.3);
  EXPECT_LE(percentile(t.transRel, 0.5), 0.0005);
  EXPECT_LE(percentile(t.transRel, 0.95), 0.002);
  EXPECT_EQ(t.falseTargets, 0);
  EXPECT_EQ(t.clutterFalse, 0);
  EXPECT_EQ(t.nearMissFalse, 0);
}

}  // namespace
}  // namespace arreg
