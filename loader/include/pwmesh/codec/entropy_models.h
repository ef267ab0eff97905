// The adaptive probability models shared by the range encoder and decoder.
// Both sides must update them identically, so they live in one header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh::codec {

constexpr int kProbBits = 15;                 // probabilities are 15-bit fixed point
constexpr uint32_t kProbOne = 1u << kProbBits;
constexpr uint32_t kTopValue = 1u << 24;      // renormalize when range drops below this
// The encoder ends each level on a value whose low two or three bytes are
// zero and does not store them: the decoder reads them past the end as zeros.
constexpr uint32_t kFlushDroppedBytes = 3;  // at most

// Probability that the next bit is 0, in units of 1/32768, and how often the
// model has been used. A new model learns fast (p moves by 1/4 of the error)
// and settles to 1/64 as it sees more bits: the models live for the whole
// stream, so a slow final rate estimates skewed bits (most split bits are 0)
// far better than a fixed 1/16, and the fast start keeps rare contexts cheap.
struct BitModel {
  uint16_t p = kProbOne / 2;
  uint8_t uses = 0;

  static constexpr uint8_t kSettledUses = 31, kSettledShift = 6;  // where `uses` saturates, and its shift

  // shift = clamp(1 + floor(log2(uses + 1)), 2, kSettledShift); a table,
  // since every coded bit asks.
  int shift() const {
    static constexpr uint8_t kShift[kSettledUses + 1] = {2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5,
                                                         5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, kSettledShift};
    return kShift[uses];
  }
  // Both outcomes are computed and one is kept, so that the decoder has no
  // branch on the bit here (see RangeDecoder::codeBit).
  void update(int bit) {
    // Most bits go to models that have settled: a well-predicted branch skips
    // the count and the table for them.
    const int s = uses == kSettledUses ? kSettledShift : shift();
    const uint32_t toZero = p + ((kProbOne - p) >> s), toOne = p - (p >> s);
    const uint32_t mask = 0u - static_cast<uint32_t>(bit);
    p = static_cast<uint16_t>((toZero & ~mask) | (toOne & mask));
    if (uses < kSettledUses) ++uses;
  }
};

// An adaptive frequency table for a small alphabet (multi-symbol coding).
// Counts grow by kIncrement per use and are halved when the total passes kLimit,
// so the model tracks local statistics.
class FrequencyModel {
 public:
  explicit FrequencyModel(int symbols = 2) : freq_(static_cast<size_t>(symbols), 1), total_(static_cast<uint32_t>(symbols)) {}

  int size() const { return static_cast<int>(freq_.size()); }
  uint32_t total() const { return total_; }
  uint32_t frequency(int s) const { return freq_[static_cast<size_t>(s)]; }
  uint32_t cumulative(int s) const {
    uint32_t c = 0;
    for (int i = 0; i < s; ++i) c += freq_[static_cast<size_t>(i)];
    return c;
  }
  // The symbol whose cumulative range holds `target` (< total()).
  int find(uint32_t target) const {
    uint32_t c = 0;
    for (size_t i = 0; i < freq_.size(); ++i) {
      c += freq_[i];
      if (target < c) return static_cast<int>(i);
    }
    return size() - 1;
  }
  // Starts the model from a guess: symbol s as if it had been seen `uses` times
  // (nothing for an s outside the alphabet, so a guess's neighbours need no checks).
  void favour(int s, uint32_t uses) {
    if (s < 0 || s >= size()) return;
    freq_[static_cast<size_t>(s)] += uses * kIncrement;
    total_ += uses * kIncrement;
  }
  void update(int s) {
    freq_[static_cast<size_t>(s)] += kIncrement;
    total_ += kIncrement;
    if (total_ > kLimit) {
      total_ = 0;
      for (auto& f : freq_) {
        f = (f + 1) / 2;
        total_ += f;
      }
    }
  }

 private:
  static constexpr uint32_t kIncrement = 24;
  static constexpr uint32_t kLimit = 1u << 13;
  std::vector<uint32_t> freq_;
  uint32_t total_;
};

}  // namespace pwmesh::codec
