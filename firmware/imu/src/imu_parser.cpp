#include "imu/imu_parser.hpp"

#include <algorithm>

#include "imu/xbus_real.hpp"

namespace arreg::imu {

namespace {
constexpr uint8_t kSeenPacketCounter = 1;
constexpr uint8_t kSeenSampleTimeFine = 2;
constexpr uint8_t kSeenStatusWord = 4;
constexpr uint8_t kSeenAcceleration = 8;
constexpr uint8_t kSeenRateOfTurn = 16;

uint16_t didFor(uint16_t base, xbus::Precision p) { return uint16_t(base | uint16_t(p)); }

/// Three reals of precision `p` into `dst`; false if any is NaN, infinite, out of Q32 range or, when `limit` is
/// positive, larger in magnitude than `limit`.
bool decodeVector(const uint8_t* data, xbus::Precision p, Q32 limit, std::array<Q32, 3>& dst) {
  const std::size_t step = xbus::realBytes(p);
  std::array<Q32, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!xbus::decodeReal(data + i * step, p, v[i])) return false;
    // decodeReal never returns Q32::min(), so abs() cannot wrap.
    if (limit.raw() > 0 && abs(v[i]) > limit) return false;
  }
  dst = v;
  return true;
}
}  // namespace

Status<ImuError> ImuParser::init(const XbusOutputConfig& cfg) {
  const std::size_t dataBytes = mtData2PayloadBytes(cfg);
  if (dataBytes > limits::kXbusMaxPayloadBytes) return ImuError::kBadConfig;
  cfg_ = cfg;
  // The length table, keyed by MID ([UM] 5.3.3, [LLCP]): acknowledgements carry no data, Error one code byte.
  table_ = {{{xbus::kMidMtData2, uint8_t(dataBytes)},
             {xbus::kMidWakeUp, 0},
             {xbus::kMidGoToConfigAck, 0},
             {xbus::kMidGoToMeasurementAck, 0},
             {xbus::kMidError, 1}}};
  head_ = size_ = 0;
  stats_ = {};
  return Status<ImuError>::ok();
}

const ImuParser::LengthEntry* ImuParser::lookup(uint8_t mid) const {
  for (const LengthEntry& e : table_) {
    if (e.mid == mid) return &e;
  }
  return nullptr;
}

Status<ImuError> ImuParser::feed(const uint8_t* bytes, std::size_t n, uint64_t arrivalNs, IVector<ImuSample>& out) {
  bool full = false;
  if (cfg_.frameTimeoutNs != 0) expireStale(arrivalNs, out, full);
  stats_.bytesFed += n;
  while (n > 0) {
    compact();
    // Room for at least one byte: between scans the buffer holds less than one message (limits.hpp).
    const std::size_t k = std::min(n, buf_.size() - size_);
    std::copy(bytes, bytes + k, buf_.begin() + std::ptrdiff_t(size_));
    std::fill(arrivalNs_.begin() + std::ptrdiff_t(size_), arrivalNs_.begin() + std::ptrdiff_t(size_ + k), arrivalNs);
    size_ += k;
    bytes += k;
    n -= k;
    if (!scan(out)) full = true;
  }
  if (full) return ImuError::kOutputFull;
  return Status<ImuError>::ok();
}

void ImuParser::expireStale(uint64_t nowNs, IVector<ImuSample>& out, bool& full) {
  // Only a candidate (a preamble at head_) can be pending; a stale one is abandoned and the bytes after its
  // preamble are searched again, since a later preamble in them may start a complete message.
  // A clock that steps backwards never expires anything (nowNs < arrival).
  while (size_ > head_ && nowNs > arrivalNs_[head_] && nowNs - arrivalNs_[head_] > cfg_.frameTimeoutNs) {
    reject(ImuReject::kTruncated);
    if (!scan(out)) full = true;
  }
}

