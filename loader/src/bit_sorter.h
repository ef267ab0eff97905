// Sorting a list of indices below a bound, without repeats, through one bit
// per index. A delta's rewritten triangle slots (and a lifted delta's moved
// vertices) arrive in split order, with repeats when several levels share a
// delta; std::sort cost the decoder 5% of its instructions on feline
// (callgrind), a scan of the bits far less.
#pragma once

#include <algorithm>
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

class BitSorter {
 public:
  // Makes room for indices below `bound`. The only call that allocates (it may
  // throw std::bad_alloc), so that the loader can make it where it catches that.
  void cover(uint32_t bound) {
    const size_t words = (size_t(bound) + 63) / 64;
    if (words_.size() < words) words_.resize(words, 0);
  }
  // Puts `values` in ascending order without repeats, in place. Never
  // allocates: it writes back at most as many values as it read.
  void sortUnique(std::vector<uint32_t>& values) {
    if (values.empty()) return;
    uint32_t lowest = values[0], highest = values[0];
    for (uint32_t v : values) {
      lowest = std::min(lowest, v);
      highest = std::max(highest, v);
    }
    // The loader covers every value it sorts; this guard keeps a caller that
    // forgot from writing past the bits (the plain way allocates nothing either).
    if (size_t(highest) >= 64 * words_.size()) {
      std::sort(values.begin(), values.end());
      values.erase(std::unique(values.begin(), values.end()), values.end());
      return;
    }
    for (uint32_t v : values) words_[v >> 6] |= uint64_t(1) << (v & 63);
    size_t n = 0;
    for (size_t w = lowest >> 6; w <= (highest >> 6); ++w) {
      for (uint64_t bits = words_[w]; bits; bits &= bits - 1) values[n++] = static_cast<uint32_t>(64 * w) + lowestBit(bits);
      words_[w] = 0;
    }
    values.resize(n);
  }
  size_t memoryBytes() const { return words_.capacity() * sizeof(uint64_t); }

 private:
  std::vector<uint64_t> words_;  // all zero between calls
};

}  // namespace pwmesh
