// A set of indices below a bound, read back in ascending order: one bit per
// index. The delta's rewritten triangle slots arrive in split order, with
// repeats when several levels share a delta; sorting them cost the decoder
// 5% of its instructions on feline (callgrind), a scan of the bits far less.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh {

// The index of the lowest set bit of a non-zero word.
inline uint32_t lowestBit(uint64_t bits) {
#if defined(__GNUC__) || defined(__clang__)
  return static_cast<uint32_t>(__builtin_ctzll(bits));
#else
  uint32_t n = 0;
  for (; !(bits & 1); bits >>= 1) ++n;
  return n;
#endif
}

class AscendingSet {
 public:
  // Empties the set and admits indices below `bound`; keeps its memory.
  void reset(uint32_t bound) {
    words_.assign((size_t(bound) + 63) / 64, 0);
    bound_ = bound;
  }
  // Indices at or past the bound are ignored.
  void insert(uint32_t i) {
    if (i < bound_) words_[i >> 6] |= uint64_t(1) << (i & 63);
  }
  // Appends the members to `out` in ascending order and empties the set.
  void drainInto(std::vector<uint32_t>& out) {
    for (size_t w = 0; w < words_.size(); ++w) {
      for (uint64_t bits = words_[w]; bits; bits &= bits - 1)
        out.push_back(static_cast<uint32_t>(64 * w) + lowestBit(bits));
      words_[w] = 0;
    }
  }
  size_t memoryBytes() const { return words_.capacity() * sizeof(uint64_t); }

 private:
  std::vector<uint64_t> words_;
  uint32_t bound_ = 0;
};

}  // namespace pwmesh
