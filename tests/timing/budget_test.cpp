// Timing-budget verification: every stage of the frame path, on typical frames and on worst-case inputs built to
// hit each capacity of limits.hpp, counted in instructions by callgrind (deterministic: the same binary and input
// give the same count) and checked against tests/timing/budgets.json (derived in docs/timing_budget.md). Each
// test also checks that its worst case really hit the capacity it is about, so the count shows what the
// capacity bounds. A stage over its design budget fails, unless the file gives it a today_ceiling (its measured
// worst + 10 %: still a failure above that; budgets.json sets none); ARREG_TIMING_STRICT=1 ignores the ceilings,
// ARREG_TIMING_BUDGET_SCALE scales every budget (both show the tests failing). The frame budget's
// bounds of the labelling and the refinement are checked against their counts on every frame. The inertial path
// (one IMU sample, a frame's prediction, a burst filling one drain) has its own budgets, derived to fit its share
// of the frame period.
#include <gtest/gtest.h>

#include <cstdio>

#include "budget_file.hpp"
#include "callgrind_run.hpp"
#include "core/limits.hpp"
#include "core/work_model.hpp"
#include "fusion/gyro_predictor.hpp"

namespace arreg::timing {
namespace {

class TimingBudget : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(loadBudgets(budgets_, error)) << error;
  }

  /// Runs the probe on `scenario` and checks every stage count against its budget.
  ProbeRun measure(const std::string& scenario) {
    ProbeRun run = runUnderCallgrind(ARREG_VALGRIND, ARREG_TIMING_PROBE, scenario);
    EXPECT_EQ(run.exitCode, 0) << run.error;
    EXPECT_FALSE(run.counts.empty()) << "no callgrind dumps from " << scenario;
    for (const auto& [frame, stages] : run.counts) {
      uint64_t vision = 0, pool = 0;
      for (const auto& [stage, count] : stages) {
        check(frame, stage, count);
        for (const std::string& s : budgets_.groups["vision"]) vision += s == stage ? count : 0;
        for (const std::string& s : budgets_.groups["pool"]) pool += s == stage ? count : 0;
      }
      if (frame.rfind("loop.", 0) == 0) check(frame, "vision", vision);
      if (pool != 0) check(frame, "pool", pool);
      expectWithinBound(run, frame, stages, "labelling", "labelling_bound");
      expectWithinBound(run, frame, stages, "refinement", "refinement_bound");
    }
    return run;
  }

  /// The frame budget's bounds (core/limits.hpp labellingWorkBound, refinementWorkBound) are upper bounds of the
  /// counts: the pool is shared by what they charge, so a count above its bound could overrun the frame.
  static void expectWithinBound(const ProbeRun& run, const std::string& frame,
                                const std::map<std::string, uint64_t>& stages, const std::string& stage,
                                const std::string& boundFact) {
    const auto s = stages.find(stage);
    const long bound = run.fact(frame, boundFact);
    if (s == stages.end() || bound < 0) return;
    std::printf("%-22s %-11s %11llu instr  bound %11ld  %s\n", frame.c_str(), stage.c_str(),
                (unsigned long long)s->second, bound, long(s->second) <= bound ? "ok" : "OVER ITS BOUND");
    EXPECT_LE(long(s->second), bound) << frame << ": " << stage << " above the frame budget's bound of it";
  }

  void check(const std::string& frame, const std::string& stage, uint64_t count) {
    const auto b = budgets_.stages.find(stage);
    if (b == budgets_.stages.end()) {
      ADD_FAILURE() << frame << ": stage '" << stage << "' has no budget in " << budgetPath();
      return;
    }
    const StageBudget& budget = b->second;
    const double cycles = double(count) * budgets_.cpi;
    const double boardUs = cycles / budgets_.clockHz * 1e6;
    const bool over = double(count) > budget.instructions;
    const bool allowed = over && !budgets_.strict && budget.todayCeiling && double(count) <= *budget.todayCeiling;
    std::printf("%-22s %-11s %11llu instr  budget %10.0f  board %11.0f cycles %8.1f us  %s\n", frame.c_str(),
                stage.c_str(), (unsigned long long)count, budget.instructions, cycles, boardUs,
                !over     ? "ok"
                : allowed ? "OVER DESIGN BUDGET (allowed: today_ceiling)"
                          : "OVER BUDGET");
    if (over && !allowed) {
      ADD_FAILURE() << frame << ": " << stage << " counted " << count << " instructions, budget " << budget.instructions
                    << (budget.todayCeiling && !budgets_.strict
                            ? " and today's ceiling " + std::to_string(uint64_t(*budget.todayCeiling))
                            : std::string());
    }
  }

