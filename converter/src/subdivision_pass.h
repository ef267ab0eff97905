// The analysis pass behind a subdivision level (pwmesh/codec/subdivision_level.h):
// the vertices a 1:4 subdivision added are taken out all at once, and the
// coarse triangles they split are put back. Where the mesh departs from the
// pattern (a midpoint whose triangles do not make up the 1:2, 1:3 or 1:4
// split of a coarse triangle), the midpoints involved stay, for the general
// passes to take out later.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mesh_simplifier.h"
#include "subdivision_midpoints.h"

namespace pwmesh {

struct SubdivisionPass {
  std::vector<RemovedVertex> removed;  // each with sides of one coarse triangle
  // Per coarse triangle that splits 1:3: its unsplit half-edge (from << 32 | to)
  // and the diagonal its quad is cut along (subdivideTriangle).
  std::unordered_map<uint64_t, uint8_t> diagonals;
};

// Undoes the subdivision that `midpoints` describes (per vertex, its coarse
// edge, from findSubdivisionMidpoints) on `triangles`, over vertexCount
// vertices, with `cornerWedges` (the wedge of every corner, or empty without
// attributes). On success both become the coarse mesh's and the pass is
// returned. Otherwise `triangles` is unchanged, the pass is empty, and
// `misfits` lists the midpoints whose triangles do not fit: taking those out
// first (general passes along their coarse edges) leaves the 1:3 and 1:2
// splits that let the others go at once. Deterministic.
SubdivisionPass undoSubdivision(std::vector<uint32_t>& triangles, std::vector<uint32_t>& cornerWedges, uint32_t vertexCount,
                                const std::vector<CoarseEdge>& midpoints, std::vector<uint32_t>& misfits);

}  // namespace pwmesh
