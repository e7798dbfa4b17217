#include "frontend/roi_seeds.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>

#include "core/int128.hpp"
#include "vision/refinement.hpp"
#include "vision/refinement_budget.hpp"

namespace arreg::frontend {
namespace {

struct Vec {
  int64_t x = 0, y = 0;
};

/// Q32 to Q8 (raw int64), rounded to nearest.
int64_t toQ8(Q32 v) { return (v.raw() + (int64_t(1) << 23)) >> 24; }

/// The mean sides of quadrilateral P0..P3, Q8: u along P0 -> P1 (and P3 -> P2), v along P0 -> P3 (and P1 -> P2).
void meanSides(const std::array<Point2, 5>& p, Vec& u, Vec& v) {
  const int64_t x0 = toQ8(p[0].x), y0 = toQ8(p[0].y), x1 = toQ8(p[1].x), y1 = toQ8(p[1].y);
  const int64_t x2 = toQ8(p[2].x), y2 = toQ8(p[2].y), x3 = toQ8(p[3].x), y3 = toQ8(p[3].y);
  u = {x1 - x0 + x2 - x3, y1 - y0 + y2 - y3};
  v = {x3 - x0 + x2 - x1, y3 - y0 + y2 - y1};
}

/// The normalised shape A A^T / |det A| of the affine map A = D M^-1 taking the model's mean sides (columns of M)
/// to the image's (columns of D), Q16; false when either is degenerate.
/// With adj(M) = det(M) M^-1: A A^T / |det A| = B B^T / (|det D| |det M|), B = D adj(M).
bool shapeQ16(const Vec& du, const Vec& dv, const Vec& mu, const Vec& mv, std::array<int64_t, 3>& s) {
  const int64_t detD = du.x * dv.y - du.y * dv.x, detM = mu.x * mv.y - mu.y * mv.x;
  if (detD == 0 || detM == 0) return false;
  // adj(M) = [[mv.y, -mv.x], [-mu.y, mu.x]]; B = D adj(M), D = [[du.x, dv.x], [du.y, dv.y]]
  const Int128 b00 = Int128(du.x) * mv.y - Int128(dv.x) * mu.y, b01 = -Int128(du.x) * mv.x + Int128(dv.x) * mu.x;
  const Int128 b10 = Int128(du.y) * mv.y - Int128(dv.y) * mu.y, b11 = -Int128(du.y) * mv.x + Int128(dv.y) * mu.x;
  const Int128 den = Int128(std::llabs(detD)) * std::llabs(detM);
  s[0] = int64_t(((b00 * b00 + b01 * b01) << 16) / den);
  s[1] = int64_t(((b00 * b10 + b01 * b11) << 16) / den);
  s[2] = int64_t(((b10 * b10 + b11 * b11) << 16) / den);
  return s[0] > 0 && s[2] > 0;
}

/// The seed of one CCC at (x, y) Q16 px with ring radius r (Q16 px) and normalised shape s (Q16).
vision::CccCandidate seedAt(int64_t x, int64_t y, Q16 r, const std::array<int64_t, 3>& s, Q32 areaRatio) {
  vision::CccCandidate c;
  c.kind = vision::CccKind::kWhite;
  c.x = Q16::fromRaw(int32_t(x));
  c.y = Q16::fromRaw(int32_t(y));
  const int64_t rSqQ8 = (int64_t(r.raw()) * r.raw()) >> 24;  // px^2 Q8
  c.covXXQ8 = (rSqQ8 * s[0]) >> 18;                          // r^2 / 4 s
  c.covXYQ8 = (rSqQ8 * s[1]) >> 18;
  c.covYYQ8 = (rSqQ8 * s[2]) >> 18;
  const int64_t area = (rSqQ8 * 355 / 113 + 128) >> 8;  // pi r^2, px
  c.centreArea = int64_t((Int128(area) * areaRatio.raw()) >> 32);
  c.ringArea = area - c.centreArea;
  return c;
}

bool noSeeds(IVector<vision::CccCandidate>& out) {
  out.clear();
  return false;
}

}  // namespace

bool seedCandidates(const RoiPredictOutput& prediction, const TargetModel& target, IVector<vision::CccCandidate>& out) {
  out.clear();
  const Q32 ratio = target.ccc.innerRadiusMm / target.ccc.outerRadiusMm;
  const Q32 areaRatio = ratio * ratio;
  for (std::size_t k = 0; k < prediction.patterns.size(); ++k) {
    const std::size_t index = prediction.patterns[k];
    if (index >= target.patterns.size()) return noSeeds(out);
    Vec du, dv, mu, mv;
    meanSides(prediction.predictedPx[k], du, dv);
    meanSides(target.patterns[index].pointsMm, mu, mv);
    std::array<int64_t, 3> shape{};
    if (!shapeQ16(du, dv, mu, mv, shape)) return noSeeds(out);
    for (std::size_t i = 0; i < 5; ++i) {
      const Point2& p = prediction.predictedPx[k][i];
      const vision::CccCandidate c =
          seedAt(p.x.raw() >> 16, p.y.raw() >> 16, prediction.predictedRadiusPx[k][i], shape, areaRatio);
      if (!out.push_back(c)) return noSeeds(out);
    }
  }
  return true;
}

bool seedsConfirmed(const RoiPredictOutput& prediction, const IVector<vision::Ccc>& cccs) {
  if (cccs.size() != 5 * prediction.patterns.size()) return false;
  for (std::size_t k = 0; k < prediction.patterns.size(); ++k) {
    for (std::size_t i = 0; i < 5; ++i) {
      const int64_t predicted = prediction.predictedRadiusPx[k][i].raw();
      const int64_t measured = cccs[5 * k + i].outerRadiusPx.raw();
      if (4 * std::llabs(measured - predicted) > predicted) return false;
    }
  }
  return true;
}

void prefetchSeedWindows(const vision::LumaView& frame, const IVector<vision::CccCandidate>& seeds) {
  constexpr std::ptrdiff_t kLine = 64;
  for (const vision::CccCandidate& c : seeds) {
    // r2 = 2 sqrt(var); 1.5 r2 = 3 sqrt(var) (var px^2 Q8: sqrt in px Q4)
    const int hx = int(3 * detail::isqrtRound<uint64_t>(uint64_t(c.covXXQ8)) >> 4) + 2;
    const int hy = int(3 * detail::isqrtRound<uint64_t>(uint64_t(c.covYYQ8)) >> 4) + 2;
    const int cx = int(c.x.roundToInt()), cy = int(c.y.roundToInt());
    const int x0 = std::max(cx - hx, 0), x1 = std::min(cx + hx, frame.width - 1);
    const int y0 = std::max(cy - hy, 0), y1 = std::min(cy + hy, frame.height - 1);
    if (x0 > x1) continue;
    const std::ptrdiff_t a = (std::ptrdiff_t(x0) * frame.stepBytes) & ~(kLine - 1);
    const std::ptrdiff_t b = std::ptrdiff_t(x1) * frame.stepBytes;
    for (int y = y0; y <= y1; ++y) {
      const uint8_t* row = frame.row(y);
      for (std::ptrdiff_t o = a; o <= b; o += kLine) __builtin_prefetch(row + o);
    }
  }
}

bool refineSeeds(const vision::LumaView& frame, const RoiPredictOutput& prediction, const TargetModel& target,
                 const vision::Params& params, IVector<vision::CccCandidate>& seeds, IVector<vision::Ccc>& cccs,
                 uint32_t& recentred, uint32_t* refinementWork) {
  cccs.clear();
  if (refinementWork != nullptr) *refinementWork = 0;
  if (!seedCandidates(prediction, target, seeds)) return false;
  const vision::RefinementKept kept =
      vision::keepWithinRefinementBudget(seeds, params, vision::frameRefinementBudget(frame.width, frame.height, 0),
                                         true);  // no labelling
  if (refinementWork != nullptr) *refinementWork = kept.work;
  prefetchSeedWindows(frame, seeds);
  vision::RefinementOutput refined{&cccs};
  // a refusal (the output full) leaves seeds unrefined, which seedsConfirmed would refuse as well
  const Status<vision::VisionError> r = vision::run(vision::RefinementInput{frame, &seeds, &params, true}, refined);
  recentred += refined.recentred;
  return r && seedsConfirmed(prediction, cccs);
}

}  // namespace arreg::frontend