  Budgets budgets_;
};

TEST_F(TimingBudget, FileDerivesTheVisionShareOfTheFramePeriod) {
  // a quarter of one core's frame period: 1.2e9 / 60 / 4 = 5.0 M cycles, in instructions at the file's CPI
  // (ARREG_TIMING_BUDGET_SCALE scales the budgets, not the frame period: compare unscaled)
  const double cycles = budgets_.clockHz / budgets_.frameHz * budgets_.visionShare;
  EXPECT_NEAR(budgets_.stages["vision"].instructions / budgets_.scale * budgets_.cpi, cycles, cycles * 1e-6 + 1);
  // the frame budget: the fixed stages, the labelling and refinement pool and the reserved pose attempts fill it
  double fixed = 0;
  for (const std::string& s : budgets_.fixedStages) fixed += budgets_.stages[s].instructions;
  const double pool = budgets_.stages["pool"].instructions, vision = budgets_.stages["vision"].instructions;
  EXPECT_NEAR(fixed + pool + budgets_.poseReserveAttempts * budgets_.poseAttempt, vision, 1.0 * budgets_.scale);
  EXPECT_NEAR(budgets_.stages["pose"].instructions, double(limits::kMaxTargetPoses) * budgets_.poseAttempt, 1.0);
  EXPECT_NEAR(budgets_.stages["pose_attempt"].instructions, budgets_.poseAttempt, 1.0);
  EXPECT_NEAR(budgets_.stages["front_end"].instructions,
              budgets_.stages["threshold"].instructions + budgets_.stages["morphology"].instructions +
                  budgets_.stages["pairing"].instructions + pool,
              1.0);
  // each stage of the pool within it
  EXPECT_LE(budgets_.stages["labelling"].instructions, pool);
  EXPECT_LE(budgets_.stages["refinement"].instructions, pool);
  // the firmware spends the same budget (core/limits.hpp); compared unscaled
  EXPECT_NEAR(budgets_.stages["vision"].instructions / budgets_.scale, double(work::kVisionFrameWork), 1.0);
  EXPECT_NEAR(fixed / budgets_.scale, double(work::kFixedStagesWork), 1.0);
  EXPECT_NEAR(pool / budgets_.scale, double(work::kLabellingRefinementPool), 1.0);
  EXPECT_NEAR(budgets_.poseAttempt / budgets_.scale, double(work::kPoseAttemptWork), 1.0);
  EXPECT_EQ(budgets_.poseReserveAttempts, double(work::kPoseReserveTargets));
}

TEST_F(TimingBudget, TypicalFrames) {
  const ProbeRun run = measure("typical");
  for (int i = 0; i < 3; ++i) {
    const std::string f = "loop.typical" + std::to_string(i);
    EXPECT_GE(run.fact(f, "loop_targets"), 1) << f << ": a typical frame shows its target (pose and overlay run)";
    EXPECT_EQ(run.fact(f, "loop_overlay_capped"), 0) << f << ": kMaxRasterColumnsPerEye holds a typical overlay";
    EXPECT_EQ(run.fact("api.typical" + std::to_string(i), "quad_cap_hit"), 0) << f;
  }
}

