// Checks that a decoded mesh is the source mesh on the quantization grid:
// the same multiset of grid points and the same oriented triangles, compared
// by position so that the check needs no vertex permutation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh {

struct GridMesh {
  std::vector<int32_t> positions;   // 3 per vertex
  std::vector<uint32_t> triangles;  // 3 per triangle
};

// `source` triangles that repeat a vertex index are ignored (the encoder drops them).
// Returns Ok, or a one-line description of the first difference.
Status checkSameOnGrid(const GridMesh& source, const GridMesh& decoded);

}  // namespace pwmesh

namespace pwmesh {

// A mesh whose triangles index wedges (vertices as glTF sees them): each
// wedge has a position vertex and `stride` coded attribute integers.
struct WedgeGridMesh {
  std::vector<int32_t> positions;   // 3 per position vertex
  std::vector<uint32_t> triangles;  // 3 wedge indices per triangle
  std::vector<uint32_t> wedgeVertex;
  std::vector<int32_t> wedgeValues;
  int stride = 0;
};

// The same oriented triangles, corner by corner (grid position and attribute
// integers). Source triangles whose corners share a position are ignored.
Status checkSameWithAttributes(const WedgeGridMesh& source, const WedgeGridMesh& decoded);

}  // namespace pwmesh

namespace pwmesh {

// Adaptive streams: each decoded vertex stands for the source vertex in the
// same coarse cell of its precision (`shifts`, per decoded vertex), lies
// within half that cell of it on every axis, and the triangles match through
// that correspondence. Reports the largest per-axis error in grid units.
Status checkWithinPrecision(const GridMesh& source, const GridMesh& decoded, const std::vector<uint8_t>& shifts, double& maxErrorGrid);

}  // namespace pwmesh