void ImuParser::notifyGap() {
  if (size_ == head_) return;
  ++stats_.rejected[std::size_t(ImuReject::kTruncated)];
  stats_.bytesRejected += size_ - head_;
  head_ = size_ = 0;
}

void ImuParser::compact() {
  if (head_ == 0) return;
  std::copy(buf_.begin() + std::ptrdiff_t(head_), buf_.begin() + std::ptrdiff_t(size_), buf_.begin());
  std::copy(arrivalNs_.begin() + std::ptrdiff_t(head_), arrivalNs_.begin() + std::ptrdiff_t(size_), arrivalNs_.begin());
  size_ -= head_;
  head_ = 0;
}

void ImuParser::reject(ImuReject reason) {
  // Resume one byte after the failed preamble: only the preamble itself is dropped.
  ++stats_.rejected[std::size_t(reason)];
  ++stats_.bytesRejected;
  ++head_;
}

Status<ImuError> ImuParser::scan(IVector<ImuSample>& out) {
  bool full = false;
  while (head_ < size_) {
    if (buf_[head_] != xbus::kPreamble) {
      ++stats_.bytesSkipped;
      ++head_;
      continue;
    }
    const Examined e = examine(buf_.data() + head_, size_ - head_);
    if (e.verdict == Verdict::kNeedMore) break;
    if (e.verdict == Verdict::kReject) {
      reject(e.reason);
      continue;
    }
    if (!accept(buf_.data() + head_, e.frameBytes, out)) full = true;
  }
  if (full) return ImuError::kOutputFull;
  return Status<ImuError>::ok();
}

ImuParser::Examined ImuParser::examine(const uint8_t* frame, std::size_t avail) const {
  // Header bytes are checked as soon as each is available, so a false preamble is dropped without waiting.
  if (avail <= xbus::kOffsetBid) return {Verdict::kNeedMore, ImuReject::kCount, 0};
  if (frame[xbus::kOffsetBid] != xbus::kBidMaster) return {Verdict::kReject, ImuReject::kBadBusId, 0};
  if (avail <= xbus::kOffsetMid) return {Verdict::kNeedMore, ImuReject::kCount, 0};
  const LengthEntry* entry = lookup(frame[xbus::kOffsetMid]);
  if (entry == nullptr) return {Verdict::kReject, ImuReject::kUnknownId, 0};
  if (avail <= xbus::kOffsetLen) return {Verdict::kNeedMore, ImuReject::kCount, 0};
  // The wire length is only compared with the table; the extended-length escape never matches an entry.
  if (frame[xbus::kOffsetLen] != entry->payloadBytes) return {Verdict::kReject, ImuReject::kLengthMismatch, 0};
  const std::size_t frameBytes = xbus::kOverheadBytes + entry->payloadBytes;
  if (avail < frameBytes) return {Verdict::kNeedMore, ImuReject::kCount, 0};
  uint32_t sum = 0;
  for (std::size_t i = xbus::kOffsetBid; i < frameBytes; ++i) sum += frame[i];
  if ((sum & 0xFF) != 0) return {Verdict::kReject, ImuReject::kBadChecksum, 0};
  if (entry->mid == xbus::kMidMtData2) {
    ImuSample scratch;
    if (!decodeMtData2(frame + xbus::kOffsetData, entry->payloadBytes, scratch)) {
      return {Verdict::kReject, ImuReject::kBadDataItem, 0};
    }
  }
  return {Verdict::kAccept, ImuReject::kCount, frameBytes};
}

