// NEON pixel kernels (pixel_kernels.hpp) for aarch64, where Advanced SIMD is always present. vrhaddq_u8 is the
// same rounding-up average as SSE2's pavgb and the reference's mean2; vld2q_u8 splits YUYV into luma and chroma.
// A 16-pixel tile is one vector. A partial tile at the row end is one vector ending there (the scalar reference
// in a row under 16 pixels).
#if defined(__aarch64__)
#include <arm_neon.h>

#include <algorithm>

#include "pixel_kernels_impl.hpp"

namespace arreg::vision::detail {
namespace {

constexpr int kTile = 16;

inline const uint8_t* bandRow(const uint8_t* top, std::ptrdiff_t stride, int rows, int y) {
  return top + std::ptrdiff_t(std::min(y, rows - 1)) * stride;
}

/// 16 luma bytes from pixel x: grey as is, YUYV de-interleaved (the even bytes).
template <int Step>
inline uint8x16_t loadLuma16(const uint8_t* row, int x) {
  if constexpr (Step == 1) {
    return vld1q_u8(row + x);
  } else {
    return vld2q_u8(row + 2 * x).val[0];
  }
}

/// The 2x2 means of a tile's row pair, each in both bytes of its pixel pair (the vertical average averaged with
/// its pair-swapped self), so no lane needs masking for min or max.
template <int Step>
inline uint8x16_t pairMeans16(const uint8_t* a, const uint8_t* b, int x) {
  const uint8x16_t vert = vrhaddq_u8(loadLuma16<Step>(a, x), loadLuma16<Step>(b, x));
  return vrhaddq_u8(vert, vrev16q_u8(vert));
}

template <int Step>
void tileStatsNeon(const uint8_t* top, std::ptrdiff_t stride, int rows, int width, uint8_t* lo, uint8_t* hi) {
  const int full = width / kTile;
  for (int t = 0; t < full; ++t) {
    uint8x16_t mn = vdupq_n_u8(0xFF), mx = vdupq_n_u8(0);
    for (int y = 0; y < rows; y += 2) {
      const uint8x16_t q =
          pairMeans16<Step>(bandRow(top, stride, rows, y), bandRow(top, stride, rows, y + 1), kTile * t);
      mn = vminq_u8(mn, q);
      mx = vmaxq_u8(mx, q);
    }
    lo[t] = std::min(lo[t], vminvq_u8(mn));
    hi[t] = std::max(hi[t], vmaxvq_u8(mx));
  }
  if (full * kTile >= width) return;
  for (int y = 0; y < rows; y += 2) {
    tileStatsPairScalar(bandRow(top, stride, rows, y), bandRow(top, stride, rows, y + 1), Step, full * kTile, width, lo,
                        hi);
  }
}

void tileStatsBandNeon(const uint8_t* top, std::ptrdiff_t stride, int rows, int stepBytes, int width, uint8_t* lo,
                       uint8_t* hi) {
  if (stepBytes == 1) {
    tileStatsNeon<1>(top, stride, rows, width, lo, hi);
  } else {
    tileStatsNeon<2>(top, stride, rows, width, lo, hi);
  }
}

/// 64 bits from four compare results (bit i = lane i of c[i / 16]): each lane keeps its bit weight (1, 2, .. 128
/// within each 8 lanes) and three pairwise adds fold the 64 lanes into 8 bytes.
inline uint64_t foldBits(const uint8x16_t c[4]) {
  static const uint8_t kWeights[16] = {1, 2, 4, 8, 16, 32, 64, 128, 1, 2, 4, 8, 16, 32, 64, 128};
  const uint8x16_t w = vld1q_u8(kWeights);
  const uint8x16_t p =
      vpaddq_u8(vpaddq_u8(vandq_u8(c[0], w), vandq_u8(c[1], w)), vpaddq_u8(vandq_u8(c[2], w), vandq_u8(c[3], w)));
  return vgetq_lane_u64(vreinterpretq_u64_u8(vpaddq_u8(p, p)), 0);
}

/// The mask words k of one row for every mask, from `tiles` (1..4) full tiles of luma l (one load for all masks):
/// each tile's threshold duplicated over its vector; zero bits for absent tiles. Only the first `compared` masks
/// are compared; the others (their thresholds agree with mask 0's here) get mask 0's word.
inline void maskWords(const CompareBand& band, const uint8x16_t l[4], int tiles, int k, int compared,
                      uint64_t* const dst[3]) {
  uint64_t word = 0;
  for (int m = 0; m < band.masks; ++m) {
    if (m < compared) {
      uint8x16_t c[4] = {vdupq_n_u8(0), vdupq_n_u8(0), vdupq_n_u8(0), vdupq_n_u8(0)};
      for (int i = 0; i < tiles; ++i) c[i] = vcgtq_u8(l[i], vdupq_n_u8(band.tileThreshold[m][4 * k + i]));
      word = foldBits(c);
    }
    dst[m][k] = word;
  }
}

/// Sorts the band's full words into those where every mask's tile thresholds agree (one compare serves all masks)
/// and the rest, each ascending; returns the number of the first kind.
int splitWords(const CompareBand& band, int words, uint8_t* same, uint8_t* differ) {
  int n = 0;
  for (int k = 0; k < words; ++k) {
    bool agree = true;
    for (int m = 1; m < band.masks; ++m) {
      for (int i = 0; i < 4; ++i) agree = agree && band.tileThreshold[m][4 * k + i] == band.tileThreshold[0][4 * k + i];
    }
    same[n] = uint8_t(k);
    differ[k - n] = uint8_t(k);
    n += agree ? 1 : 0;
  }
  return n;
}

/// The pixels of the partial last tile, from tile fullTiles * 16 to the row's end: by one 16-pixel vector ending at
/// the row's end (its first lanes are the last full tile's pixels, compared again to the same bits, against that
/// tile's threshold), ORed in at any bit offset; a row under 16 pixels by the scalar reference.
template <int Step>
void partialTile(const CompareBand& band, const uint8_t* row, int fullTiles, uint64_t* const dst[3]) {
  if (fullTiles == 0) {
    for (int m = 0; m < band.masks; ++m) compareTailScalar(row, Step, 0, band.width, band.tileThreshold[m], dst[m]);
    return;
  }
  static const uint8_t kLanes[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  const int last = band.width - kTile, word = last >> 6, offset = last & 63;
  const uint8x16_t l = loadLuma16<Step>(row, last);
  const uint8x16_t inFull = vcltq_u8(vld1q_u8(kLanes), vdupq_n_u8(uint8_t(fullTiles * kTile - last)));
  for (int m = 0; m < band.masks; ++m) {
    const uint8_t* t = band.tileThreshold[m];
    const uint8x16_t thr = vbslq_u8(inFull, vdupq_n_u8(t[fullTiles - 1]), vdupq_n_u8(t[fullTiles]));
    const uint8x16_t c[4] = {vcgtq_u8(l, thr), vdupq_n_u8(0), vdupq_n_u8(0), vdupq_n_u8(0)};
    const uint64_t bits = foldBits(c);  // 16 bits
    dst[m][word] |= bits << offset;
    if (offset > 48) dst[m][word + 1] |= bits >> (64 - offset);
  }
}

template <int Step>
void compareNeon(const CompareBand& band) {
  const int fullTiles = band.width / kTile, fullWords = fullTiles / 4;
  uint8_t same[limits::kMaskWordsPerRow], differ[limits::kMaskWordsPerRow];
  const int nSame = splitWords(band, fullWords, same, differ);
  for (int y = 0; y < band.rows; ++y) {
    const uint8_t* row = band.top + std::ptrdiff_t(y) * band.strideBytes;
    uint64_t* dst[3] = {};
    for (int m = 0; m < band.masks; ++m) dst[m] = band.dst[m] + std::ptrdiff_t(y) * band.dstStrideWords;
    uint8x16_t l[4];
    for (int i = 0; i < fullWords; ++i) {
      const int k = i < nSame ? same[i] : differ[i - nSame];
      for (int j = 0; j < 4; ++j) l[j] = loadLuma16<Step>(row, 64 * k + kTile * j);
      maskWords(band, l, 4, k, i < nSame ? 1 : band.masks, dst);
    }
    if (fullTiles * kTile == band.width && fullTiles % 4 == 0) continue;
    // the partial last word: its full tiles by vector, then the partial tile
    for (int i = 0; i < fullTiles % 4; ++i) l[i] = loadLuma16<Step>(row, 64 * fullWords + kTile * i);
    maskWords(band, l, fullTiles % 4, fullWords, band.masks, dst);
    if (fullTiles * kTile < band.width) partialTile<Step>(band, row, fullTiles, dst);
  }
}

void compareBandNeon(const CompareBand& band, uint8_t* /*scratch*/) {
  if (band.stepBytes == 1) {
    compareNeon<1>(band);
  } else {
    compareNeon<2>(band);
  }
}

}  // namespace

const PixelKernels kNeonKernels{"neon", tileStatsBandNeon, compareBandNeon};

}  // namespace arreg::vision::detail
#endif
