#include "app/pose_line.hpp"

#include <algorithm>
#include <cstring>

namespace arreg::app {

uint64_t lumaHash(ImageView<const uint8_t> pixels, int bytesPerPixel) {
  uint64_t h = kFnvOffsetBasis;
  for (int y = 0; y < pixels.height; ++y) {
    const uint8_t* row = pixels.row(y);
    for (int x = 0; x < pixels.width; ++x) {
      h ^= row[std::ptrdiff_t(x) * bytesPerPixel];
      h *= kFnvPrime;
    }
  }
  return h;
}

namespace {

void putTarget(TextWriter& w, const PoseLineTarget& t) {
  std::array<char, limits::kPatternIdChars> id{};
  std::memcpy(id.data(), t.pattern.data(), id.size() - 1);  // NUL-terminated even if the input is not
  w.put("{\"pattern\":");
  w.putJsonString(id.data());
  w.put(",\"R\":");
  w.putRotation(t.R, ",");
  w.put(",\"t\":");
  w.putQ32Array(t.tMm.data(), 3, kMillimetreDecimals, ",");
  w.put('}');
}

}  // namespace

Status<FormatError> formatPoseLine(uint64_t frameHash, uint32_t cccs, IVector<PoseLineTarget>& targets, char* buf,
                                   std::size_t capacity, std::size_t& length) {
  std::sort(targets.begin(), targets.end(), [](const PoseLineTarget& a, const PoseLineTarget& b) {
    return std::strncmp(a.pattern.data(), b.pattern.data(), a.pattern.size()) < 0;
  });
  static constexpr char kHex[] = "0123456789abcdef";
  std::array<char, 17> hash{};
  for (int i = 0; i < 16; ++i) hash[std::size_t(i)] = kHex[(frameHash >> (60 - 4 * i)) & 15];
  TextWriter w(buf, capacity);
  w.put("{\"frame_hash\":\"");
  w.put(hash.data());
  w.put("\",\"cccs\":");
  w.putUint(cccs);
  w.put(",\"targets\":[");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (i > 0) w.put(',');
    putTarget(w, targets[i]);
  }
  w.put("]}");
  length = w.size();
  if (w.full()) return FormatError::kBufferFull;
  return Status<FormatError>::ok();
}

}  // namespace arreg::app
