#pragma once
/// @file limits.hpp
/// Every capacity of arreg, in one place, each with the derivation of its number. Buffers everywhere are sized
/// from these; a stage that runs out reports an overflow status and counts it. The frame budget's instruction
/// model, which steers run-time choices by work, is in work_model.hpp.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace arreg::limits {

// ---- Frames ------------------------------------------------------------------------------------------------------
/// Largest frame the front end accepts: the customer asks for at least 1280x1024 (SXGA sensors).
inline constexpr int kMaxFrameWidth = 1280;
inline constexpr int kMaxFrameHeight = 1024;
inline constexpr std::size_t kMaxFramePixels = std::size_t(kMaxFrameWidth) * kMaxFrameHeight;

// ---- Models (camera and target files) -------------------------------------------------------------------------
/// Distinct 5-point patterns one target file may define: the paper uses two (PC cover, PC interior); 8 leaves room
/// for a few objects without making the identification loop long.
inline constexpr std::size_t kMaxPatterns = 8;
/// Pattern id characters including the terminating NUL ("A", "cover", ...).
inline constexpr std::size_t kPatternIdChars = 16;
/// Extra black CCC fiducials per target file (paper §6: added for wider coverage); 32 covers a PC chassis densely.
inline constexpr std::size_t kMaxFiducials = 32;
/// Bytes of one camera or target file (io/): a full target file (8 patterns, 32 fiducials) is about 3 KiB
/// pretty-printed; 64 KiB leaves room for generous formatting and ignored extra keys.
inline constexpr std::size_t kMaxConfigFileBytes = 64 * 1024;
/// JSON values of one config file (every object, array, key, string, number counts one). A full target file:
/// root 1 + "ccc" 6 + "patterns" 2 + 8 patterns x (object 1 + id 2 + "points_mm" 2 + 5 points x 3) = 160
/// + "fiducials_mm" 2 + 32 x 3 = 267. Unknown keys are allowed (and ignored), hence 4x that.
inline constexpr std::size_t kMaxJsonValues = 1024;
/// Nesting depth of a config file: a target point is at depth 4 (root, patterns, pattern, points_mm, point);
/// 16 bounds the JSON parser's recursion.
inline constexpr int kMaxJsonDepth = 16;

// ---- Command-line tool and detection report (firmware/app) --------------------------------------------------------
/// CCCs one frame may report: a full target file has 8 patterns x 5 + 32 fiducials = 72 real CCCs; room for a
/// second target in view and some false pairings from clutter gives 256. (The front end may define a tighter
/// capacity of its own; the report must hold at least as many.)
inline constexpr std::size_t kMaxReportedCccs = 256;
/// Targets one frame may report: each pattern at most once.
inline constexpr std::size_t kMaxReportedTargets = kMaxPatterns;
/// Bytes of a frame path the report escapes: PATH_MAX on Linux.
inline constexpr std::size_t kMaxPathBytes = 4096;

