// The pose line of the arreg-fw contract: the FNV-1a 64 hash against the published test vectors, YUYV hashed on its
// luma only, and the exact bytes of a line with targets sorted by pattern id.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "app/pose_line.hpp"

namespace arreg::app {
namespace {

TEST(LumaHash, MatchesTheFnv1a64TestVectors) {
  // FNV-1a 64 of "" and "a", "foobar" (the reference vectors of the FNV specification, draft-eastlake-fnv).
  EXPECT_EQ(lumaHash(ImageView<const uint8_t>{nullptr, 0, 0, 0}, 1), 0xcbf29ce484222325ull);
  const uint8_t a[] = {'a'};
  EXPECT_EQ(lumaHash(ImageView<const uint8_t>{a, 1, 1, 1}, 1), 0xaf63dc4c8601ec8cull);
  const uint8_t foobar[] = {'f', 'o', 'o', 'b', 'a', 'r'};
  EXPECT_EQ(lumaHash(ImageView<const uint8_t>{foobar, 6, 1, 6}, 1), 0x85944171f73967e8ull);
  // Row by row, width bytes per row: the padding at the end of each row (stride 4) is not hashed.
  const uint8_t padded[] = {'f', 'o', 'o', 0xEE, 'b', 'a', 'r', 0xEE};
  EXPECT_EQ(lumaHash(ImageView<const uint8_t>{padded, 3, 2, 4}, 1), 0x85944171f73967e8ull);
  // YUYV: Y0 U Y1 V ... only the Y bytes count, so it hashes as the grey frame of the same luma.
  const uint8_t yuyv[] = {'f', 1, 'o', 2, 'o', 3, 'b', 4, 'a', 5, 'r', 6};
  EXPECT_EQ(lumaHash(ImageView<const uint8_t>{yuyv, 6, 1, 12}, 2), 0x85944171f73967e8ull);
}

PoseLineTarget target(const char* id, int64_t diag, int64_t tz) {
  PoseLineTarget t;
  std::strncpy(t.pattern.data(), id, t.pattern.size() - 1);
  for (int i = 0; i < 3; ++i) t.R[std::size_t(i)][std::size_t(i)] = Q32::fromRatio(diag, 1000);
  t.R[0][1] = Q32::fromRatio(-1, 3);
  t.tMm = {Q32::fromRatio(-25, 2), Q32::fromInt(0), Q32::fromInt(tz)};
  return t;
}

TEST(PoseLine, ExactBytesWithTargetsSortedByPattern) {
  StaticVector<PoseLineTarget, 4> targets;
  ASSERT_TRUE(targets.push_back(target("B", 1000, 700)));
  ASSERT_TRUE(targets.push_back(target("A", 999, 512)));
  std::array<char, kPoseLineBytes> buf{};
  std::size_t n = 0;
  ASSERT_TRUE(formatPoseLine(0x0123456789abcdefull, 7, targets, buf.data(), buf.size(), n).isOk());
  const std::string expected =
      R"({"frame_hash":"0123456789abcdef","cccs":7,"targets":[)"
      R"({"pattern":"A","R":[[0.999000,-0.333333,0.000000],[0.000000,0.999000,0.000000],[0.000000,0.000000,0.999000]],"t":[-12.500,0.000,512.000]},)"
      R"({"pattern":"B","R":[[1.000000,-0.333333,0.000000],[0.000000,1.000000,0.000000],[0.000000,0.000000,1.000000]],"t":[-12.500,0.000,700.000]}]})";
  EXPECT_EQ(std::string(buf.data(), n), expected);
}

TEST(PoseLine, NoTargetsAndAFullBuffer) {
  StaticVector<PoseLineTarget, 1> none;
  std::array<char, 64> buf{};
  std::size_t n = 0;
  ASSERT_TRUE(formatPoseLine(0, 0, none, buf.data(), buf.size(), n).isOk());
  EXPECT_EQ(std::string(buf.data(), n), R"({"frame_hash":"0000000000000000","cccs":0,"targets":[]})");
  std::array<char, 20> small{};
  EXPECT_FALSE(formatPoseLine(0, 0, none, small.data(), small.size(), n).isOk());
  EXPECT_EQ(std::strlen(small.data()), n);  // a terminated prefix
}

}  // namespace
}  // namespace arreg::app
