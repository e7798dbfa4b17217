#include "vision/candidate_merge.hpp"

namespace arreg::vision {
namespace {

/// |a - b|^2 <= tol^2 r2^2 with r2^2 = area(b) / pi (pi ~ 355/113): in integers, px Q16 centroids.
bool sameCcc(const CccCandidate& a, const CccCandidate& b, Q16 tolRel) {
  if (a.kind != b.kind) return false;
  const Int128 dx = int64_t(a.x.raw()) - b.x.raw(), dy = int64_t(a.y.raw()) - b.y.raw();
  const Int128 d2 = dx * dx + dy * dy;            // px^2 Q32
  const Int128 t = tolRel.raw();                  // Q16
  const Int128 area = b.centreArea + b.ringArea;  // px^2
  return d2 * 355 <= t * t * area * 113;
}

}  // namespace

Status<VisionError> run(const CandidateMergeInput& in, CandidateMergeOutput& out) {
  if (in.candidates == nullptr || in.params == nullptr) return VisionError::kBadInput;
  const std::size_t kept = out.merged.size();  // candidates of one mask never duplicate each other
  for (const CccCandidate& c : *in.candidates) {
    bool duplicate = false;
    for (std::size_t k = 0; k < kept && !duplicate; ++k) duplicate = sameCcc(c, out.merged[k], in.params->mergeTolRel);
    if (duplicate) {
      ++out.duplicates;
      continue;
    }
    (void)out.merged.push_back(c);  // a full vector refuses and counts; reported below
  }
  if (out.merged.overflowCount() != 0) return VisionError::kCandidateOverflow;
  return Status<VisionError>::ok();
}

}  // namespace arreg::vision