TEST_F(TimingBudget, TrackingModeFrames) {
  const ProbeRun run = measure("tracking");
  for (int i = 0; i < 3; ++i) {
    const std::string f = "loop.typical" + std::to_string(i);
    EXPECT_EQ(run.fact(f + "_search2", "loop_tracked"), 0) << f << ": searched in full";
    EXPECT_EQ(run.fact(f + "_tracked", "loop_tracked"), 1) << f << ": tracked";
    EXPECT_EQ(run.fact(f + "_tracked", "loop_seeded"), 1) << f << ": by the seeded tier";
    EXPECT_EQ(run.fact(f + "_tracked", "loop_roi_windows"), 0) << f << ": no window searched";
    EXPECT_GE(run.fact(f + "_tracked", "loop_targets"), 1) << f;
    EXPECT_EQ(run.fact(f + "_wsearch2", "loop_tracked"), 0) << f << ": searched in full";
    EXPECT_EQ(run.fact(f + "_windows", "loop_tracked"), 1) << f << ": processed in the predicted windows only";
    EXPECT_EQ(run.fact(f + "_windows", "loop_seeded"), 0) << f;
    EXPECT_GE(run.fact(f + "_windows", "loop_targets"), 1) << f;
    EXPECT_GT(run.fact(f + "_windows", "loop_roi_windows"), 0) << f;
    EXPECT_LE(run.fact(f + "_windows", "loop_roi_pixels"),
              long(limits::kMaxRoiWindows * limits::kMaxRoiWindowPx * limits::kMaxRoiWindowPx))
        << f << ": the windows' capacity bounds the tracked frame";
  }
}

/// The frame's run budget (limits::labellingRunBudget, the mid-level mask and the bias windows together) bounds the
/// labelling: a frame that needs more stops there, counted, and fails without reaching pairing or refinement.
void expectRunBudgetHit(const ProbeRun& run, const std::string& name) {
  const std::string api = "api." + name, loop = "loop." + name;
  EXPECT_EQ(run.fact(api, "run_budget"), long(limits::labellingRunBudget(640, 480))) << api;
  EXPECT_EQ(run.fact(api, "runs_frame"), run.fact(api, "run_budget")) << api << ": the budget was filled";
  EXPECT_GT(run.fact(api, "run_overflow"), 0) << api;
  EXPECT_EQ(run.fact(api, "label_failures"), 1) << api << ": the frame fails";
  EXPECT_GE(run.fact(loop, "loop_run_overflows"), 1) << loop;
}

TEST_F(TimingBudget, NoiseFillsTheRunBudget) {
  const ProbeRun run = measure("noise");
  expectRunBudgetHit(run, "noise");
  EXPECT_GT(run.fact("api.noise", "components_max"), long(limits::labellingRunBudget(640, 480) / 8))
      << "thousands of specks: a label opened for every few runs";
}

TEST_F(TimingBudget, StripesFillTheRunBudget) {
  const ProbeRun run = measure("stripes");
  expectRunBudgetHit(run, "stripes");
  expectRunBudgetHit(run, "stripes_over");
}

/// Dots open a component for every other run, the costliest runs (kMaxComponents is not reached within the run
/// budget at 640x480; Labelling.ReportsComponentOverflow covers it).
TEST_F(TimingBudget, DotsFillTheRunBudgetWithComponents) {
  const ProbeRun run = measure("dots");
  expectRunBudgetHit(run, "dots");
  EXPECT_GE(run.fact("api.dots", "components_max"), long(limits::labellingRunBudget(640, 480) / 4));
  EXPECT_EQ(run.fact("api.dots", "component_overflow"), 0);
}

/// The bias windows at their capacities (limits::kMaxBiasWindows, kMaxBiasWindowPixels), their labelling filling
/// the rest of the frame's run budget: the labelling stage's costliest runs (small masks, a row's overhead for a
/// few runs each).
TEST_F(TimingBudget, BiasWindowsFillTheirCapacitiesAndTheRunBudget) {
  const ProbeRun run = measure("windows");
  for (const char* f : {"windows", "windows_over"}) {
    const std::string api = std::string("api.") + f;
    EXPECT_EQ(run.fact(api, "bias_windows"), long(limits::kMaxBiasWindows)) << api;
    EXPECT_EQ(run.fact(api, "bias_window_pixels"), long(limits::kMaxBiasWindowPixels)) << api;
    EXPECT_LT(run.fact(api, "runs_max"), long(limits::labellingRunBudget(640, 480)) / 4)
        << api << ": few runs in any one mask";
    expectRunBudgetHit(run, f);
  }
}

