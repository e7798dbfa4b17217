// timing_probe SCENARIO [REPEATS]: runs the firmware's stages on one scenario's inputs (probe_scenes.hpp).
// Under `valgrind --tool=callgrind --instr-atstart=no` every stage is one callgrind dump named "<frame>:<stage>"
// (tests/timing/budget_test.cpp parses them against tests/timing/budgets.json); run natively it prints the median
// microseconds of each stage over REPEATS runs ("time <frame>:<stage> <us>"). Either way it prints what the stages
// saw ("fact <frame> <key> <value>"): sizes and overflow counters, so a test can check a capacity was hit.
#include <cstdlib>
#include <cstring>

#include "core/work_model.hpp"
#include "fusion_probe.hpp"
#include "pose_reference.hpp"
#include "probe_rig.hpp"
#include "probe_scenes.hpp"

namespace arreg::timing {

void StageRig::vision(Marks& marks, const std::string& frame, const test::TestImage& img) {
  const vision::LumaView luma = vision::LumaView::grey(img.cview());
  marks.section(frame + ":threshold", [&] {
    (void)vision::run(vision::ThresholdInput{luma, &params, !params.biasWindows}, threshold);
  });
  marks.section(frame + ":morphology", [&] {
    (void)vision::run(vision::MorphologyInput{&threshold.mask, &params}, morphology);
  });
  merge.clear();
  std::size_t maxRuns = 0, maxComponents = 0, maxCandidates = 0;
  long long runOverflow = 0, componentOverflow = 0, candidateOverflow = 0, labelFailures = 0;
  bool labelled = false;
  const uint32_t runBudget = limits::labellingRunBudget(img.width, img.height);
  labelling.runs.resetOverflow();  // the counters of this frame
  labelling.components.resetOverflow();
  marks.section(frame + ":labelling.mid", [&] {
    runs.reset(img.width, img.height);  // as frontend::FrontEnd: one budget for the mask and the windows (each repeat)
    labelled = runs.label(morphology.mask, labelling).isOk();
  });
  maxRuns = labelling.runs.size();
  maxComponents = labelling.components.size();
  runOverflow += labelling.runs.overflowCount();
  componentOverflow += labelling.components.overflowCount();
  labelFailures += labelled ? 0 : 1;  // the front end ends the frame here: the labelling output is unusable
  if (labelled) {
    marks.section(frame + ":pairing.mid", [&] {
      (void)vision::run(vision::PairingInput{&labelling, &morphology.mask, &params, true, true}, pairing);
      shapeTestsLeft = limits::kMaxPairingShapeTests - pairing.shapeTests;
      momentWorkLeft = limits::kMaxPairingMomentWork - std::min(limits::kMaxPairingMomentWork, pairing.momentWork);
      (void)vision::run(vision::CandidateMergeInput{&pairing.candidates, &params}, merge);
    });
    maxCandidates = pairing.candidates.size();
    // a full candidate list or the spent moment-test budget: either way the search was cut short
    candidateOverflow += pairing.candidates.overflowCount() + (pairing.shapeTestCapHit ? 1 : 0);
    fact(frame, "shape_tests_mid", pairing.shapeTests);
    fact(frame, "moment_work_mid", pairing.momentWork);
    fact(frame, "shape_test_cap_hit", pairing.shapeTestCapHit ? 1 : 0);
  }
  if (labelled && threshold.kindBiased) {
    marks.section(frame + ":pairing.windows", [&] {
      // as frontend::FrontEnd: a spent pairing budget chooses no window
      vision::run(vision::BiasWindowInput{&labelling.components, &pairing.candidates, img.width, img.height, &params,
                                          shapeTestsLeft == 0 || momentWorkLeft == 0},
                  biasWindows);
    });
    fact(frame, "bias_windows", (long long)biasWindows.windows.size());
    fact(frame, "bias_window_pixels", (long long)biasWindows.pixels);
    fact(frame, "bias_suspects_dropped", (long long)biasWindows.dropped);
    // every timed repeat starts from the budgets the mid-level mask left
    const vision::FrameRunBudget runsAfterMid = runs;
    const uint32_t testsAfterMid = shapeTestsLeft, workAfterMid = momentWorkLeft;
    marks.section(frame + ":labelling.windows", [&] {
      runs = runsAfterMid;
      shapeTestsLeft = testsAfterMid;
      momentWorkLeft = workAfterMid;
      labelWindows(luma, maxRuns, runOverflow);
    });
    labelFailures += runs.spent() && labelling.runs.overflowCount() != 0 ? 1 : 0;  // the frame's budget ran out
    fact(frame, "shape_tests_windows", testsAfterMid - shapeTestsLeft);
    fact(frame, "moment_work_windows", workAfterMid - momentWorkLeft);
  }
  cccs.clear();
  const bool coarseOnly = coarseTierOnly || std::getenv("ARREG_PROBE_COARSE") != nullptr;
  // as frontend::FrontEnd: the labelling's bound, and the refinement gets what it leaves of the frame budget's pool
  const uint32_t windowPixels = labelled && threshold.kindBiased ? biasWindows.pixels : 0;
  const uint32_t labellingWork =
      work::labellingWorkBound(runBudget - runs.left(), runs.rows(), runs.masks(), windowPixels);
  frontEndWork = labellingWork;
  fact(frame, "labelling_bound", labellingWork);
  if (labelFailures == 0) {
    const std::size_t merged = merge.merged.size();
    vision::RefinementKept kept;
    marks.section(frame + ":refinement", [&] {
      kept = vision::keepWithinRefinementBudget(merge.merged, params,
                                                vision::frameRefinementBudget(img.width, img.height, labellingWork));
      vision::RefinementOutput out{&cccs, 0};
      vision::RefinementInput in{luma, &merge.merged, &params};
      in.precise = kept.precise;
      if (coarseOnly) {  // calibration of the coarse tier's bound: every candidate by the placing pass only
        in.precise = 0;
        kept.pixels = 0;
        for (const vision::CccCandidate& c : merge.merged) kept.pixels += vision::placingPassPixels(c, params);
        kept.work = work::refinementWorkBound(kept.pixels, uint32_t(merge.merged.size()));
      }
      (void)vision::run(in, out);
    });
    frontEndWork += kept.work;
    fact(frame, "refinement_precise", kept.precise);
    fact(frame, "refinement_dropped", kept.dropped);
    fact(frame, "refinement_px", kept.pixels);
    fact(frame, "refinement_bound", kept.work);
    fact(frame, "refinement_kept", (long long)merge.merged.size());
    fact(frame, "refinement_candidates", (long long)merged);
  }
  fact(frame, "runs_max", (long long)maxRuns);
  fact(frame, "runs_frame", (long long)(runBudget - runs.left()));
  fact(frame, "run_budget", (long long)runBudget);
  fact(frame, "label_rows", runs.rows());
  fact(frame, "label_masks", runs.masks());
  fact(frame, "label_failures", labelFailures);
  fact(frame, "run_overflow", runOverflow);
  fact(frame, "components_max", (long long)maxComponents);
  fact(frame, "component_overflow", componentOverflow);
  fact(frame, "candidates_max", (long long)maxCandidates);
  fact(frame, "candidate_overflow", candidateOverflow + merge.merged.overflowCount());
  fact(frame, "merged", (long long)merge.merged.size());
  fact(frame, "cccs", (long long)cccs.size());
}

void StageRig::labelWindows(const vision::LumaView& luma, std::size_t& maxRuns, long long& overflows) {
  for (const vision::BiasWindow& w : biasWindows.windows) {
    // as frontend::FrontEnd: a spent pairing budget skips the window before its threshold and labelling
    if (shapeTestsLeft == 0 || momentWorkLeft == 0) continue;
    if (!vision::biasWindowMask(luma, threshold, w, alignedMask, windowMask)) continue;
    const bool ok = runs.label(windowMask, labelling).isOk();
    maxRuns = std::max(maxRuns, labelling.runs.size());
    overflows += ok ? 0 : 1;
    if (!ok && runs.spent()) return;  // the frame's run budget is spent: frontend::FrontEnd ends the frame
    if (!ok) continue;
    (void)vision::run(vision::PairingInput{&labelling, &windowMask, &params, w.white != 0, w.white == 0, shapeTestsLeft,
                                           momentWorkLeft},
                      pairing);
    shapeTestsLeft -= std::min(shapeTestsLeft, pairing.shapeTests);
    momentWorkLeft -= std::min(momentWorkLeft, pairing.momentWork);
    vision::moveBy(pairing.candidates, w.x0, w.y0);
    (void)vision::run(vision::CandidateMergeInput{&pairing.candidates, &params}, merge);
  }
}

void StageRig::targetAndPose(Marks& marks, const std::string& frame) {
  marks.section(frame + ":target", [&] { (void)recogniser.run(cccs, model, matches); });
  const target::RecogniserStats& s = recogniser.stats();
  fact(frame, "white_cccs", s.whiteCccs);
  fact(frame, "cccs_dropped", s.cccsDropped);
  fact(frame, "colinear_triples", s.colinearTriples);
  fact(frame, "triple_cap_hit", s.tripleCapHit ? 1 : 0);
  fact(frame, "pairs_tested", s.pairsTested);
  fact(frame, "quads_tested", s.quadsTested);
  fact(frame, "quad_cap_hit", s.quadCapHit ? 1 : 0);
  fact(frame, "pattern_rejected", s.patternRejected);
  fact(frame, "scale_rejected", s.scaleRejected);
  fact(frame, "radius_rejected", s.radiusRejected);
  fact(frame, "candidate_cap_hit", s.candidateCapHit ? 1 : 0);
  fact(frame, "candidates_dropped", s.candidatesDropped);
  fact(frame, "matches", (long long)matches.size());
  fact(frame, "matches_overflow", matches.overflowCount());
  long long ok = 0, iterations = 0;
  // as app::poseTargets: the attempts the frame budget leaves (a pose scene without a front end: all of them)
  const std::size_t attempts = std::min<std::size_t>(matches.size(), work::poseAttemptsWithin(frontEndWork));
  fact(frame, "pose_attempts", (long long)attempts);
  marks.section(frame + ":pose", [&] {
    ok = iterations = 0;
    for (std::size_t i = 0; i < attempts; ++i) {
      ok += estimator.run(matches[i], model, camera, poses[i]).isOk() ? 1 : 0;
      iterations += poses[i].iterations;
    }
  });
  fact(frame, "poses", ok);
  fact(frame, "pose_iterations", iterations);
}

LoopRig::LoopRig(Marks& marks, bool tracking, bool seeds)
    : profiling(marks, {"capture", "front_end", "target", "pose", "track", "overlay", "present"}),
      replay(profiling, tracking, seeds) {
  // the names follow app::Stage; kStageCount guards against a stage added there and not here
  static_assert(app::kStageCount == 7, "name the new frame-loop stage in LoopRig's CountingClock");
}

void LoopRig::step(const std::string& frame, const test::TestImage& img) {
  profiling.beginStep(frame);
  if (!replay.step(img)) std::fprintf(stderr, "timing_probe: %s: FrameLoop::step failed\n", frame.c_str());
  if (profiling.reads() != app::kStageCount + 1) {  // the dumps would be misnamed
    std::fprintf(stderr,
                 "timing_probe: FrameLoop::step read its profiling clock %zu times, expected one per stage "
                 "plus one (%zu): update LoopRig's stage names\n",
                 profiling.reads(), app::kStageCount + 1);
    std::exit(3);
  }
  const app::FrameRecord& r = replay.loop.last();
  fact(frame, "loop_cccs", r.cccs);
  fact(frame, "loop_matches", r.matches);
  fact(frame, "loop_targets", (long long)r.targetCount);
  long long columns = 0;
  for (std::size_t i = 0; i < r.targetCount; ++i)
    for (const overlay::ProjectedOverlay& o : r.targets[i].eyes)
      for (const overlay::Segment2& s : o.segments) columns += overlay::segmentColumns(s, o.width, o.height);
  fact(frame, "loop_overlay_columns", columns);
  fact(frame, "loop_overlay_capped", r.overlayCappedSegments);
  fact(frame, "loop_targets_dropped", r.targetsDropped);
  fact(frame, "loop_tracked", r.tracked ? 1 : 0);
  fact(frame, "loop_seeded", r.seeded ? 1 : 0);
  fact(frame, "loop_roi_windows", r.roiWindows);
  fact(frame, "loop_roi_pixels", r.roiPixels);
  fact(frame, "loop_runs", r.frontEnd.runs);
  fact(frame, "loop_components", r.frontEnd.components);
  fact(frame, "loop_run_overflows", r.frontEnd.runOverflows);
  fact(frame, "loop_component_overflows", r.frontEnd.componentOverflows);
  fact(frame, "loop_candidate_overflows", r.frontEnd.candidateOverflows);
}

}  // namespace arreg::timing