// ---- CCC front end (firmware/vision) -------------------------------------------------------------------------------
/// 64-bit words per packed mask row: ceil(kMaxFrameWidth / 64) = 20 (bit i of word k is pixel 64k + i).
inline constexpr int kMaskWordsPerRow = (kMaxFrameWidth + 63) / 64;
/// Side of a threshold tile, px. 16 (AprilTag uses 4 after decimation, i.e. 8 px): the 3x3 tile neighbourhood
/// (48x48 px) then always contains both colours of a CCC up to r2 ~ 20 px, and larger CCCs put both colours into
/// each tile along their edge.
inline constexpr int kThresholdTilePx = 16;
/// Threshold tiles: ceil(1280 / 16) x ceil(1024 / 16) = 80 x 64.
inline constexpr int kMaxTilesX = (kMaxFrameWidth + kThresholdTilePx - 1) / kThresholdTilePx;
inline constexpr int kMaxTilesY = (kMaxFrameHeight + kThresholdTilePx - 1) / kThresholdTilePx;
/// Runs (maximal horizontal stretches of one colour, both colours) per frame. Every row has at least one run; each
/// colour change starts one more. Budget: 128 runs per row on average over 1024 rows = 131072, i.e. a colour change
/// every 10 px across a full 1280 px row on every row. Measured on the rendered golden frames (640x480, target +
/// clutter + noise up to 6, no morphology): ~1-5k runs (4754 on the benchmark frame). 8 bytes each: 1 MB.
inline constexpr std::size_t kMaxRuns = 131072;
/// Runs labelled per frame, the mid-level mask and the bias windows together (frontend::FrontEnd, frontend::RoiFrontEnd;
/// a frame that needs more fails with kRunOverflow, counted): the labelling stage's work bound, a run per 16
/// pixels but at least 4096 (a small frame has a run a row at least), at most kMaxRuns. 640x480: 19 200. The golden
/// frames need up to 15 345 (the 420 frames of the CCC accuracy test; 13 777 at FOCAL=300), 1.25x headroom, since
/// a no-edge threshold tile is one colour (vision/threshold.hpp: a smooth background does not dither). At the budget
/// the stage costs 0.83-0.94 M x86 instructions on the mid-level
/// mask (noise, stripes, dots) and 1.36 M when the bias windows hold most of the runs (small masks: a row's
/// overhead for a few runs), against its 1.4 M, charged to the frame budget's pool (labellingWorkBound below).
constexpr uint32_t labellingRunBudget(int width, int height) {
  constexpr uint32_t kSmallFrameRuns = 4096;  // a frame of 256x256 or less: its rows' first runs and a few CCCs
  const uint32_t perPixels = std::max(uint32_t(width) * uint32_t(height) / 16, kSmallFrameRuns);
  return perPixels < uint32_t(kMaxRuns) ? perPixels : uint32_t(kMaxRuns);
}
/// Connected components of both colours per frame, and equally the provisional labels the run labelling may open
/// (a label opens at each run with no same-colour run above it, so labels >= components). Budget: 16384. A CCC
/// target needs ~3 per CCC plus the background; clutter and noise specks yield a few hundred per 640x480 frame
/// (306 on the benchmark frame). 20 bytes each: 320 KB.
inline constexpr std::size_t kMaxComponents = 16384;
/// CCC candidates (centre/ring pairs that pass the mask tests) per frame: two 5-point patterns (10) plus
/// kMaxFiducials (32) black fiducials = 42; 128 leaves room for clutter that survives the mask tests and is
/// rejected only by the grey refinement. The same capacity holds the merged candidates of the mid-level and the
/// two kind-biased masks (vision/candidate_merge.hpp): they find the same CCCs, each kept once.
inline constexpr std::size_t kMaxCccCandidates = 128;
/// Windows in which the kind-biased masks are labelled per frame (vision/bias_windows.hpp): one per small
/// mid-level component that may be a broken or swallowed ring, overlapping ones merged. The golden frames (target,
/// fiducials, clutter) need 17 (median), 32 (p95); 48.
inline constexpr std::size_t kMaxBiasWindows = 48;
/// Suspects considered per frame, in raster order (each is tested against every window: the work is suspects x
/// windows, ~10 instructions a test, 60 k at most): about 2.7x the windows. A frame of noise specks has thousands of small components; its later ones are counted
/// as dropped.
inline constexpr std::size_t kMaxBiasSuspects = 128;
/// Pixels of those windows per frame: a quarter of a 640x480 frame (the golden frames: 22 k median, 47 k p95).
/// It bounds the biased masks' labelling (a run per pixel at worst, limits the runs of the windows).
inline constexpr uint32_t kMaxBiasWindowPixels = 76800;
/// Centre/ring pairs per frame that reach pairing's moment tests (centroids, shapes: ~1.1 k instructions each plus
/// the moment walk, ~2.8 k on r2 = 9 px rings; the rest of pairing is ~20 a component). Clutter rarely gets past
/// the area ratio: the 420 golden frames of the CCC accuracy test need 21 at most (mid-level mask and bias windows
/// together), so 48 is 2.3x that and still holds a full target file's 42 CCCs (2 patterns + 32 fiducials) with 6
/// clutter pairs. A frame of hundreds of rings stops at this many (48 x ~3.9 k = ~190 k instructions, inside the
/// pairing stage's 200 k: docs/timing_budget.md), and then at most 48 candidates reach the merge and refinement.
/// At 128 (kMaxCccCandidates) that frame would cost 664 k.
inline constexpr uint32_t kMaxPairingShapeTests = 48;
/// Rows plus runs per frame that pairing's moment walks may read (labelling.hpp componentMoments: the rows of the
/// ring's box and the runs overlapping it, ~21 instructions each, ~45 a row and ~12 a run). The golden frames
/// need up to 3264 (~75 a tested pair; the CCC accuracy test prints it), a frame of r2 = 9 px rings that fills
/// kMaxPairingShapeTests 5.6 k: 6656 (2.04x the golden frames' need), so that walks and tests together stay near
/// pairing's 200 k (6656 x 21 + 48 x 1.1 k = 193 k) whatever the rings' size. Without it a frame of long thin
/// diagonal rings would make every walk read most of the frame's runs.
inline constexpr uint32_t kMaxPairingMomentWork = 6656;
/// Work the refinement may do per frame, in pixel equivalents (vision/refinement_budget.hpp: a candidate's rows
/// walked x (box width + 120) + 1400; ~5 x86 instructions each): four times the frame's pixels plus 64 k, so that
/// a small frame still refines a few large CCCs and a full target file fits. 640x480: 1.29 M, while the 320 golden
/// frames (ccc_miss_report) need 140 k median, 251 k p95, 399 k at most (5-13 CCCs of r2 5-25 px and the clutter's
/// candidates), views as close as the tracked session's (FOCAL=550: r2 20-60 px) 521 k at most, and a full target
/// file's 42 CCCs (2 patterns + 32 fiducials) at r2 ~ 15 px (29 k each) 1.2 M; 67 rings of r2 = 9 px (19 k each)
/// or 15 CCCs of r2 = 50 px (85 k each). At twice the pixels (680 k) that target file would lose CCCs. A
/// candidate's work is bounded (r2 <= 128 px: 149 k). The frame budget's pool bounds the
/// refinement's instructions too (refinementWorkBound below), which holds far fewer: the memory and work bound
/// of a frame whose labelling is light.
constexpr uint32_t refinementPixelBudget(int width, int height) {
  return 4 * uint32_t(width) * uint32_t(height) + 65536;
}
inline constexpr uint32_t kMaxRefinementPixels = refinementPixelBudget(kMaxFrameWidth, kMaxFrameHeight);