TEST_F(TimingBudget, RingsFillTheCandidateAndRecogniserCapacities) {
  const ProbeRun run = measure("rings");
  // pairing's moment-test cap (limits::kMaxPairingShapeTests) ends the search at that many of the 180 CCCs, each
  // a candidate; the spent budget chooses no bias window
  EXPECT_EQ(run.fact("api.rings", "shape_tests_mid"), long(limits::kMaxPairingShapeTests));
  EXPECT_EQ(run.fact("api.rings", "shape_test_cap_hit"), 1);
  EXPECT_EQ(run.fact("api.rings", "candidates_max"), long(limits::kMaxPairingShapeTests));
  EXPECT_GT(run.fact("api.rings", "candidate_overflow"), 0);
  EXPECT_EQ(run.fact("api.rings", "bias_windows"), 0);
  // 48 rings of r2 = 9 px (19 k pixel equivalents each) fit refinementPixelBudget (1.29 M), not what the labelling
  // leaves of the frame budget's pool: the coarse tier (the placing pass only), and the last ones dropped
  const long kept = run.fact("api.rings", "refinement_kept"), dropped = run.fact("api.rings", "refinement_dropped");
  EXPECT_EQ(kept + dropped, long(limits::kMaxPairingShapeTests));
  EXPECT_GT(dropped, 0);
  EXPECT_GT(kept, long(limits::kMaxPairingShapeTests) / 2) << "the coarse tier keeps most";
  EXPECT_LT(run.fact("api.rings", "refinement_precise"), kept);
  EXPECT_EQ(run.fact("api.rings", "cccs"), kept);
  EXPECT_EQ(run.fact("api.rings", "quad_cap_hit"), 1) << "the recogniser's search ended at kMaxQuadTests";
  EXPECT_GE(run.fact("loop.rings", "loop_candidate_overflows"), 1);
}

/// The golden frames with the most work of the 420 the bounds were fitted on: the labelling's and the refinement's
/// counts within their bounds (measure), and the frame budget refines every candidate in full.
TEST_F(TimingBudget, BusiestGoldenFramesFitTheFrameBudget) {
  const ProbeRun run = measure("busiest");
  int frames = 0;
  for (const auto& [frame, stages] : run.counts) {
    ++frames;
    EXPECT_EQ(run.fact(frame, "refinement_dropped"), 0) << frame;
    EXPECT_EQ(run.fact(frame, "refinement_precise"), run.fact(frame, "refinement_kept")) << frame << ": all precise";
    EXPECT_GE(run.fact(frame, "pose_attempts"), 1) << frame;
  }
  EXPECT_EQ(frames, 8);
}

/// The same frames refined by the coarse tier only (the placing pass): its bound holds too.
TEST_F(TimingBudget, CoarseTierFitsItsBound) {
  const ProbeRun run = measure("busiest_coarse");
  for (const auto& [frame, stages] : run.counts) EXPECT_GT(run.fact(frame, "refinement_kept"), 0) << frame;
}

TEST_F(TimingBudget, RecogniserCapsBoundItsSearch) {
  const ProbeRun run = measure("recogniser");
  for (const char* f : {"lattice", "rows"}) {
    EXPECT_EQ(run.fact(f, "quad_cap_hit"), 1) << f << ": the search ends at kMaxQuadTests";
    EXPECT_EQ(run.fact(f, "quads_tested"), long(limits::kMaxQuadTests) + 1) << f;
  }
  EXPECT_GT(run.fact("lattice", "cccs_dropped"), 0);
}

TEST_F(TimingBudget, PoseOfEveryTargetAFrameHolds) {
  const ProbeRun run = measure("pose");
  EXPECT_EQ(run.fact("pose_full", "pose_targets"), long(limits::kMaxTargetPoses));
  EXPECT_GT(run.fact("pose_full", "pose_iterations"), long(limits::kMaxTargetPoses) * 2 * 4) << "long refinements";
  // each attempt on its own within work::kPoseAttemptWork (the frame budget's unit), failed ones too
  EXPECT_EQ(run.fact("pose_attempts", "attempts"), long(limits::kMaxTargetPoses) + 2);
  EXPECT_GE(run.fact("pose_attempts", "failed"), 2) << "the two impostors fail their pose check";
}

TEST_F(TimingBudget, OverlayAtEveryCapacity) {
  const ProbeRun run = measure("overlay");
  EXPECT_EQ(run.fact("overlay_full", "overlay_edges"), long(limits::kMaxOverlayEdges));
  EXPECT_EQ(run.fact("overlay_full", "overlay_targets"), long(limits::kMaxDrawnTargets));
  EXPECT_GT(run.fact("overlay_full", "overlay_segments"), long(limits::kMaxOverlayEdges)) << "edges in view";
  EXPECT_GT(run.fact("overlay_full", "overlay_capped_segments"), 0) << "the raster column cap was hit";
}

