// The frame path allocates nothing: global operator new/delete are replaced and malloc/calloc/realloc wrapped
// (-Wl,--wrap=...), counting while the FrontEnd runs several frames.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "ccc_painter.hpp"
#include "frontend/front_end.hpp"

#include "alloc_counter.hpp"

namespace arreg {
namespace {

frontend::FrontEnd gFrontEnd;  // static storage, as on the board
StaticVector<vision::Ccc, limits::kMaxCccs> gCccs;

TEST(VisionAlloc, CountingWorks) {
  gAllocations = 0;
  gCounting = true;
  // through volatile pointers, so the compiler cannot elide the allocation pairs
  int* volatile p = new int(3);
  void* volatile q = std::malloc(10);
  gCounting = false;
  delete p;
  std::free(q);
  EXPECT_EQ(gAllocations.load(), 2);
}

TEST(VisionAlloc, FramePathAllocatesNothing) {
  std::vector<test::TestImage> frames;
  for (int i = 0; i < 4; ++i) {
    frames.push_back(test::paint(640, 480,
                                 {test::cccShape(100 + 50 * i, 120, 8, 16, true),
                                  test::cccShape(400, 300 - 20 * i, 10, 20, false), test::discShape(500, 100, 15, 0.1)},
                                 {.supersample = 2, .gradientX = 0.3, .noiseSigma = 4, .seed = uint32_t(i + 1)}));
  }
  std::vector<uint8_t> yuyv(std::size_t(640) * 2 * 480, 128);
  for (std::size_t k = 0; k < frames[0].pixels.size(); ++k) yuyv[2 * k] = frames[0].pixels[k];
  const vision::ConstYuyvView yv{yuyv.data(), 640, 480, 1280};
  frontend::FrontEndStats stats;
  std::size_t found = 0;
  gAllocations = 0;
  gCounting = true;
  for (int round = 0; round < 3; ++round) {
    for (const auto& f : frames) {
      const auto s = gFrontEnd.run(f.cview(), CccGeometry{}, gCccs, stats);
      found += s.isOk() ? gCccs.size() : 0;
    }
    const auto s = gFrontEnd.run(yv, CccGeometry{}, gCccs, stats);
    found += s.isOk() ? gCccs.size() : 0;
  }
  gCounting = false;
  EXPECT_EQ(gAllocations.load(), 0) << "allocations on the frame path";
  EXPECT_EQ(found, 3u * 5u * 2u);  // the frames really were processed: two CCCs each
}

}  // namespace
}  // namespace arreg
