// Per-vertex adaptive precision (the seed paper's section 3.3): a vertex needs
// only as many bits as it takes to keep it apart from its nearest neighbour.
#pragma once

#include <cstdint>
#include <vector>

namespace pwmesh {

// For each vertex of `grid` (3 integers per vertex, `bits`-bit grid), the
// number of low bits it can drop. Its precision Qi starts at 4 and rises one
// bit at a time until its quantized squared distance to its nearest neighbour
// exceeds `threshold` (or Qi reaches `bits`): c~ = floor(2^(Qi-bits) c).
// Neighbours are searched among all vertices of the final mesh; coincident
// vertices keep full precision.
std::vector<uint8_t> adaptivePrecisionShifts(const std::vector<int32_t>& grid, int bits, int64_t threshold);

// The same, but vertex v's neighbour is searched among the vertices u with
// level[u] <= level[v]: the mesh of the level that introduces v.
std::vector<uint8_t> adaptivePrecisionShiftsByLevel(const std::vector<int32_t>& grid, int bits, int64_t threshold,
                                                    const std::vector<uint32_t>& level);
// The position a decoder rebuilds: the centre of the vertex's coarse cell.
int32_t reconstructAtShift(int32_t value, int shift);

}  // namespace pwmesh