/// The inertial path's budgets (docs/timing_budget.md, "Inertial prediction"): a burst is what one drain can hand
/// the gyro, kMaxImuSamplesPerRead samples, plus the frame's prediction, and it fits the fusion share of the frame
/// period at the file's CPI. Compared unscaled, as the vision share.
TEST_F(TimingBudget, FusionBudgetsFitTheirShareOfTheFramePeriod) {
  const double sample = budgets_.stages["imu_sample"].instructions / budgets_.scale;
  const double frame = budgets_.stages["fusion_frame"].instructions / budgets_.scale;
  const double burst = budgets_.stages["imu_burst"].instructions / budgets_.scale;
  EXPECT_GT(sample, 0);
  EXPECT_GT(frame, 0);
  EXPECT_NEAR(burst, double(limits::kMaxImuSamplesPerRead) * sample + frame, 1.0);
  const double shareCycles = budgets_.clockHz / budgets_.frameHz * budgets_.fusionShare;
  EXPECT_GT(budgets_.fusionShare, 0);
  EXPECT_LE(burst * budgets_.cpi, shareCycles) << "the worst inertial frame outgrows its share of the frame period";
  // the share lies in the half of the frame period outside the vision and display quarters
  EXPECT_LE(budgets_.fusionShare + 2 * budgets_.visionShare, 1.0);
}

/// One IMU sample (parser, clock, GyroPredictor::add) moving and still (bias learning), on a full history; a
/// frame's prediction (1 + kMaxDrawnTargets motion() calls, kMaxPatterns tracks carried by one more) over the
/// frame loop's spans and over the longest span
/// the predictor accepts; a burst of kMaxImuSamplesPerRead samples in one drain followed by that prediction.
TEST_F(TimingBudget, FusionPerSampleFrameAndBurst) {
  const ProbeRun run = measure("fusion");
  const long history = long(limits::kGyroHistory);
  const long calls = 2 + long(limits::kMaxDrawnTargets) + long(limits::kMaxPatterns);
  for (const char* f : {"imu.moving", "imu.still"}) EXPECT_EQ(run.fact(f, "samples"), 1) << f;
  EXPECT_EQ(run.fact("imu.moving", "gyro_samples"), history) << "onto a full history";
  EXPECT_GT(run.fact("imu.still", "bias_raw"), 0) << "the still sample moved the bias";
  for (const char* f : {"fusion.frame", "fusion.worst", "fusion.burst"}) {
    EXPECT_EQ(run.fact(f, "motions_ok"), calls) << f << ": every call gave a rotation";
    EXPECT_GT(run.fact(f, "turn_raw"), 1 << 20) << f << ": a turning head, not the still head's identity";
  }
  EXPECT_EQ(run.fact("fusion.worst", "gyro_samples"), history);
  // from the oldest sample to the furthest extrapolation: every stretch of the ring
  const long period = 5000000;
  EXPECT_EQ(run.fact("fusion.worst", "span_ns"),
            (history - 1) * period + long(fusion::GyroParams<Q32>{}.maxExtrapolationNs));
  EXPECT_EQ(run.fact("fusion.burst", "samples"), long(limits::kMaxImuSamplesPerRead)) << "one drain's capacity";
  EXPECT_EQ(run.fact("fusion.burst", "output_full"), 0);
  EXPECT_EQ(run.fact("fusion.burst", "samples_dropped"), 0);
  EXPECT_EQ(run.fact("fusion.burst", "rejected"), 0);
  EXPECT_EQ(run.fact("fusion.burst", "gyro_samples"), history);
  // the burst's count is the sum of its parts: at least the samples' and the worst prediction's
  const auto count = [&](const char* f, const char* stage) {
    const auto i = run.counts.find(f);
    return i == run.counts.end() || !i->second.count(stage) ? uint64_t(0) : i->second.at(stage);
  };
  EXPECT_GT(count("fusion.burst", "imu_burst"),
            count("fusion.worst", "fusion_frame") +
                limits::kMaxImuSamplesPerRead * count("imu.moving", "imu_sample") / 2);
}

}  // namespace
}  // namespace arreg::timing