/// CCCs the front end reports per frame: every candidate can at most become one CCC.
inline constexpr std::size_t kMaxCccs = kMaxCccCandidates;

// ---- Target recognition (firmware/target) -----------------------------------------------------------------------
/// White CCCs the recogniser considers per frame. Two patterns in view (A and B, paper Fig. 3) are 10 white CCCs;
/// as many again is allowed for white rings on clutter, plus 4 spare: 24. The triple search is C(24,3) = 2024
/// integer colinearity tests (~10 ns each), so the bound also bounds the time. More white CCCs than this: the
/// best ones by contrast are kept (an order-independent choice) and the rest are counted as dropped.
inline constexpr std::size_t kMaxTargetCccs = 24;
/// Colinear triples (candidate sides P0-P4-P1) that go on to the corner-pair search. A real target gives one
/// (its side), accidental triples among 24 points within the colinearity and side-to-ring tolerances are rare.
/// Time: the search is bounded by kMaxQuadTests, so this only bounds the per-side corner scan (~1 k instructions
/// over 21 CCCs, 16 k in all). Two targets in view with 6 clutter rings (recogniser_property_test) need up to ~12
/// accidental sides before both real ones: 16 (at 8, 12 % of those scenes lose a target). Beyond it the search stops and the cap
/// is reported (RecogniserStats::tripleCapHit).
inline constexpr std::size_t kMaxColinearTriples = 16;
/// Convex quadrilaterals (side + corner pair) whose homography the recogniser takes per frame, over all sides.
/// Each costs ~0.13 k instructions when the division-free estimate of P4's u rejects it, ~0.4 k when the
/// square-to-quad homography's scale at P0 does, ~0.55 k when P4's u is needed too, ~0.8 k with the radii. A single target needs one
/// (golden frames), but every side meets the other target's rings and clutter as plausible corners: two targets and
/// 6 clutter rings need up to ~240 before both are found (recogniser_property_test: 96 % at 256, 86 % at 160, 50 % at
/// 96; it asks 95 %). 256 cost up to ~213 k (lattice frame: 121 of them reach the homography), over the target
/// stage's 200 k design budget; rows 107 k, rings 117 k: see docs/timing_budget.md. A cap on the
/// homographies alone does not help: those scenes need ~120 of them (at 96 only 177/200 find both targets, at
/// 128 192/200), and the lattice frame takes 123. Beyond it the search
/// stops and the cap is reported (RecogniserStats::quadCapHit).
inline constexpr std::size_t kMaxQuadTests = 256;
/// Candidate 5-point matches collected before overlapping ones are resolved: 2 per target in view (the true one
/// and at most one impostor sharing CCCs with it) for up to kMaxTargets targets.
inline constexpr std::size_t kMaxTargetCandidates = 16;
/// Targets reported per frame: each pattern of a target file names one object, so kMaxPatterns.
inline constexpr std::size_t kMaxTargets = kMaxPatterns;

