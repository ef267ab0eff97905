// The encoder's half of the lifting update step (loader/include/pwmesh/codec/
// lifting.h), run pass by pass, fine to coarse, right after each pass of the
// analysis. For a pass it fixes the level's predictor weight, computes every
// new vertex's detail against the positions the decoder will restore, and,
// when that brings the coarser mesh closer to the finer one, moves the split
// edges' ends by their share of the details: the next pass (and in the end the
// base mesh) then sees the lifted positions.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh_simplifier.h"

namespace pwmesh {

// One level as the lifting analysis coded it: the predictor weights t and u,
// the lifting weight (0: the level does not lift) and each removed vertex's
// detail, 3 per vertex in the pass's order.
struct LiftedLevel {
  bool analysed = false;  // false: coded as in a stream without lifting (no finer pass lifted)
  int weightT = 0;
  int weightU = 0;  // the curvature term's weight (vertex_predictor.h)
  int lambda = 0;
  std::vector<int32_t> details;
};

// Analyses one pass. `positions` are the fine mesh's grid positions as lifting
// has left them (per source vertex) and become the coarse mesh's;
// `fineTriangles` is the mesh the pass removed `removed` from, leaving
// `coarseTriangles`. The pass lifts with weight `lambda` only if that takes the
// removed and the moved vertices closer to the coarse surface (squared
// distances summed), and if no lifted position leaves the bounds a decoder
// accepts (codec::positionBounds). A `subdivision` pass (subdivision_pass.h)
// predicts each vertex from its coarse edge's two triangles, as a subdivision
// level does. False only when the pass cannot be analysed.
bool liftPass(std::vector<int32_t>& positions, const std::vector<uint32_t>& fineTriangles, const std::vector<uint32_t>& coarseTriangles,
              const std::vector<RemovedVertex>& removed, int maxValue, int lambda, LiftedLevel& out, bool subdivision = false);

}  // namespace pwmesh
