// The key of an undirected edge, for hash maps and sorted edge lists.
#pragma once

#include <cstdint>
#include <utility>

namespace pwmesh {

inline uint64_t edgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

}  // namespace pwmesh
