// The refinement's interval and row-kernel sums against the per-pixel reference (refinement_sums.hpp), and every
// weight- and level-kernel implementation this CPU runs (AVX2 and AVX-512 on x86-64, NEON on aarch64, also under
// qemu-aarch64) against the scalar one,
// bit for bit: random windows (centres, covariances from round to very elongated and tilted, radius ratios, frame
// edges cutting the window, grey and YUYV frames), random and extreme level planes (the kernels' lane-range checks
// on both sides), and random rows for the kernels (every range, inner ranges, row ends).
// Seed: ARREG_PROPERTY_SEED from the environment, else a fixed default; it is printed by every test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "core/fixed.hpp"
#include "vision/refinement_kernels.hpp"
#include "vision/refinement_sums.hpp"

namespace arreg {
namespace {

using vision::refine::Ellipse;
using vision::refine::Plane;
using vision::refine::PlaneSums;
using vision::refine::WeightSums;
using vision::refine::Window;

uint64_t seed() {
  const char* env = std::getenv("ARREG_PROPERTY_SEED");
  const uint64_t s = env != nullptr ? std::strtoull(env, nullptr, 10) : 20261214;
  std::printf("[ seed     ] ARREG_PROPERTY_SEED=%llu\n", static_cast<unsigned long long>(s));
  return s;
}

struct Frame {
  std::vector<uint8_t> bytes;
  vision::LumaView view;
};

/// A frame of noise over a bright disc and a dark ring (so the zones see edges), grey or YUYV.
Frame makeFrame(std::mt19937& rng, int width, int height, int step, double cx, double cy, double r) {
  Frame f;
  const std::ptrdiff_t stride = std::ptrdiff_t(width) * step + std::ptrdiff_t(rng() % 9);
  f.bytes.assign(std::size_t(stride) * std::size_t(height), 0);
  std::uniform_int_distribution<int> noise(-20, 20);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double d = std::hypot(x - cx, y - cy) / r;
      const int base = d < 0.5 ? 220 : (d < 1.0 ? 40 : 200);
      for (int b = 0; b < step; ++b) {
        f.bytes[std::size_t(y * stride + x * step + b)] = uint8_t(std::clamp(base + noise(rng), 0, 255));
      }
    }
  }
  f.view = vision::LumaView{f.bytes.data(), width, height, stride, step};
  return f;
}

/// A random window: centre anywhere in (and a little outside) the frame, outer radius 3..60 px, axis ratio down
/// to 1:6, any tilt; zones from a radius ratio in 0.3..0.8 (as refinement.cpp's zonesFor), or shuffled; row
/// strides 1..7.
Window makeWindow(std::mt19937& rng, int width, int height, double& cx, double& cy, double& r) {
  std::uniform_real_distribution<double> u(0, 1);
  r = 3 + 57 * u(rng) * u(rng);
  cx = -10 + (width + 20) * u(rng);
  cy = -10 + (height + 20) * u(rng);
  const double ratio = 1 - 0.83 * u(rng) * u(rng), angle = 3.14159 * u(rng);
  const double a2 = r * r / 4, b2 = a2 * ratio * ratio;  // variances of a filled disc of radius r: r^2 / 4
  const double c = std::cos(angle), s = std::sin(angle);
  Window w;
  w.e.mxQ8 = std::llround(cx * 256);
  w.e.myQ8 = std::llround(cy * 256);
  w.e.cxx = std::max<int64_t>(1, std::llround((a2 * c * c + b2 * s * s) * 256));
  w.e.cyy = std::max<int64_t>(1, std::llround((a2 * s * s + b2 * c * c) * 256));
  w.e.cxy = std::llround((a2 - b2) * c * s * 256);
  w.e.det = w.e.cxx * w.e.cyy - w.e.cxy * w.e.cxy;
  if (w.e.det <= 0) {
    w.e.cxy = 0;
    w.e.det = w.e.cxx * w.e.cyy;
  }
  w.e.spanQ24 = int64_t((Int128(w.e.det) << 24) / (Int128(w.e.cyy) * w.e.cyy));
  const double rho = 0.3 + 0.5 * u(rng), wd = 1 - rho;
  auto q16 = [](double s) { return std::llround(s * s * 65536); };
  w.z = {q16(rho / 2),       q16(rho + wd / 4),  q16(rho + 0.75 * wd), q16(1 + wd / 4),
         q16(1 + 0.75 * wd), q16((1 + rho) / 2), q16(1 + wd / 2)};
  if (rng() % 16 == 0) std::swap(w.z.core, w.z.surroundLo);  // unordered zones: the reference decides
  w.x0 = int(std::lround(cx));
  w.y0 = int(std::lround(cy));
  // row strides (refinement.cpp samples the rows of large CCCs): every row in half of the windows
  w.levelStride = rng() % 2 == 0 ? 1 : 2 + int(rng() % 6);
  w.weightStride = rng() % 2 == 0 ? 1 : 2 + int(rng() % 6);
  return w;
}

