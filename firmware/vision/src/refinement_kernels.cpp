#include "vision/refinement_kernels.hpp"

#include "refinement_kernels_impl.hpp"

namespace arreg::vision {
namespace detail {
void weightSpanScalar(const uint8_t* row, int stepBytes, int lo, int a, int b, const WeightLine& line, int64_t& w,
                      int64_t& wk) {
  for (int x = a; x <= b; ++x) {
    const int64_t k = x - lo;
    const int64_t wr = weightAt(line, k, row[std::ptrdiff_t(x) * stepBytes]);
    w += wr;
    wk += wr * k;
  }
}

void weightRangeScalar(const uint8_t* row, int stepBytes, int lo, int from, int to, int ia, int ib,
                       const WeightLine& line, WeightTotals& out) {
  if (from > to) return;
  if (ia > ib || ib < from || ia > to) {
    weightSpanScalar(row, stepBytes, lo, from, to, line, out.w, out.wk);
    return;
  }
  const int i0 = ia > from ? ia : from, i1 = ib < to ? ib : to;
  int64_t w = 0, wk = 0;
  weightSpanScalar(row, stepBytes, lo, i0, i1, line, w, wk);
  out.inW += w;
  out.inWK += wk;
  out.w += w;
  out.wk += wk;
  weightSpanScalar(row, stepBytes, lo, from, i0 - 1, line, out.w, out.wk);
  weightSpanScalar(row, stepBytes, lo, i1 + 1, to, line, out.w, out.wk);
}

void weightRowScalar(const uint8_t* row, int stepBytes, int /*width*/, int lo, int a, int b, int ia, int ib,
                     const WeightLine& line, WeightTotals& out) {
  out = WeightTotals{};
  weightRangeScalar(row, stepBytes, lo, a, b, ia, ib, line, out);
}

void levelRowScalar(const uint8_t* row, int stepBytes, int /*width*/, int lo, int hi, int64_t u0, const LevelLine& line,
                    LevelTotals& centre, LevelTotals& ring) {
  centre = LevelTotals{};
  ring = LevelTotals{};
  uint64_t q = uint64_t(line.q0), dq = uint64_t(line.dq0);
  for (int x = lo; x <= hi; ++x, q += dq, dq += uint64_t(line.ddq)) {
    const int64_t qs = int64_t(q), u = u0 + (x - lo), grey = row[std::ptrdiff_t(x) * stepBytes];
    LevelTotals* s = nullptr;
    if (qs <= line.tCore || (qs >= line.tSurLo && qs <= line.tSurHi)) {
      s = &centre;
    } else if (qs >= line.tRingLo && qs <= line.tRingHi) {
      s = &ring;
    }
    if (s == nullptr) continue;
    ++s->n;
    s->su += u;
    s->suu += u * u;
    s->si += grey;
    s->sui += u * grey;
  }
}

void weightRowByFormScalar(const uint8_t* row, int stepBytes, int /*width*/, int lo, int hi, const WeightLine& line,
                           const WeightForm& form, WeightTotals& out) {
  out = WeightTotals{};
  uint64_t q = uint64_t(form.q0), dq = uint64_t(form.dq0);
  for (int x = lo; x <= hi; ++x, q += dq, dq += uint64_t(form.ddq)) {
    if (int64_t(q) > form.tOut) continue;
    const int64_t k = x - lo, wr = weightAt(line, k, row[std::ptrdiff_t(x) * stepBytes]);
    out.w += wr;
    out.wk += wr * k;
    if (int64_t(q) > form.tIn) continue;
    ++out.inN;
    out.inK += k;
    out.inW += wr;
    out.inWK += wr * k;
  }
}

const RefinementKernels kScalarRefinementKernels{"scalar",
                                                 weightRowScalar,
                                                 levelRowScalar,
                                                 weightRowByFormScalar,
                                                 false,
                                                 levelRowsEach<levelRowScalar>,
                                                 weightRowsEach<weightRowByFormScalar>};

}  // namespace detail

namespace {

struct KernelTable {
  RefinementKernels all[3];
  int count = 0;
  KernelTable()
      : all{detail::kScalarRefinementKernels, detail::kScalarRefinementKernels, detail::kScalarRefinementKernels} {
    all[count++] = detail::kScalarRefinementKernels;
#if defined(__x86_64__)
    const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) all[count++] = detail::kAvx2RefinementKernels;
    // libgcc's feature bits include the OS's support for the 512-bit register state (XGETBV)
    if (avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq")) {
      all[count++] = detail::kAvx512RefinementKernels;
    }
#endif
#if defined(__aarch64__)
    all[count++] = detail::kNeonRefinementKernels;  // Advanced SIMD is mandatory on AArch64
#endif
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
