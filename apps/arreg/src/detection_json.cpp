#include "cli/detection_json.hpp"

#include <algorithm>
#include <array>
#include <cstring>

namespace arreg::cli {

namespace {

const char* kindName(vision::CccKind k) { return k == vision::CccKind::kBlack ? "black" : "white"; }

}  // namespace

void sortCccsForOutput(IVector<vision::Ccc>& cccs) {
  std::sort(cccs.begin(), cccs.end(), [](const vision::Ccc& a, const vision::Ccc& b) {
    if (a.y != b.y) return a.y < b.y;
    if (a.x != b.x) return a.x < b.x;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.outerRadiusPx < b.outerRadiusPx;
  });
}

void formatCccs(TextWriter& w, const IVector<vision::Ccc>& cccs) {
  w.put('[');
  for (std::size_t i = 0; i < cccs.size(); ++i) {
    const vision::Ccc& c = cccs[i];
    w.put(i == 0 ? "{\"x\": " : ", {\"x\": ");
    w.putQ16(c.x, kPixelDecimals);
    w.put(", \"y\": ");
    w.putQ16(c.y, kPixelDecimals);
    w.put(", \"kind\": \"");
    w.put(kindName(c.kind));
    w.put("\", \"r_px\": ");
    w.putQ16(c.outerRadiusPx, kPixelDecimals);
    w.put('}');
  }
  w.put(']');
}

namespace {
void formatTarget(TextWriter& w, const TargetJson& t) {
  std::array<char, limits::kPatternIdChars> id{};
  std::memcpy(id.data(), t.pattern.data(), id.size() - 1);  // NUL-terminated even if the input is not
  w.put("{\"pattern\": ");
  w.putJsonString(id.data());
  w.put(", \"points\": [");
  for (std::size_t i = 0; i < t.pointsPx.size(); ++i) {
    const Q32 xy[2] = {t.pointsPx[i].x, t.pointsPx[i].y};
    if (i > 0) w.put(", ");
    w.putQ32Array(xy, 2, kPixelDecimals, ", ");
  }
  w.put("], \"R\": ");
  w.putRotation(t.rotation, ", ");
  w.put(", \"t\": ");
  w.putQ32Array(t.translationMm.data(), 3, kMillimetreDecimals, ", ");
  w.put(", \"reproj_rms_px\": ");
  w.putQ32(t.reprojRmsPx, kPixelDecimals);
  w.put(", \"ambiguity\": ");
  w.putQ32(t.ambiguity, kRatioDecimals);
  w.put('}');
}
}  // namespace

void formatTargets(TextWriter& w, const IVector<TargetJson>& targets) {
  w.put('[');
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (i > 0) w.put(", ");
    formatTarget(w, targets[i]);
  }
  w.put(']');
}

Status<FormatError> formatFrameLine(const FrameReport& r, char* buf, std::size_t capacity, std::size_t& length) {
  TextWriter w(buf, capacity);
  w.put("{\"frame\": ");
  w.putJsonString(r.framePath != nullptr ? r.framePath : "");
  w.put(", \"width\": ");
  w.putInt(r.width);
  w.put(", \"height\": ");
  w.putInt(r.height);
  w.put(", \"status\": ");
  w.putJsonString(r.status != nullptr ? r.status : "error");
  if (r.error != nullptr) {
    w.put(", \"error\": ");
    w.putJsonString(r.error);
  }
  w.put(", \"cccs\": ");
  if (r.cccs != nullptr) {
    formatCccs(w, *r.cccs);
  } else {
    w.put("[]");
  }
  w.put(", \"targets\": ");
  if (r.targets != nullptr) {
    formatTargets(w, *r.targets);
  } else {
    w.put("[]");
  }
  w.put(", \"time_us\": ");
  w.putUint(r.timeUs);
  w.put('}');
  length = w.size();
  if (w.full()) return FormatError::kBufferFull;
  return Status<FormatError>::ok();
}

}  // namespace arreg::cli