void expectSame(const PlaneSums& a, const PlaneSums& b, int trial) {
  EXPECT_EQ(a.n, b.n) << trial;
  EXPECT_EQ(a.su, b.su) << trial;
  EXPECT_EQ(a.sv, b.sv) << trial;
  EXPECT_EQ(a.suu, b.suu) << trial;
  EXPECT_EQ(a.suv, b.suv) << trial;
  EXPECT_EQ(a.svv, b.svv) << trial;
  EXPECT_EQ(a.si, b.si) << trial;
  EXPECT_EQ(a.sui, b.sui) << trial;
  EXPECT_EQ(a.svi, b.svi) << trial;
}

void expectSame(const WeightSums& a, const WeightSums& b, int trial) {
  EXPECT_EQ(a.ring, b.ring) << trial;
  EXPECT_EQ(a.ringU, b.ringU) << trial;
  EXPECT_EQ(a.ringV, b.ringV) << trial;
  EXPECT_EQ(a.inN, b.inN) << trial;
  EXPECT_EQ(a.inU, b.inU) << trial;
  EXPECT_EQ(a.inV, b.inV) << trial;
  EXPECT_EQ(a.inW, b.inW) << trial;
  EXPECT_EQ(a.inWU, b.inWU) << trial;
  EXPECT_EQ(a.inWV, b.inWV) << trial;
}

/// Level planes C and R: a CCC's (grey 30..230 Q16, gentle slopes), or an extreme one past the kernels' lanes.
Plane makePlane(std::mt19937& rng, bool extreme) {
  std::uniform_int_distribution<int64_t> level(30 << 16, 230 << 16), slope(-(3 << 16), 3 << 16);
  Plane p{level(rng), slope(rng), slope(rng)};
  if (extreme) p.a = (rng() % 2 ? 1 : -1) * (int64_t(1) << (31 + rng() % 6));
  return p;
}

TEST(RefinementSums, IntervalsEqualThePerPixelReference) {
  std::mt19937 rng{uint32_t(seed())};
  int trials = 0, nonEmpty = 0;
  for (int t = 0; t < 1500; ++t) {
    const int width = 40 + int(rng() % 200), height = 30 + int(rng() % 150), step = rng() % 4 == 0 ? 2 : 1;
    double cx, cy, r;
    const Window w = makeWindow(rng, width, height, cx, cy, r);
    const Frame f = makeFrame(rng, width, height, step, cx, cy, r);
    PlaneSums c0, r0, c1, r1;
    vision::refine::levelSumsReference(f.view, w, c0, r0);
    vision::refine::levelSums(f.view, w, c1, r1);
    expectSame(c0, c1, t);
    expectSame(r0, r1, t);
    PlaneSums c2, r2;  // the interval ends, what levelSums runs where no kernel tests the form
    vision::refine::levelSumsByIntervals(f.view, w, c2, r2);
    expectSame(c0, c2, t);
    expectSame(r0, r2, t);
    const Plane pc = makePlane(rng, rng() % 10 == 0), pr = makePlane(rng, false);
    const int64_t minDiff = int64_t(1 + rng() % 20) << 15;
    WeightSums s0, s1;
    vision::refine::weightSumsReference(f.view, w, pc, pr, minDiff, s0);
    vision::refine::weightSums(f.view, w, pc, pr, minDiff, s1);
    expectSame(s0, s1, t);
    WeightSums s2;
    vision::refine::weightSumsByIntervals(f.view, w, pc, pr, minDiff, s2);
    expectSame(s0, s2, t);
    ++trials;
    if (c0.n > 0 && s0.inN > 0) ++nonEmpty;
    if (::testing::Test::HasFailure()) break;
  }
  std::printf("%d windows, %d with pixels in every zone\n", trials, nonEmpty);
  EXPECT_GT(nonEmpty, trials / 2);  // most windows lie in the frame: the comparison is not vacuous
}

