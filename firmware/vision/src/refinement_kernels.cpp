#include "vision/refinement_kernels.hpp"

#include "refinement_kernels_impl.hpp"

namespace arreg::vision {
namespace detail {
namespace {

void greySpanScalar(const uint8_t* p, int stepBytes, int n, GreySums& out) {
  int64_t s = 0, sk = 0;
  for (int k = 0; k < n; ++k) {
    const int64_t g = p[std::ptrdiff_t(k) * stepBytes];
    s += g;
    sk += k * g;
  }
  out = GreySums{s, sk};
}

}  // namespace

void weightSpanScalar(const uint8_t* row, int stepBytes, int lo, int a, int b, const WeightLine& line,
                      WeightTotals& acc) {
  int64_t w = 0, wk = 0;
  for (int x = a; x <= b; ++x) {
    const int64_t k = x - lo;
    const int64_t wr = weightAt(line, k, row[std::ptrdiff_t(x) * stepBytes]);
    w += wr;
    wk += wr * k;
  }
  acc.w += w;
  acc.wk += wk;
}

const RefinementKernels kScalarRefinementKernels{"scalar", greySpanScalar, weightSpanScalar};

}  // namespace detail

namespace {

struct KernelTable {
  RefinementKernels all[2];
  int count = 0;
  KernelTable() : all{detail::kScalarRefinementKernels, detail::kScalarRefinementKernels} {
    all[count++] = detail::kScalarRefinementKernels;
  }
};

const KernelTable& table() {
  static const KernelTable t;  // built once, in static storage
  return t;
}

}  // namespace

const RefinementKernels* availableRefinementKernels(int& count) {
  count = table().count;
  return table().all;
}

const RefinementKernels& refinementKernels() { return table().all[table().count - 1]; }

}  // namespace arreg::vision
