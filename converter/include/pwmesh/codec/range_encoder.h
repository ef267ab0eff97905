// Adaptive binary range encoder, the exact inverse of codec::RangeDecoder.
// Carries are propagated through a one-byte cache (the classic LZMA scheme).
#pragma once

#include <cstdint>
#include <vector>

#include "pwmesh/codec/entropy_models.h"

namespace pwmesh::codec {

class RangeEncoder {
 public:
  // Encodes `bit` with an adaptive probability and updates it; returns `bit`,
  // so shared modelling code can be written once for both directions.
  int codeBit(BitModel& m, int bit) {
    cost_ += bitCost(m.p, bit);
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    if (bit == 0) {
      range_ = bound;
      m.update(0);
    } else {
      low_ += bound;
      range_ -= bound;
      m.update(1);
    }
    normalize();
    return bit;
  }

  uint32_t codeDirect(int count, uint32_t value) {
    cost_ += count;
    for (int left = count; left > 0;) {
      const int n = left > 16 ? 16 : left;
      left -= n;
      range_ >>= n;
      low_ += static_cast<uint64_t>((value >> left) & ((1u << n) - 1u)) * range_;
      normalize();
    }
    return value;
  }

  int codeSymbol(FrequencyModel& m, int s) {
    const uint32_t r = range_ / m.total();
    low_ += static_cast<uint64_t>(r) * m.cumulative(s);
    range_ = r * m.frequency(s);
    cost_ += symbolCost(m, s);
    m.update(s);
    normalize();
    return s;
  }

  // Flushes the coder; the returned bytes are what RangeDecoder reads.
  std::vector<uint8_t> finish() {
    // The decoder needs a value in [low, low + range) followed by anything
    // (later data, or the zeros it reads past the end). The smallest multiple
    // of 2^24 that leaves room for every 3-byte continuation ends in three zero
    // bytes, which are not stored; when the interval is too narrow for that, a
    // multiple of 2^16 (range >= 2^24, so one always fits) drops two.
    const uint64_t end = low_ + range_;
    uint64_t value = (low_ + (kTopValue - 1)) & ~uint64_t(kTopValue - 1);
    size_t dropped = kFlushDroppedBytes;
    if (value + kTopValue > end) {
      value = (low_ + 0xFFFFu) & ~uint64_t(0xFFFFu);
      dropped = 2;
    }
    low_ = value;
    for (int i = 0; i < 5; ++i) shiftLow();
    out_.resize(out_.size() - dropped);
    // The first byte is always zero (the coder's interval never carries past
    // it), so it is not stored; the decoder starts from the second.
    out_.erase(out_.begin());
    return std::move(out_);
  }

  // Ideal code length so far, in bits (for the connectivity/geometry split).
  double cost() const noexcept { return cost_; }
  static constexpr bool kIsEncoder = true;

 private:
  static double bitCost(uint16_t p0, int bit);
  static double symbolCost(const FrequencyModel& m, int s);

  void normalize() {
    while (range_ < kTopValue) {
      range_ <<= 8;
      shiftLow();
    }
  }
  void shiftLow() {
    if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
      uint8_t temp = cache_;
      do {
        out_.push_back(static_cast<uint8_t>(temp + carry));
        temp = 0xFF;
      } while (--cacheSize_ != 0);
      cache_ = static_cast<uint8_t>(low_ >> 24);
    }
    ++cacheSize_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }

  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cacheSize_ = 1;
  std::vector<uint8_t> out_;
  double cost_ = 0;
};

}  // namespace pwmesh::codec