TEST(RefinementKernels, EveryImplementationEqualsScalar) {
  std::mt19937 rng(uint32_t(seed()) + 1);
  int count = 0;
  const vision::RefinementKernels* all = vision::availableRefinementKernels(count);
  ASSERT_GE(count, 1);
  EXPECT_STREQ(all[0].name, "scalar");
  for (int i = 0; i < count; ++i) std::printf("implementation %s\n", all[i].name);
  std::vector<uint8_t> row(2 * 1280 + 16);
  for (int t = 0; t < 4000; ++t) {
    const int width = 1 + int(rng() % 1280), step = 1 + int(rng() % 2);
    for (auto& b : row) b = uint8_t(rng() % 4 == 0 ? (rng() % 2) * 255 : rng());
    const int lo = int(rng() % uint32_t(width)), a = lo + int(rng() % uint32_t(width - lo));
    const int b = a + int(rng() % uint32_t(width - a));
    int ia = a + int(rng() % uint32_t(b - a + 1)), ib = ia + int(rng() % uint32_t(b - ia + 1));
    if (rng() % 5 == 0) std::swap(ia, ib);  // empty inner range (or one pixel)
    std::uniform_int_distribution<int64_t> level(-(40 << 16), 300 << 16), slope(-(4 << 16), 4 << 16);
    vision::WeightLine line{level(rng), slope(rng), int64_t(rng() % 400000) - 200000,
                            int64_t(rng() % 40000000) - 20000000};
    if (t % 7 == 0) line.invLo = (rng() % 2 ? 1 : -1) * (int64_t(1) << (21 + rng() % 4));  // lanes too narrow
    if (t % 11 == 0) line.cStep = int64_t(rng() % (uint64_t(1) << 24)) - (int64_t(1) << 23);
    // the row buffer holds width pixels (a shorter one: the kernels must not read past it)
    const std::vector<uint8_t> exact(row.begin(), row.begin() + std::ptrdiff_t(width) * step);
    vision::WeightTotals ref;
    all[0].weightRow(exact.data(), step, width, lo, a, b, ia, ib, line, ref);
    for (int i = 1; i < count; ++i) {
      vision::WeightTotals got;
      all[i].weightRow(exact.data(), step, width, lo, a, b, ia, ib, line, got);
      ASSERT_EQ(got.w, ref.w) << all[i].name << " trial " << t;
      ASSERT_EQ(got.wk, ref.wk) << all[i].name << " trial " << t;
      ASSERT_EQ(got.inW, ref.inW) << all[i].name << " trial " << t;
      ASSERT_EQ(got.inWK, ref.inWK) << all[i].name << " trial " << t;
    }
  }
}

/// A level line whose zones cross the row: the form's minimum somewhere near the row (or off it), thresholds
/// from round numbers of the form's own values (nested, or shuffled: the classification's else-if decides).
vision::LevelLine makeLevelLine(std::mt19937& rng, int n) {
  const int64_t cyy = 1 + int64_t(rng() % (1u << 20)), ddq = cyy << 17;
  const int64_t m = int64_t(rng() % uint32_t(n + 40)) - 20;  // the minimum's pixel
  // q(k) = qm + ddq (k - m)^2 / 2 + a linear part of under a pixel's worth: dq0 = q(1) - q(0)
  const int64_t qm = int64_t(rng() % (1u << 30)) - (1 << 29);
  const uint64_t hiBits = rng(), wide = hiBits << 32 | rng();  // ddq is up to 2^37: a 64-bit draw
  const int64_t lin = int64_t(wide % uint64_t(ddq)) - ddq / 2;
  vision::LevelLine l{};
  l.ddq = ddq;
  l.q0 = qm + ddq / 2 * m * m - lin * m;
  l.dq0 = ddq / 2 * (1 - 2 * m) + lin;
  auto at = [&](int64_t k) { return l.q0 + k * l.dq0 + k * (k - 1) / 2 * ddq; };
  std::vector<int64_t> t;
  for (int i = 0; i < 5; ++i) t.push_back(at(int64_t(rng() % uint32_t(n + 1))) + int64_t(rng() % 3) - 1);
  std::sort(t.begin(), t.end());
  if (rng() % 8 == 0) std::shuffle(t.begin(), t.end(), rng);
  l.tCore = t[0];
  l.tRingLo = t[1];
  l.tRingHi = t[2];
  l.tSurLo = t[3];
  l.tSurHi = t[4];
  return l;
}

