// Per-target cost of pattern recognition and pose (design goal: both together under 20 us per target, host).
#include <benchmark/benchmark.h>

#include "app/target_pipeline.hpp"
#include "pose_reference.hpp"

namespace arreg {
namespace {

struct Scene {
  test::DCamera cam;
  TargetModel model;
  StaticVector<vision::Ccc, 32> cccs;
  std::array<target::TargetMatch, 2> matches;
  Scene(int clutter, bool distortion) {
    test::fillDefaultModel(model);
    if (distortion) cam.k1 = -0.25, cam.k2 = 0.08, cam.p1 = 0.0008;
    std::mt19937_64 rng(99);
    test::DPose a = test::randomPose(rng, 900, 1200, 40, 0.05), b = test::randomPose(rng, 900, 1200, 40, 0.05);
    a.t.x() -= 0.14 * a.t.z();
    b.t.x() += 0.14 * b.t.z();
    test::appendPatternCccs(cam, a, model.patterns[0], cccs, &rng, 0.05);
    test::appendPatternCccs(cam, b, model.patterns[1], cccs, &rng, 0.05);
    std::uniform_real_distribution<double> ux(0, 640), uy(0, 480), ur(3, 14);
    for (int i = 0; i < clutter; ++i) {
      const double r = ur(rng);
      (void)cccs.push_back(test::makeCcc(ux(rng), uy(rng), r, r / 2, 90));
    }
    matches[0] = test::matchFromPixels(test::projectPattern(cam, a, model.patterns[0], &rng, 0.05), 0);
    matches[1] = test::matchFromPixels(test::projectPattern(cam, b, model.patterns[1], &rng, 0.05), 1);
  }
};

/// Recognition of a frame with two targets (A and B) and `clutter` extra white CCCs; time per target.
void BM_Recognise(benchmark::State& state) {
  const Scene s(int(state.range(0)), false);
  target::Recogniser rec;
  StaticVector<target::TargetMatch, limits::kMaxTargets> out;
  for (auto _ : state) {
    (void)rec.run(s.cccs, s.model, out);
    benchmark::DoNotOptimize(out.data());
  }
  if (out.size() != 2) state.SkipWithError("expected two targets");
  state.SetItemsProcessed(int64_t(state.iterations()) * 2);
  state.counters["us_per_target"] =
      benchmark::Counter(double(state.iterations()) * 2, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Recognise)->Arg(0)->Arg(6)->Arg(14)->Unit(benchmark::kMicrosecond);

/// Pose of one target: undistortion (when range(0)), HYH, flip, two LM refinements.
void BM_Pose(benchmark::State& state) {
  const Scene s(0, state.range(0) != 0);
  const CameraIntrinsics ci = s.cam.toFixed();
  pose::PoseEstimator est;
  pose::TargetPose p;
  std::size_t i = 0;
  for (auto _ : state) {
    const bool ok = est.run(s.matches[i++ & 1], s.model, ci, p).isOk();
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(p);
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_Pose)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// The app pipeline on the two-target frame with 6 clutter CCCs: recognition plus both poses.
void BM_Pipeline(benchmark::State& state) {
  const Scene s(6, false);
  const CameraIntrinsics ci = s.cam.toFixed();
  target::Recogniser rec;
  pose::PoseEstimator est;
  StaticVector<target::TargetMatch, limits::kMaxTargets> matches;
  StaticVector<pose::TargetPose, limits::kMaxTargetPoses> poses;
  app::TargetPipelineReport report;
  for (auto _ : state) {
    (void)app::runTargetPipeline(s.cccs, s.model, ci, rec, est, matches, poses, report);
    benchmark::DoNotOptimize(poses.data());
  }
  if (poses.size() != 2) state.SkipWithError("expected two poses");
  state.SetItemsProcessed(int64_t(state.iterations()) * 2);
  state.counters["us_per_target"] =
      benchmark::Counter(double(state.iterations()) * 2, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Pipeline)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace arreg
