// Adaptive binary range decoder (LZMA-style carry-less decoding of a carry-
// propagating encoder). Bytes past the end of the input read as zero and are
// counted: a valid level reads at most the kFlushDroppedBytes zeros its encoder
// left out, so reading more means the level was cut short.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pwmesh/codec/entropy_models.h"

namespace pwmesh::codec {

class RangeDecoder {
 public:
  RangeDecoder(const uint8_t* data, size_t size) : data_(data), end_(data + size) {
    // The encoder drops its first byte, which is always zero.
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | nextByte();
  }

  // Decodes one bit with an adaptive probability and updates it. Without
  // branches: half the bits of a detail's exponent are near even odds, and a
  // mispredicted branch costs more than both outcomes' arithmetic.
  int codeBit(BitModel& m, int /*unused*/ = 0) {
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    const uint32_t bit = code_ >= bound ? 1u : 0u;
    const uint32_t mask = 0u - bit;
    code_ -= bound & mask;
    range_ = (bound & ~mask) | ((range_ - bound) & mask);
    m.update(static_cast<int>(bit));
    normalize();
    return static_cast<int>(bit);
  }

  // Decodes `count` (<= 24) equiprobable bits, most significant first, in
  // blocks of at most 16 (one division per block).
  uint32_t codeDirect(int count, uint32_t /*unused*/ = 0) {
    uint32_t value = 0;
    while (count > 0) {
      const int n = count > 16 ? 16 : count;
      range_ >>= n;
      uint32_t block = code_ / range_;
      if (block >> n) block = (1u << n) - 1;  // only a corrupt stream gets here
      code_ -= block * range_;
      value = (value << n) | block;
      normalize();
      count -= n;
    }
    return value;
  }

  // Decodes a symbol of an adaptive frequency model.
  int codeSymbol(FrequencyModel& m, int /*unused*/ = 0) {
    const uint32_t r = range_ / m.total();
    uint32_t target = code_ / r;
    if (target >= m.total()) target = m.total() - 1;
    const int s = m.find(target);
    const uint32_t cum = m.cumulative(s);
    code_ -= r * cum;
    range_ = r * m.frequency(s);
    m.update(s);
    normalize();
    return s;
  }

  // True when decoding read further past the end than the dropped flush
  // bytes: the level was truncated.
  bool overran() const noexcept { return overrun_ > kFlushDroppedBytes; }
  static constexpr bool kIsEncoder = false;

 private:
  uint8_t nextByte() {
    if (data_ < end_) return *data_++;
    ++overrun_;
    return 0;
  }
  void normalize() {
    while (range_ < kTopValue) {
      range_ <<= 8;
      code_ = (code_ << 8) | nextByte();
    }
  }

  const uint8_t* data_;
  const uint8_t* end_;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  uint32_t overrun_ = 0;
};

}  // namespace pwmesh::codec