/// A random row for the kernels that test the form: width pixels (mostly short rows, a quarter up to 1280), grey
/// or YUYV, its span [lo, hi], in a buffer of exactly the row (the kernels must not read past it).
struct FormRow {
  int width = 0, step = 0, lo = 0, hi = 0;
  std::vector<uint8_t> bytes;
  /// stepBytes and rowWidth 0: drawn; else every row of a batch has the frame's step and width, as in a frame.
  FormRow(std::mt19937& rng, int trial, int stepBytes = 0, int rowWidth = 0) {
    width = rowWidth != 0 ? rowWidth : 1 + int(rng() % (trial % 4 == 0 ? 1280 : 90));
    step = stepBytes != 0 ? stepBytes : 1 + int(rng() % 2);
    bytes.resize(std::size_t(width) * std::size_t(step));
    for (auto& b : bytes) b = uint8_t(rng() % 4 == 0 ? (rng() % 2) * 255 : rng());
    lo = int(rng() % uint32_t(width));
    hi = lo + int(rng() % uint32_t(width - lo));
  }
};

/// A row of a batch for LevelRowsFn / WeightRowsFn: `shape`'s parabola shifted by up to 30 pixels (so that the
/// batch's shared thresholds cross it), and u0 and v in [-limit, limit] (the AVX-512 lanes' bounds are 200).
struct BatchRowForm {
  int64_t q, dq;
  int32_t u0, v;
};
BatchRowForm batchRowForm(std::mt19937& rng, const vision::LevelLine& shape, int limit) {
  const int64_t shift = int64_t(rng() % 61) - 30;
  const uint64_t q = uint64_t(shape.q0) + uint64_t(shift) * uint64_t(shape.dq0) +
                     uint64_t(shift * (shift - 1) / 2) * uint64_t(shape.ddq);
  const int64_t dq = int64_t(uint64_t(shape.dq0) + uint64_t(shift) * uint64_t(shape.ddq));
  const int32_t u0 = int32_t(rng() % uint32_t(2 * limit + 1)) - limit;
  const int32_t v = int32_t(rng() % uint32_t(2 * limit + 1)) - limit;
  return BatchRowForm{int64_t(q), dq, u0, v};
}

/// A window's rows for LevelRowsFn / WeightRowsFn: up to kRowBatch of them (past it now and then), with a frame's
/// step and width, one line's shape for their parabolas (batchRowForm), and u0 and v within `limit`: mostly the
/// AVX-512 lanes' 200, sometimes past it, so that both ways of a kernel run.
struct Batch {
  int limit = 0, step = 0, width = 0;
  vision::LevelLine shape;
  std::vector<FormRow> rows;
};
Batch drawBatch(std::mt19937& rng, int t) {
  Batch b;
  const int n = 1 + int(rng() % (t % 9 == 0 ? 40 : vision::kRowBatch));
  b.limit = t % 5 == 0 ? 400 : 200;
  b.step = 1 + int(rng() % 2);
  b.shape = makeLevelLine(rng, 60);
  b.width = 1 + int(rng() % (t % 4 == 0 ? 1280 : 90));
  for (int i = 0; i < n; ++i) b.rows.emplace_back(rng, t + i, b.step, b.width);
  return b;
}