// ---- Pose (firmware/pose) ---------------------------------------------------------------------------------------
/// Poses per frame: one per recognised target, at most 4. Time: a pose attempt costs up to 180 k instructions
/// (kPoseAttemptWork: 5 centres undistorted, Hung-Yeh-Harwood, two LM refinements in Q32; measured up to 172.6 k
/// on an impostor), and the pose stage's budget is 720 k (docs/timing_budget.md): 720 k / 180 k = 4. The paper's scenario shows at most two patterns at once. Recognised targets beyond it
/// (kMaxTargets = 8) are not posed that frame: counted (FrameRecord::targetsDropped, kOutputFull). Attempts,
/// failed ones included, are bounded by the frame budget (poseAttemptsWithin): two always, up to this many.
inline constexpr std::size_t kMaxTargetPoses = 4;
/// Pose hypotheses refined per target: the Hung-Yeh-Harwood solution and its planar flip (the two minima of a
/// planar pose, reflected about the line of sight).
inline constexpr std::size_t kPoseHypotheses = 2;
/// Upper bound on refinement iterations per hypothesis (Levenberg-Marquardt). From a 4-point closed-form start it
/// converges in 3-5; 12 leaves room for the flipped start, and bounds the time.
inline constexpr int kMaxPoseIterations = 12;
/// Upper bound on the fixed-point undistortion iterations per point. The OpenCV model's fixed-point iteration
/// contracts by about |k1| r^2 per step; 20 steps reach 1e-6 px for |k1| r^2 <= 0.5.
inline constexpr int kMaxUndistortIterations = 20;

