// Host tool (not a test): lists the target CCCs (r2 >= 4 px) the front end misses on the golden frames of
// ccc_accuracy_test, with the scene knobs and the stage that lost them (no candidate within 2 px: "mask"; else
// "refinement"), then the recall and RMS over r2 >= 5 px. Usage: ccc_miss_report [frames]. Environment:
// DUMP=<frame> prints the mask (MASK=0 mid-level, 1 white-CCC, 2 black-CCC) and grey levels around each miss;
// WPCT, BPCT, AXIS, RTOLPX (percent), BIASED=0/1, WINDOWS=0/1 override Params; CLUTTER=1 also counts false CCCs on
// the 100 clutter-only frames; RUNS=1 prints each frame's runs, components, candidates and CCCs; FOCAL (percent)
// scales the camera's focal length (FOCAL=300: CCCs of r2 ~ 15-60 px, as the tracked session's close views).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fixed_double.hpp"
#include "frontend/front_end.hpp"
#include "golden_scenes.hpp"
#include "vision/refinement_budget.hpp"

using namespace arreg;

namespace {

struct CentreError {
  double r2, errPx;
};

/// Centre error statistics of the found CCCs (r2 >= 5 px), all and by outer radius.
void printErrorStats(const std::vector<CentreError>& all) {
  const double bands[] = {5, 8, 12, 20, 1e9};
  for (int b = -1; b < 4; ++b) {
    std::vector<double> e;
    for (const CentreError& c : all) {
      if (b < 0 || (c.r2 >= bands[b] && c.r2 < bands[b + 1])) e.push_back(c.errPx);
    }
    if (e.empty()) continue;
    std::sort(e.begin(), e.end());
    double sq = 0;
    for (double v : e) sq += v * v;
    const auto at = [&](double q) { return e[std::min(e.size() - 1, std::size_t(q * double(e.size())))]; };
    std::printf("centre error %s: n %zu rms %.4f median %.4f p95 %.4f max %.4f px\n",
                b < 0 ? "r2 >= 5 px"
                      : (std::string("r2 in [") + std::to_string(int(bands[b])) + ", " +
                         (b == 3 ? std::string("inf") : std::to_string(int(bands[b + 1]))) + ")")
                            .c_str(),
                e.size(), std::sqrt(sq / double(e.size())), at(0.5), at(0.95), e.back());
  }
}

/// Refinement work per frame (refinement_budget.hpp, pixel equivalents): of all candidates refined, and up to the
/// last candidate that became a CCC (the smallest budget that keeps this frame's output); candidates dropped.
struct WorkTally {
  std::vector<uint32_t> all, needed;
  uint32_t dropped = 0;
};

template <class Out>
void workOfFrame(const frontend::FrontEnd& fe, const Out& out, const vision::Params& params,
                 const frontend::FrontEndStats& st, WorkTally& t) {
  uint32_t sum = 0, needed = 0;
  for (const auto& k : fe.candidates()) {
    sum += vision::refinementPixels(k, params);
    for (const auto& o : out) {
      if (std::hypot(test::toDouble(o.x - k.x), test::toDouble(o.y - k.y)) < 2.0) needed = sum;
    }
  }
  t.all.push_back(sum);
  t.needed.push_back(needed);
  t.dropped += st.refinementDropped;
}

void printWork(WorkTally t) {
  if (t.all.empty()) return;
  std::sort(t.all.begin(), t.all.end());
  std::sort(t.needed.begin(), t.needed.end());
  const auto at = [](const std::vector<uint32_t>& v, double q) {
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
  };
  std::printf(
      "refinement work (pixel equivalents) per frame: all candidates median %u p95 %u max %u; up to the last "
      "CCC median %u p95 %u max %u; candidates dropped by the budget %u\n",
      at(t.all, 0.5), at(t.all, 0.95), t.all.back(), at(t.needed, 0.5), at(t.needed, 0.95), t.needed.back(), t.dropped);
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 320;
  auto fe = std::make_unique<frontend::FrontEnd>();
  auto out = std::make_unique<StaticVector<vision::Ccc, limits::kMaxCccs>>();
  vision::Params params;
  if (const char* e = std::getenv("WPCT")) params.whiteCccThresholdPercent = uint8_t(std::atoi(e));
  if (const char* e = std::getenv("BPCT")) params.blackCccThresholdPercent = uint8_t(std::atoi(e));
  if (const char* e = std::getenv("AXIS")) params.minAxisRatio = Q16::fromRatio(std::atoi(e), 100);
  if (const char* e = std::getenv("RTOLPX")) params.radiusRatioTolPx = Q16::fromRatio(std::atoi(e), 100);
  if (const char* e = std::getenv("BIASED")) params.kindBiasedMasks = std::atoi(e) != 0;
  if (const char* e = std::getenv("WINDOWS")) params.biasWindows = std::atoi(e) != 0;
  fe->setParams(params);
  sim::CameraModel cam;  // FOCAL (percent) scales the focal length: larger CCCs (the pose sampler keeps them in view)
  if (const char* e = std::getenv("FOCAL")) {
    cam.fx *= std::atoi(e) / 100.0;
    cam.fy *= std::atoi(e) / 100.0;
  }
  int truths = 0, found5 = 0, falses = 0;
  double sq = 0;
  std::vector<CentreError> errors;
  WorkTally work;
  for (int i = 0; i < frames; ++i) {
    const auto f = test::renderGoldenFrame(20261214, i, true, cam);
    if (!f) continue;
    frontend::FrontEndStats st;
    const auto& img = f->render.image;
    (void)fe->run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, *out, st);
    workOfFrame(*fe, *out, params, st, work);
    if (std::getenv("RUNS")) {
      std::printf(
          "frame %3d runs %u components %u candidates %u cccs %u work %u bounds %u + %u dropped %u noise %.1f "
          "blur %.2f clutter %d\n",
          i, st.runs, st.components, st.candidates, st.cccs, work.all.back(), st.labellingWork, st.refinementWork,
          st.refinementDropped, f->knobs.noiseSigma, f->knobs.blurSigmaPx, f->knobs.clutterCount);
    }
    const Eigen::Vector3d n = f->render.platePoses[0].R.col(2);
    const Eigen::Vector3d los = f->render.platePoses[0].t.normalized();
    const double view = std::acos(std::abs(n.dot(los))) * 180 / M_PI;
    for (const auto& o : *out) {  // detections near no truth of their kind: false CCCs
      bool matched = false;
      for (const auto& c : f->render.cccs) {
        matched =
            matched || ((o.kind == vision::CccKind::kWhite) == c.white &&
                        std::hypot(test::toDouble(o.x) - c.centrePx.x(), test::toDouble(o.y) - c.centrePx.y()) < 1.0);
      }
      if (!matched) {
        std::printf("frame %3d false %s CCC at (%.1f, %.1f) r2 %.2f\n", i,
                    o.kind == vision::CccKind::kWhite ? "white" : "black", test::toDouble(o.x), test::toDouble(o.y),
                    test::toDouble(o.outerRadiusPx));
      }
    }
    for (const auto& c : f->render.cccs) {
      if (!c.fullyInFrame || c.outerRadiusPx < 4.0) continue;
      bool found = false, cand = false;
      double bestD = 1.0;
      for (const auto& o : *out) {
        const double d = std::hypot(test::toDouble(o.x) - c.centrePx.x(), test::toDouble(o.y) - c.centrePx.y());
        if ((o.kind == vision::CccKind::kWhite) == c.white && d < bestD) {
          found = true;
          bestD = d;
        }
      }
      if (c.outerRadiusPx >= 5.0) {
        ++truths;
        found5 += found;
        if (found) sq += bestD * bestD;
        if (found) errors.push_back({c.outerRadiusPx, bestD});
      }
      if (found) continue;
      for (const auto& k : fe->candidates()) {
        if (std::hypot(test::toDouble(k.x) - c.centrePx.x(), test::toDouble(k.y) - c.centrePx.y()) < 2.0) cand = true;
      }
      std::printf(
          "frame %3d %s r2 %.2f at (%.1f, %.1f) view %4.1f dist %4.0f blur %.2f noise %.1f gain %.2f clutter %d: %s\n",
          i, c.white ? "white" : "black", c.outerRadiusPx, c.centrePx.x(), c.centrePx.y(), view,
          f->render.platePoses[0].t.norm(), f->knobs.blurSigmaPx, f->knobs.noiseSigma, f->knobs.gain,
          f->knobs.clutterCount, cand ? "refinement" : "mask");
      if (std::getenv("DUMP") && std::atoi(std::getenv("DUMP")) == i) {
        const auto& m = fe->mask(std::getenv("MASK") == nullptr        ? frontend::MaskStage::kThresholded
                                 : std::atoi(std::getenv("MASK")) == 1 ? frontend::MaskStage::kWhiteCcc
                                                                       : frontend::MaskStage::kBlackCcc);
        const int cx = int(std::lround(c.centrePx.x())), cy = int(std::lround(c.centrePx.y())),
                  R = int(c.outerRadiusPx * 1.8) + 2;
        for (int y = std::max(0, cy - R); y <= std::min(img.height - 1, cy + R); ++y) {
          for (int x = std::max(0, cx - R); x <= std::min(img.width - 1, cx + R); ++x)
            std::printf("%c", m.get(x, y) ? '#' : '.');
          std::printf("   ");
          for (int x = std::max(0, cx - R); x <= std::min(img.width - 1, cx + R); ++x)
            std::printf("%4d", img.pixels[y * img.width + x]);
          std::printf("\n");
        }
      }
    }
  }
  std::printf("recall %d/%d = %.4f rms %.4f\n", found5, truths, double(found5) / truths, std::sqrt(sq / found5));
  printErrorStats(errors);
  printWork(work);
  if (std::getenv("CLUTTER")) {
    for (int i = 0; i < 100; ++i) {
      const auto f = test::renderGoldenFrame(20261214 + 1, i, false);
      frontend::FrontEndStats st;
      const auto& img = f->render.image;
      (void)fe->run(ConstGreyView{img.pixels.data(), img.width, img.height, img.width}, CccGeometry{}, *out, st);
      falses += int(out->size());
    }
    std::printf("clutter falses %d\n", falses);
  }
  return 0;
}
