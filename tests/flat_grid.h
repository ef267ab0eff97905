// An n x n grid of vertices in the plane z = 0, in grid coordinates, as the
// simplifier's tests build it: the positions are each test's own, the
// triangles (two per cell, counter-clockwise seen from +z) are shared.
#pragma once

#include <cstdint>
#include <vector>

namespace pwmesh::test {

struct FlatGrid {
  std::vector<int32_t> positions;  // 3 per vertex, row by row
  std::vector<uint32_t> triangles;
};

inline std::vector<uint32_t> gridTriangles(int n) {
  std::vector<uint32_t> triangles;
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const uint32_t a = uint32_t(y * n + x), b = a + 1, c = a + uint32_t(n), d = c + 1;
      triangles.insert(triangles.end(), {a, b, d, a, d, c});
    }
  return triangles;
}

}  // namespace pwmesh::test