Status<ImuError> ImuParser::accept(const uint8_t* frame, std::size_t frameBytes, IVector<ImuSample>& out) {
  ++stats_.messagesAccepted;
  stats_.bytesAccepted += frameBytes;
  const uint8_t mid = frame[xbus::kOffsetMid];
  const uint64_t lastByteNs = arrivalNs_[head_ + frameBytes - 1];
  head_ += frameBytes;
  if (mid != xbus::kMidMtData2) {
    ++stats_.controlMessages;
    if (mid == xbus::kMidError) {
      ++stats_.deviceErrors;
      stats_.lastDeviceError = frame[xbus::kOffsetData];
    }
    return Status<ImuError>::ok();
  }
  ImuSample sample;
  // examine() decoded the same bytes successfully; decoding again keeps examine() const and side-effect free.
  (void)decodeMtData2(frame + xbus::kOffsetData, frame[xbus::kOffsetLen], sample);
  sample.arrivalNs = lastByteNs;
  ++stats_.samples;
  if (!out.push_back(sample)) {
    ++stats_.samplesDropped;
    return ImuError::kOutputFull;
  }
  return Status<ImuError>::ok();
}

bool ImuParser::decodeMtData2(const uint8_t* payload, std::size_t len, ImuSample& sample) const {
  // [UM] 5.3.3: a sequence of (DID, Size, data) packets. Each configured item exactly once, in any order, with the
  // size implied by its identifier; nothing else. The total was already checked against the length table.
  uint8_t seen = 0;
  std::size_t off = 0;
  while (off < len) {
    if (len - off < xbus::kItemHeaderBytes) return false;
    const uint16_t did = xbus::readBe16(payload + off);
    const std::size_t size = payload[off + 2];
    off += xbus::kItemHeaderBytes;
    if (size > len - off) return false;
    if (!decodeItem(did, payload + off, size, sample, seen)) return false;
    off += size;
  }
  uint8_t want = kSeenAcceleration | kSeenRateOfTurn;
  if (cfg_.packetCounter) want |= kSeenPacketCounter;
  if (cfg_.sampleTimeFine) want |= kSeenSampleTimeFine;
  if (cfg_.statusWord) want |= kSeenStatusWord;
  return seen == want;
}

bool ImuParser::decodeItem(uint16_t did, const uint8_t* data, std::size_t size, ImuSample& sample,
                           uint8_t& seen) const {
  auto take = [&](uint8_t bit, bool configured, std::size_t expected) {
    if (!configured || (seen & bit) != 0 || size != expected) return false;
    seen |= bit;
    return true;
  };
  if (did == xbus::kDidPacketCounter) {
    if (!take(kSeenPacketCounter, cfg_.packetCounter, xbus::kPacketCounterBytes)) return false;
    sample.packetCounter = xbus::readBe16(data);
    sample.fields |= ImuSample::kHasPacketCounter;
  } else if (did == xbus::kDidSampleTimeFine) {
    if (!take(kSeenSampleTimeFine, cfg_.sampleTimeFine, xbus::kSampleTimeFineBytes)) return false;
    sample.sampleTimeFine = xbus::readBe32(data);
    sample.fields |= ImuSample::kHasSampleTimeFine;
  } else if (did == xbus::kDidStatusWord) {
    if (!take(kSeenStatusWord, cfg_.statusWord, xbus::kStatusWordBytes)) return false;
    sample.statusWord = xbus::readBe32(data);
    sample.fields |= ImuSample::kHasStatusWord;
  } else if (did == didFor(xbus::kDidAcceleration, cfg_.accelerationPrecision)) {
    // Sensor-frame data: the coordinate-system bits must be 0, so only the exact identifier matches.
    if (!take(kSeenAcceleration, true, 3 * xbus::realBytes(cfg_.accelerationPrecision))) return false;
    return decodeVector(data, cfg_.accelerationPrecision, cfg_.specificForceLimitMps2, sample.specificForceMps2);
  } else if (did == didFor(xbus::kDidRateOfTurn, cfg_.rateOfTurnPrecision)) {
    if (!take(kSeenRateOfTurn, true, 3 * xbus::realBytes(cfg_.rateOfTurnPrecision))) return false;
    return decodeVector(data, cfg_.rateOfTurnPrecision, cfg_.rateLimitRadPerS, sample.rateRadPerS);
  } else {
    return false;
  }
  return true;
}

}  // namespace arreg::imu