TEST(RefinementKernels, EveryLevelRowEqualsScalar) {
  std::mt19937 rng(uint32_t(seed()) + 2);
  int count = 0;
  const vision::RefinementKernels* all = vision::availableRefinementKernels(count);
  ASSERT_GE(count, 1);
  int64_t centrePixels = 0, ringPixels = 0;
  for (int t = 0; t < 4000; ++t) {
    const FormRow row(rng, t);
    const int64_t u0 = int64_t(rng() % 2000) - 1000;
    const vision::LevelLine line = makeLevelLine(rng, row.hi - row.lo + 1);
    vision::LevelTotals c0, r0;
    all[0].levelRow(row.bytes.data(), row.step, row.width, row.lo, row.hi, u0, line, c0, r0);
    centrePixels += c0.n;
    ringPixels += r0.n;
    for (int i = 1; i < count; ++i) {
      vision::LevelTotals c1, r1;
      all[i].levelRow(row.bytes.data(), row.step, row.width, row.lo, row.hi, u0, line, c1, r1);
      for (auto [a, b] : {std::pair{&c0, &c1}, std::pair{&r0, &r1}}) {
        ASSERT_EQ(a->n, b->n) << all[i].name << " trial " << t;
        ASSERT_EQ(a->su, b->su) << all[i].name << " trial " << t;
        ASSERT_EQ(a->suu, b->suu) << all[i].name << " trial " << t;
        ASSERT_EQ(a->si, b->si) << all[i].name << " trial " << t;
        ASSERT_EQ(a->sui, b->sui) << all[i].name << " trial " << t;
      }
    }
  }
  std::printf("%lld centre and %lld ring pixels\n", (long long)centrePixels, (long long)ringPixels);
  EXPECT_GT(centrePixels, 10000);  // the zones cross the rows: not vacuous
  EXPECT_GT(ringPixels, 10000);
}

TEST(RefinementKernels, EveryLevelRowsEqualsScalar) {
  std::mt19937 rng(uint32_t(seed()) + 4);
  int count = 0;
  const vision::RefinementKernels* all = vision::availableRefinementKernels(count);
  ASSERT_GE(count, 1);
  int64_t centrePixels = 0, ringPixels = 0;
  for (int t = 0; t < 400; ++t) {
    const Batch b = drawBatch(rng, t);
    const vision::LevelLine& zones = b.shape;  // the zones of one line
    const int step = b.step, width = b.width;
    std::vector<vision::LevelRowSpan> spans;
    for (const FormRow& row : b.rows) {
      const BatchRowForm f = batchRowForm(rng, zones, b.limit);
      spans.push_back(vision::LevelRowSpan{row.bytes.data(), f.q, f.dq, row.lo, row.hi, f.u0, f.v});
    }
    vision::refine::PlaneSums c0, r0;
    all[0].levelRows(step, width, zones, spans.data(), int(spans.size()), c0, r0);
    centrePixels += c0.n;
    ringPixels += r0.n;
    for (int i = 1; i < count; ++i) {
      vision::refine::PlaneSums c1, r1;
      all[i].levelRows(step, width, zones, spans.data(), int(spans.size()), c1, r1);
      SCOPED_TRACE(all[i].name);
      expectSame(c0, c1, t);
      expectSame(r0, r1, t);
      if (::testing::Test::HasFailure()) return;
    }
  }
  std::printf("%lld centre and %lld ring pixels\n", (long long)centrePixels, (long long)ringPixels);
  EXPECT_GT(centrePixels, 10000);  // not vacuous
  EXPECT_GT(ringPixels, 10000);
}

