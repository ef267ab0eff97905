// The adaptive probability models shared by the range encoder and decoder.
// Both sides must update them identically, so they live in one header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh::codec {

constexpr int kProbBits = 12;                 // probabilities are 12-bit fixed point
constexpr uint32_t kProbOne = 1u << kProbBits;
constexpr int kAdaptShift = 4;                // adaptation rate: p += (1 - p) / 16
constexpr uint32_t kTopValue = 1u << 24;      // renormalize when range drops below this

// Probability that the next bit is 0, in units of 1/4096.
struct BitModel {
  uint16_t p = kProbOne / 2;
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
