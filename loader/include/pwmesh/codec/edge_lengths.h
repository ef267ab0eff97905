// Squared length of every half-edge, kept by the refinement from level to
// level for its contexts. It is the decoder's largest working array, so it is
// stored in 32 bits whenever that is exact: at Q <= 15 a squared length is
// below 3 * 2^30. Finer grids keep 64 bits. Either way the values, and so the
// contexts, are the same. The refinement is compiled for each width (see
// refineLevel), so the hot loops read plain arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh::codec {

constexpr int kNarrowEdgeLengthMaxBits = 15;

// The one width rule: reserve and refineLevel must agree on it.
constexpr bool narrowEdgeLengthsFor(int bits) { return bits <= kNarrowEdgeLengthMaxBits; }

struct EdgeLengths {
  std::vector<uint32_t> narrow;  // used when the grid has at most kNarrowEdgeLengthMaxBits bits
  std::vector<uint64_t> wide;    // used otherwise

  template <class Length>
  std::vector<Length>& of();
  // Room for n lengths of a grid of `bits` bits (the width refineLevel will use).
  void reserve(int bits, size_t n) {
    if (narrowEdgeLengthsFor(bits)) narrow.reserve(n);
    else wide.reserve(n);
  }
  size_t memoryBytes() const { return narrow.capacity() * sizeof(uint32_t) + wide.capacity() * sizeof(uint64_t); }
  void release() {
    narrow = {};
    wide = {};
  }
};

template <>
inline std::vector<uint32_t>& EdgeLengths::of<uint32_t>() { return narrow; }
template <>
inline std::vector<uint64_t>& EdgeLengths::of<uint64_t>() { return wide; }

}  // namespace pwmesh::codec