// ---- Overlay (firmware/overlay) -----------------------------------------------------------------------------------
/// Overlay models: one per pattern id, so at most one per pattern a target file can define.
inline constexpr std::size_t kMaxOverlayModels = kMaxPatterns;
/// Primitives (lines, arrows, outlines, labels) per model. The paper's richest model (PC interior: two outlines,
/// two labels) has 4; a maintenance step rarely shows more than a dozen marks, and 32 leaves room for 3-D graphics.
inline constexpr std::size_t kMaxOverlayPrimitives = 32;
/// Characters in one label, without a terminator: "DISK CTRL" is 9; 16 fits a part number.
inline constexpr std::size_t kMaxLabelChars = 16;
/// Polyline points of the busiest stroke-font glyph ('8' has 16 on its 4x6 grid), rounded up.
inline constexpr std::size_t kMaxGlyphPoints = 20;
/// Model vertices (mm, model frame). A label costs on average ~7 vertices per glyph (measured on the built-in font),
/// so three full labels are 3 * 16 * 7 = 336; with a few outlines (a 24-gon and some rectangles, ~40) that is 376,
/// rounded up to 384. The default PC interior model uses 128 (its two labels average 6.7 vertices per glyph).
inline constexpr std::size_t kMaxOverlayVertices = 384;
/// Model edges (pairs of vertex indices). Each polyline of n points has n - 1 edges (n for a closed outline), so
/// edges never exceed vertices plus one per closed outline; the same 384 bound holds for the same model budget.
inline constexpr std::size_t kMaxOverlayEdges = 384;
/// Largest per-eye display the projection and rasteriser accept: WUXGA (1920x1200) microdisplays, three times the
/// paper's VGA i-glasses in width. Keeps Q16 pixel coordinates (+-32768 px) far from overflow in the rasteriser.
inline constexpr int kMaxDisplayWidth = 1920;
inline constexpr int kMaxDisplayHeight = 1200;
/// Rasteriser columns (major-axis steps of an anti-aliased line, each <= 3 pixels of its cross section) drawn per
/// eye per frame (overlay::RasterStage::beginEye), over every target. Time: the overlay budget is 3.0 M
/// instructions a frame (docs/timing_budget.md); clearing both eyes (~40 k) and projecting kMaxDrawnTargets full
/// models into both (8 x ~280 k = 2.24 M) leave ~700 k for the rasteriser, at ~125 instructions a column (measured)
/// 5.6 k columns a frame, less the margin: 1280 an eye (320 k a frame; the full-capacity frame then counts 2.92 M).
/// Measured need: the PC models on the golden frames draw 270-570 columns an eye; 1280 is two display-wide lines,
/// or the PC interior model at ~2.3x the size of the largest golden one. Beyond it the remaining segments (the targets drawn last, in both eyes alike) are not drawn
/// and counted (RasterStage::cappedSegments).
inline constexpr uint32_t kMaxRasterColumnsPerEye = 1280;
// ---- IMU (firmware/imu) ----------------------------------------------------------------------------------------
/// Largest standard Xbus payload: LEN is one byte and 0xFF is reserved for the extended-length escape, so 254
/// (MTi User Manual MT0605P.E §5.3.1). Our largest MTData2 configuration (counter, SampleTimeFine, status word,
/// acceleration and rate of turn as Float64) is 2+4+4 + 2*24 data bytes + 5*3 item headers = 73, well inside.
inline constexpr std::size_t kXbusMaxPayloadBytes = 254;
/// PRE + BID + MID + LEN + payload + checksum: 259. This is also the parser's receive buffer: a candidate waits for
/// at most one whole message and is accepted or rejected the moment its last byte is in, so between calls the
/// buffer holds fewer than one message and room for at least one new byte.
inline constexpr std::size_t kXbusMaxFrameBytes = kXbusMaxPayloadBytes + 5;
/// ImuSample capacity of one frame-loop read: 100 Hz output (MTi 1-series inertial rate used here) over a worst-case
/// 100 ms loop stall is 10 messages; 32 leaves room for 1 kHz high-rate output at a 30 ms loop.
inline constexpr std::size_t kMaxImuSamplesPerRead = 32;
/// Gyro samples the inertial prediction keeps (fusion/gyro_predictor.hpp): it needs the samples from a capture to
/// the newest one, at most the display latency plus a frame (~50 ms); 64 hold 0.64 s at the simulated 100 Hz and
/// 64 ms at the device's fastest 1 kHz output.
inline constexpr std::size_t kGyroHistory = 64;

// ---- ROI tracking (firmware/track) ---------------------------------------------------------------------------
/// Patterns tracked at once in the windows: the paper's scene shows at most two objects together (cover A and
/// interior B, Fig. 3); more registered patterns than this are not tracked (counted) and the frame is searched in
/// full, so many targets in view only cost the full-frame search, never more.
inline constexpr std::size_t kMaxTrackedPatterns = 2;
/// Windows per frame: one per tracked CCC before overlapping ones are merged, 2 patterns x 5 CCCs = 10.
inline constexpr std::size_t kMaxRoiWindows = kMaxTrackedPatterns * 5;
/// Largest window side, px (a multiple of kThresholdTilePx). A window is the predicted ring's extent (5/4 of its
/// outer radius, for tilt and blur) plus the motion margin, rounded out to whole tiles: a ring of r2 = 20 px (the
/// session's 17 px at 550 mm, nearer heads) moving 30 px per frame needs 2 x (25 + 4 + 30/4) = 74 px, rounded out
/// to at most 96 px; 128 also takes two merged neighbours or r2 ~ 40 px. A larger (merged) window is not tracked:
/// the frame is searched in full. The threshold statistics read one tile beyond each side (160 x 160 px), so the
/// worst case of a tracked frame is kMaxRoiWindows x 160^2 = 256000 px, below one 640x480 frame (307200 px).
inline constexpr int kMaxRoiWindowPx = 128;

// ---- Frame loop (firmware/app) --------------------------------------------------------------------------------------
/// Targets drawn per frame: every pose the pose stage can report (kMaxTargetPoses), so nothing posed is
/// dropped for want of space. Each costs two projected overlays (one per eye, ~20 KB each).
inline constexpr std::size_t kMaxDrawnTargets = kMaxTargetPoses;
/// IMU bytes read per call while draining the link each frame: 4 messages of 26 bytes arrive per 60 Hz frame at
/// 200 Hz; 256 bytes take that in one call, and the loop keeps reading until the link is empty.
inline constexpr std::size_t kImuReadChunkBytes = 256;

}  // namespace arreg::limits