namespace arreg::timing {
namespace {

/// The vision stages, recognition and pose through the stage APIs, then the same frame through the frame loop.
void frameBoth(Marks& marks, StageRig& rig, LoopRig& loop, const std::string& name, const test::TestImage& img,
               int repeats) {
  rig.vision(marks, "api." + name, img);
  rig.targetAndPose(marks, "api." + name);
  for (int i = 0; i < (marks.underValgrind() ? 1 : repeats); ++i) loop.step("loop." + name, img);
}

/// ROI tracking mode (FrameLoopConfig::roiTracking): each typical frame once searched in full, which registers its
/// target, twice ("loop.<frame>_search1", "_search2": the predictor needs two observations for its motion model),
/// then once more, which the frame loop processes by the seeded tier ("_tracked": front_end is then the predicted
/// CCCs' refinement). The same with FrameLoopConfig::roiSeeds off ("_wsearch1", "_wsearch2", "_windows": front_end
/// is the windows' threshold, labelling, pairing and refinement).
void trackingFrames(Marks& marks) {
  for (int i = 0; i < 3; ++i) {
    const test::TestImage img = typicalFrame(i);
    const std::string name = "loop.typical" + std::to_string(i);
    auto loop = std::make_unique<LoopRig>(marks, true);  // a fresh loop: no motion carried over between scenes
    loop->step(name + "_search1", img);
    loop->step(name + "_search2", img);
    loop->step(name + "_tracked", img);
    auto windows = std::make_unique<LoopRig>(marks, true, false);
    windows->step(name + "_wsearch1", img);
    windows->step(name + "_wsearch2", img);
    windows->step(name + "_windows", img);
  }
}

void poseAttempts(Marks& marks, StageRig& rig, const test::DCamera& cam, std::mt19937_64& rng);

/// Four targets (limits::kMaxTargetPoses) seen through a distorting lens with 1 px of centre noise, so the
/// refinement runs long: the pose stage's worst frame.
void poseWorst(Marks& marks, StageRig& rig) {
  test::DCamera cam;
  cam.k1 = -0.25, cam.k2 = 0.08, cam.p1 = 0.0008;
  rig.camera = cam.toFixed();
  std::mt19937_64 rng(5);
  rig.matches.clear();
  for (std::size_t i = 0; i < limits::kMaxTargetPoses; ++i) {
    const test::DPose p = test::randomPose(rng, 300, 1500, 65, 0.05);
    const uint8_t pattern = uint8_t(i % 2);
    (void)rig.matches.push_back(
        test::matchFromPixels(test::projectPattern(cam, p, rig.model.patterns[pattern], &rng, 1.0), pattern));
  }
  long long ok = 0, iterations = 0;
  marks.section("pose_full:pose", [&] {
    ok = iterations = 0;
    for (std::size_t i = 0; i < rig.matches.size(); ++i) {
      ok += rig.estimator.run(rig.matches[i], rig.model, rig.camera, rig.poses[i]).isOk() ? 1 : 0;
      iterations += rig.poses[i].iterations;
    }
  });
  fact("pose_full", "poses", ok);
  fact("pose_full", "pose_targets", (long long)rig.matches.size());
  fact("pose_full", "pose_iterations", iterations);
  poseAttempts(marks, rig, cam, rng);
}

/// Each pose attempt on its own ("pose_attempt<i>:pose_attempt", work::kPoseAttemptWork): the four targets
/// above, and two impostors (a pattern's points 25 px off at random), whose pose fails its check.
void poseAttempts(Marks& marks, StageRig& rig, const test::DCamera& cam, std::mt19937_64& rng) {
  for (int k = 0; k < 2; ++k) {
    const test::DPose p = test::randomPose(rng, 300, 1500, 65, 0.05);
    (void)rig.matches.push_back(
        test::matchFromPixels(test::projectPattern(cam, p, rig.model.patterns[0], &rng, 25.0), 0));
  }
  long long failed = 0;
  for (std::size_t i = 0; i < rig.matches.size(); ++i) {
    const std::string name = "pose_attempt" + std::to_string(i);
    bool ok = false;
    marks.section(name + ":pose_attempt",
                  [&] { ok = rig.estimator.run(rig.matches[i], rig.model, rig.camera, rig.poses[0]).isOk(); });
    failed += ok ? 0 : 1;
  }
  fact("pose_attempts", "attempts", (long long)rig.matches.size());
  fact("pose_attempts", "failed", failed);
}

/// Overlay model at every capacity: kMaxOverlayVertices vertices and kMaxOverlayEdges edges as closed zigzag
/// outlines whose edges cross the whole view at 1 m, drawn for kMaxDrawnTargets targets in both eyes.
bool fullModel(overlay::OverlayModel& m) {
  m.reset("A");
  constexpr int kPerOutline = 64;
  static_assert(limits::kMaxOverlayVertices % kPerOutline == 0 &&
                limits::kMaxOverlayEdges == limits::kMaxOverlayVertices);
  for (std::size_t o = 0; o < limits::kMaxOverlayVertices / kPerOutline; ++o) {
    std::array<overlay::Vec3, kPerOutline> pts{};
    for (int i = 0; i < kPerOutline; ++i)
      pts[std::size_t(i)] = overlay::vec3Mm(i % 2 == 0 ? -250 : 250, -180 + 6 * i, int64_t(o) * 10);
    if (!overlay::addOutline(m, pts)) return false;
  }
  return m.edges().size() == limits::kMaxOverlayEdges && m.verticesMm().size() == limits::kMaxOverlayVertices;
}

void overlayWorst(Marks& marks, LoopRig& loop) {
  auto model = std::make_unique<overlay::OverlayModel>();
  if (!fullModel(*model)) std::fprintf(stderr, "timing_probe: full overlay model did not build\n");
  const overlay::StereoCalibration stereo = overlay::makeStereo(overlay::HeadModel{}, overlay::DisplayParams{}).value();
  overlay::ObjectPose pose;
  pose.tMm = overlay::vec3Mm(0, 60, 1000);  // 1 m ahead, level with the eyes (the camera sits 60 mm higher)
  overlay::ProjectStage project;
  overlay::RasterStage raster;
  auto out = std::make_unique<std::array<overlay::ProjectedOverlay, limits::kMaxDrawnTargets>>();
  long long segments = 0, columns = 0;
  marks.section("overlay_full:overlay", [&] {
    segments = columns = 0;
    for (int e = 0; e < 2; ++e) {
      const GreyView back = loop.replay.display.backBuffer(hal::Eye(e));
      overlay::clearEye(back);
      raster.beginEye(limits::kMaxRasterColumnsPerEye);
      for (overlay::ProjectedOverlay& o : *out) {
        (void)project.run(*model, pose, e == 0 ? stereo.left : stereo.right, o);
        (void)raster.run(o, back);
        segments += (long long)o.segments.size();
        for (const overlay::Segment2& s : o.segments) columns += overlay::segmentColumns(s, o.width, o.height);
      }
    }
  });
  fact("overlay_full", "overlay_edges", (long long)model->edges().size());
  fact("overlay_full", "overlay_targets", (long long)out->size());
  fact("overlay_full", "overlay_segments", segments);
  fact("overlay_full", "overlay_columns", columns);
  fact("overlay_full", "overlay_capped_segments", raster.cappedSegments());
}

int run(const std::string& scenario, int repeats) {
  Marks marks(repeats);
  auto rig = std::make_unique<StageRig>();
  auto loop = std::make_unique<LoopRig>(marks);
  std::vector<std::pair<std::string, test::TestImage>> frames;
  if (scenario == "typical") {
    for (int i = 0; i < 3; ++i) frames.emplace_back("typical" + std::to_string(i), typicalFrame(i));
  } else if (scenario == "noise") {
    frames.emplace_back("noise", noiseFrame());
  } else if (scenario == "stripes") {
    frames.emplace_back("stripes", stripesFrame(5, 2));
    frames.emplace_back("stripes_over", stripesFrame(3, 1));
  } else if (scenario == "dots") {
    frames.emplace_back("dots", dotsFrame(4, 5));
    frames.emplace_back("dots_over", dotsFrame(4, 4));
  } else if (scenario == "rings") {
    frames.emplace_back("rings", ringsFrame());
  } else if (scenario == "golden") {
    goldenFrames(frames);
  } else if (scenario == "busiest" || scenario == "busiest_coarse") {
    busiestGoldenFrames(frames);
    rig->coarseTierOnly = scenario == "busiest_coarse";
  } else if (scenario == "windows") {
    frames.emplace_back("windows", biasWindowsFrame(4));
    frames.emplace_back("windows_over", biasWindowsFrame(2));
  } else if (scenario == "fusion") {  // the inertial path alone (fusion_probe.hpp), no frames
    fusionScenario(marks, repeats);
    if (!marks.underValgrind()) marks.printTimes();
    return 0;
  } else if (scenario != "recogniser" && scenario != "pose" && scenario != "overlay" && scenario != "tracking") {
    std::fprintf(stderr,
                 "timing_probe: unknown scenario '%s' (typical, noise, stripes, dots, rings, windows, "
                 "recogniser, pose, overlay, tracking, fusion, golden, busiest, busiest_coarse)\n",
                 scenario.c_str());
    return 2;
  }
  marks.startCounting();
  for (const auto& [name, img] : frames) {
    if (scenario.rfind("golden", 0) == 0 || scenario.rfind("busiest", 0) == 0) {  // the stage APIs only
      rig->vision(marks, "api." + name, img);
      rig->targetAndPose(marks, "api." + name);
    } else {
      frameBoth(marks, *rig, *loop, name, img, repeats);
    }
  }
  if (scenario == "recogniser") {
    rig->cccs.clear();
    latticeCccs(rig->cccs);
    rig->targetAndPose(marks, "lattice");
    rig->cccs.clear();
    candidateRowsCccs(rig->cccs);
    rig->targetAndPose(marks, "rows");
  }
  if (scenario == "tracking") trackingFrames(marks);
  if (scenario == "pose") poseWorst(marks, *rig);
  if (scenario == "overlay") overlayWorst(marks, *loop);
  if (!marks.underValgrind()) marks.printTimes();
  return 0;
}

}  // namespace
}  // namespace arreg::timing

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: timing_probe SCENARIO [REPEATS]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  return arreg::timing::run(argv[1], repeats);
}