TEST(RefinementKernels, EveryWeightRowsEqualsScalar) {
  std::mt19937 rng(uint32_t(seed()) + 5);
  int count = 0;
  const vision::RefinementKernels* all = vision::availableRefinementKernels(count);
  ASSERT_GE(count, 1);
  int64_t innerPixels = 0, weighted = 0;
  for (int t = 0; t < 400; ++t) {
    // as EveryLevelRowsEqualsScalar, and lines whose 1/(C - R) or C are too wide for the lanes
    const Batch b = drawBatch(rng, t);
    const vision::LevelLine& shape = b.shape;
    const int step = b.step, width = b.width;
    vision::WeightForm zones{0, 0, shape.ddq, shape.tRingHi, shape.tSurHi};
    if (rng() % 8 == 0) std::swap(zones.tIn, zones.tOut);
    std::vector<vision::WeightRowSpan> spans;
    std::uniform_int_distribution<int64_t> level(-(40 << 16), 300 << 16), slope(-(4 << 16), 4 << 16);
    for (const FormRow& row : b.rows) {
      const BatchRowForm f = batchRowForm(rng, shape, b.limit);
      vision::WeightLine line{level(rng), slope(rng), int64_t(rng() % 400000) - 200000,
                              int64_t(rng() % 40000000) - 20000000};
      if (t % 7 == 0) line.invLo = (rng() % 2 ? 1 : -1) * (int64_t(1) << (21 + rng() % 4));
      // C past int32
      if (t % 11 == 0) line.cLo = (rng() % 2 ? 1 : -1) * ((int64_t(1) << 31) + int64_t(rng() % 1000000));
      spans.push_back(vision::WeightRowSpan{row.bytes.data(), line, f.q, f.dq, row.lo, row.hi, f.u0, f.v});
    }
    vision::refine::WeightSums s0;
    all[0].weightRows(step, width, zones, spans.data(), int(spans.size()), s0);
    innerPixels += s0.inN;
    weighted += s0.ring != 0 ? 1 : 0;
    for (int i = 1; i < count; ++i) {
      vision::refine::WeightSums s1;
      all[i].weightRows(step, width, zones, spans.data(), int(spans.size()), s1);
      SCOPED_TRACE(all[i].name);
      expectSame(s0, s1, t);
      if (::testing::Test::HasFailure()) return;
    }
  }
  std::printf("%lld batches with weight, %lld inner pixels\n", (long long)weighted, (long long)innerPixels);
  EXPECT_GT(weighted, 200);  // not vacuous
  EXPECT_GT(innerPixels, 10000);
}

TEST(RefinementKernels, EveryWeightRowByFormEqualsScalar) {
  std::mt19937 rng(uint32_t(seed()) + 3);
  int count = 0;
  const vision::RefinementKernels* all = vision::availableRefinementKernels(count);
  ASSERT_GE(count, 1);
  int64_t outerPixels = 0, innerPixels = 0;
  for (int t = 0; t < 4000; ++t) {
    const FormRow row(rng, t);
    const vision::LevelLine zones = makeLevelLine(rng, row.hi - row.lo + 1);  // its form and two of its thresholds
    vision::WeightForm form{zones.q0, zones.dq0, zones.ddq, zones.tRingHi, zones.tSurHi};
    if (rng() % 8 == 0) std::swap(form.tIn, form.tOut);  // an inner zone past the outer one: only its part inside
    std::uniform_int_distribution<int64_t> level(-(40 << 16), 300 << 16), slope(-(4 << 16), 4 << 16);
    vision::WeightLine line{level(rng), slope(rng), int64_t(rng() % 400000) - 200000,
                            int64_t(rng() % 40000000) - 20000000};
    if (t % 7 == 0) line.invLo = (rng() % 2 ? 1 : -1) * (int64_t(1) << (21 + rng() % 4));  // lanes too narrow
    vision::WeightTotals ref;
    all[0].weightRowByForm(row.bytes.data(), row.step, row.width, row.lo, row.hi, line, form, ref);
    outerPixels += ref.w != 0 ? 1 : 0;
    innerPixels += ref.inN;
    for (int i = 1; i < count; ++i) {
      vision::WeightTotals got;
      all[i].weightRowByForm(row.bytes.data(), row.step, row.width, row.lo, row.hi, line, form, got);
      ASSERT_EQ(got.w, ref.w) << all[i].name << " trial " << t;
      ASSERT_EQ(got.wk, ref.wk) << all[i].name << " trial " << t;
      ASSERT_EQ(got.inW, ref.inW) << all[i].name << " trial " << t;
      ASSERT_EQ(got.inWK, ref.inWK) << all[i].name << " trial " << t;
      ASSERT_EQ(got.inN, ref.inN) << all[i].name << " trial " << t;
      ASSERT_EQ(got.inK, ref.inK) << all[i].name << " trial " << t;
    }
  }
  std::printf("%lld rows with weight, %lld inner pixels\n", (long long)outerPixels, (long long)innerPixels);
  EXPECT_GT(outerPixels, 1000);  // not vacuous
  EXPECT_GT(innerPixels, 10000);
}

}  // namespace
}  // namespace arreg
