// Candidate merge: one CCC found on several masks is kept once (the first); different kinds and distinct CCCs are
// kept apart; a full list reports overflow.
#include "vision/candidate_merge.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace arreg {
namespace {

using vision::CccCandidate;
using vision::CccKind;

/// A candidate at (x, y) px with a filled area of pi r2^2 (r2 = 6 px: 113 px).
CccCandidate at(double x, double y, CccKind kind, int64_t filledArea = 113) {
  CccCandidate c;
  c.x = Q16::fromRaw(int32_t(x * 65536));
  c.y = Q16::fromRaw(int32_t(y * 65536));
  c.kind = kind;
  c.centreArea = filledArea / 4;
  c.ringArea = filledArea - c.centreArea;
  return c;
}

using List = StaticVector<CccCandidate, limits::kMaxCccCandidates>;

TEST(CandidateMerge, KeepsTheFirstOfOneCccAndSeparatesKindsAndNeighbours) {
  const vision::Params p;  // mergeTolRel 0.5: 3 px at r2 = 6 px
  auto out = std::make_unique<vision::CandidateMergeOutput>();
  out->clear();
  List mid, biased;
  ASSERT_TRUE(mid.push_back(at(50, 50, CccKind::kWhite)));
  ASSERT_TRUE(mid.push_back(at(90, 50, CccKind::kBlack)));
  ASSERT_TRUE(vision::run(vision::CandidateMergeInput{&mid, &p}, *out).isOk());
  ASSERT_TRUE(biased.push_back(at(51.5, 51.5, CccKind::kWhite)));  // 2.1 px: the same CCC
  ASSERT_TRUE(biased.push_back(at(50.5, 50, CccKind::kBlack)));    // other kind: another CCC
  ASSERT_TRUE(biased.push_back(at(50, 53.5, CccKind::kWhite)));    // 3.5 px > 3 px: another CCC
  ASSERT_TRUE(biased.push_back(at(120, 50, CccKind::kWhite)));     // new
  ASSERT_TRUE(vision::run(vision::CandidateMergeInput{&biased, &p}, *out).isOk());
  ASSERT_EQ(out->merged.size(), 5u);
  EXPECT_EQ(out->duplicates, 1u);
  EXPECT_EQ(out->merged[0].x.raw(), at(50, 50, CccKind::kWhite).x.raw());  // the first one is kept
  EXPECT_EQ(out->merged[2].kind, CccKind::kBlack);
  EXPECT_EQ(out->merged[3].y.raw(), at(50, 53.5, CccKind::kWhite).y.raw());
}

TEST(CandidateMerge, ToleranceScalesWithTheKeptRingsSize) {
  vision::Params p;
  auto out = std::make_unique<vision::CandidateMergeOutput>();
  out->clear();
  List big, near;
  ASSERT_TRUE(big.push_back(at(100, 100, CccKind::kWhite, 1257)));  // r2 = 20 px: tolerance 10 px
  ASSERT_TRUE(vision::run(vision::CandidateMergeInput{&big, &p}, *out).isOk());
  ASSERT_TRUE(near.push_back(at(108, 100, CccKind::kWhite)));
  ASSERT_TRUE(vision::run(vision::CandidateMergeInput{&near, &p}, *out).isOk());
  EXPECT_EQ(out->merged.size(), 1u);
  p.mergeTolRel = Q16::fromRatio(1, 4);  // 5 px
  ASSERT_TRUE(vision::run(vision::CandidateMergeInput{&near, &p}, *out).isOk());
  EXPECT_EQ(out->merged.size(), 2u);
}

TEST(CandidateMerge, OverflowAndBadInput) {
  const vision::Params p;
  auto out = std::make_unique<vision::CandidateMergeOutput>();
  out->clear();
  auto many = std::make_unique<List>();
  for (std::size_t k = 0; k < limits::kMaxCccCandidates; ++k) {
    ASSERT_TRUE(many->push_back(at(20.0 * double(k % 30), 20.0 * double(k / 30), CccKind::kWhite)));
  }
  ASSERT_TRUE(vision::run(vision::CandidateMergeInput{many.get(), &p}, *out).isOk());
  List extra;
  ASSERT_TRUE(extra.push_back(at(1000, 1000, CccKind::kWhite)));
  const auto s = vision::run(vision::CandidateMergeInput{&extra, &p}, *out);
  ASSERT_FALSE(s.isOk());
  EXPECT_EQ(s.error(), vision::VisionError::kCandidateOverflow);
  EXPECT_EQ(out->merged.overflowCount(), 1u);
  EXPECT_FALSE(vision::run(vision::CandidateMergeInput{nullptr, &p}, *out).isOk());
  EXPECT_FALSE(vision::run(vision::CandidateMergeInput{&extra, nullptr}, *out).isOk());
}

}  // namespace
}  // namespace arreg
