// One pass of the multiresolution analysis: inverse irregular subdivision.
//
// A pass picks a set of vertices no two of which are neighbours. Each picked
// vertex c is taken out and its ring is re-triangulated so that the new coarse
// mesh has an edge p1-p2 across the hole: c is then the vertex that splits that
// coarse edge when the decoder subdivides it (a 1:2 split of the coarse
// triangles on either side, followed by the flips that give c its valence).
// The strip on each side of p1-p2 is a zig-zag, which the decoder walks back.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "hole_error_budget.h"
#include "subdivision_midpoints.h"

namespace pwmesh {

struct RemovedVertex {
  uint32_t vertex = 0;
  uint32_t p1 = 0, p2 = 0;  // the coarse edge c splits; side X is left of p2->p1
  uint8_t sideX = 0;        // ring vertices strictly between p1 and p2, counter-clockwise
  uint8_t sideY = 0;        // the same on the other side; 0 for a boundary vertex
  uint32_t wedgeX = 0, wedgeY = 0;  // the vertex's wedge on each side (equal unless a seam runs p1-c-p2)
  double holeError = 0;  // grid units: the hole error its option was weighed with (0 undoing a subdivision)
};

class CarriedVertices;

// How many grid units of midpoint distance one grid unit of hole error costs
// in an option's score, in the coarse passes: those of a general analysis
// once no more than HoleErrorBudget::kLowErrorPassShare of the mesh's
// vertices remain. The finer passes, which hold most of the bytes, weigh them
// alike (1): there a detail's bits matter most. In the coarse ones the surface
// error does, and the midpoint distance, which grows with the coarse edges,
// had outweighed it. Against 1 (the encoder of 2daba42), over fandisk, cow,
// horse, feline and armadillo (pwmesh compare): at Q12 the mean BD-rate
// against Draco cl10 -58.8% -> -60.5%, 48 of 57 -> 52 of 56 levels below the
// discrete LOD chain, the error at the chain's 1/16 point 1.17, 1.31, 1.18,
// 1.12, 1.12 -> 1.14, 1.14, 1.04, 1.06, 1.02 times the chain's; at Q10
// -72.9% -> -73.6%, 35 of 55 -> 38 of 54; the 30 streams of docs/sizes.md
// +0.14% (Q10 +0.25%, Q12 +0.02%). Measured with the weight kept at 1 under
// an unlimited budget (about the same): 2 gave -60.0% and 50 of 57, 4 -60.6%
// and 55 of 56, 6 -61.1% and 55 of 56, for +0.05, +0.26 and +0.54% of size.
// What bounds it is cow's adaptive stream, against the paper's Table 1.1
// (22.6 bpv at most; 22.44 with 1), which moves by a tenth of a bit either
// way with any weight: 22.58 with 2, 22.64 with 2.5, 22.57 with 3, 22.69 with
// 3.25, 22.65 with 4. 3 is the largest measured weight within it (venus_body
// 23.24 against 23.3). The same weight in every pass gave -61.8% with cow at
// 22.74; the carried vertices' part alone twice, -58.7%. A larger weight lets
// fewer options be skipped unweighed (Simplifier::options); holeError's
// early stop held cow's encode to 2% more instructions than with 1 (and with
// b77f25c's fixed hole array, 1% fewer than 2daba42's encoder).
constexpr double kCoarseErrorWeight = 3.0;

// The weight once no more than kCoarsestPassShare of the vertices remain, in
// uniform streams. These levels hold a few hundred vertices on the smaller
// models, where a client shows the first mesh, and the discrete LOD chain's
// first LOD (1/16 of the triangles) sits among them. Against 3 there (the
// encoder of 70bbfd6), over fandisk, cow, horse, feline and armadillo (pwmesh
// compare): at Q12 52 of 56 -> 58 of 58 levels below the chain, mean BD-rate
// against Draco cl10 -60.4% -> -60.9%, the error at the chain's 1/16 point
// 1.14, 1.14, 1.04, 1.06, 1.02 -> 0.91, 1.13, 0.95, 1.01, 1.00 times the
// chain's; at Q10 38 of 54 -> 39 of 53, -73.6% -> -73.7%. Shares of 0.15 and
// 0.2 gave 56 of 58 (cow 8 of 10), a weight of 4 or 5 cow 8 or 9 of 10.
// Adaptive streams keep kCoarseErrorWeight (SimplifierOptions): with 6
// cow's is 22.72 bpv, over the paper's Table 1.1 (22.6), with 3 22.58.
constexpr double kCoarsestPassShare = 0.3;
constexpr double kCoarsestErrorWeight = 6.0;

// The weight of the hole error for a general pass over `live` of the mesh's
// `vertices`: 1 for a finer pass (or when the mesh's size is not given),
// kCoarseErrorWeight in a coarse one, and `coarsest` in the coarsest.
double coarseErrorWeight(size_t live, size_t vertices, double coarsest = kCoarsestErrorWeight);

struct SimplifierOptions {
  bool wgc = false;             // Wavelet Geometric Criterion: keep sharp features
  double wgcThreshold = 0.25;   // |w x e| / |e|^2 must stay below this for sharp vertices
  double sharpThreshold = 0.3;  // |n1 x n2| above this marks an edge (and its ends) sharp
  // When set: only the vertices with a coarse edge here are candidates, each
  // taken out along that edge (see subdivision_midpoints.h).
  const std::vector<CoarseEdge>* midpoints = nullptr;
  // Candidates whose best removal leaves more surface error than this (grid
  // units) wait for a later pass (hole_error_budget.h). Not for midpoints.
  double maxHoleError = std::numeric_limits<double>::infinity();
  // Candidates whose best removal leaves more surface error than this (grid
  // units) sort as if they had kHighErrorNeighbours more candidate neighbours,
  // so that the independent set takes the flatter vertices first (see
  // lowErrorLimit in hole_error_budget.h). Not for midpoints.
  double lowErrorLimit = std::numeric_limits<double>::infinity();
  // When set (general passes only), maxHoleError and lowErrorLimit come from
  // the budget instead, and a pass that takes out fewer than minRemoved
  // vertices, or too few of liveVertices (HoleErrorBudget::tooThin), is tried
  // again under the budget's next limit, which the budget keeps. The retry
  // weighs no candidate again: only the greedy runs anew.
  HoleErrorBudget* budget = nullptr;
  size_t liveVertices = 0;  // the mesh's vertices still in use
  size_t meshVertices = 0;  // the full mesh's (for HoleErrorBudget::lowErrorLimit and tooThin, coarseErrorWeight)
  size_t minRemoved = 0;
  // When set, a candidate's hole error also weighs how much further its
  // removal moves the vertices it stands for from the surface, times
  // kCarriedWeight (carried_vertices.h).
  const CarriedVertices* carried = nullptr;
  // The hole error's weight in the coarsest general passes (coarseErrorWeight).
  double coarsestErrorWeight = kCoarsestErrorWeight;
};

constexpr int kHighErrorNeighbours = 2;

// Removes one independent set of vertices. `triangles` (3 per triangle, over
// `positions`' vertices) becomes the coarse mesh, and `cornerWedges` (the
// wedge of every triangle corner, or empty without attributes) with it.
// With wedges, a vertex is removed only if no seam crosses its ring, or one
// seam runs straight through it (and then along its split edge), so that
// every level stays crack-free. Deterministic.
std::vector<RemovedVertex> simplifyOnce(const std::vector<int32_t>& positions, std::vector<uint32_t>& triangles,
                                        std::vector<uint32_t>& cornerWedges, const SimplifierOptions& options);

// A candidate's roughness is the surface error its best removal leaves (its
// hole error) over the mean distance to its ring's vertices. A pass takes out
// only the candidates whose roughness is at most roughnessCap of them all:
// kRoughnessMedians times their median, and never less than kRoughnessFloor.
// The others (corners, and creases cut across) wait for a later pass, whose
// coarser ring they fit better. Against no cap, at the same size on average
// (-0.03% over the 30 uniform streams of the shared models), fandisk's BD-rate
// against Draco cl10 goes from -31.0% to -45.4% at Q12, and its coarse levels'
// error at the LOD chain's 1/8 point falls from 8.2 to 4.3 times the chain's.
constexpr double kRoughnessFloor = 0.05;
constexpr double kRoughnessMedians = 8.0;
double roughnessCap(std::vector<double> roughness);

// The zig-zag triangulation of polygon P[0..m+1] (counter-clockwise), whose
// first triangle holds the closing edge P[m+1] -> P[0]. Appends m triangles,
// and their corner wedges from W (parallel to P) when W is not null.
void zigzagTriangulate(const uint32_t* P, const uint32_t* W, int m, std::vector<uint32_t>& out, std::vector<uint32_t>* wedgesOut);
// The same m triangles into out[0 .. 3m - 1].
void zigzagTriangulate(const uint32_t* P, int m, uint32_t* out);

}  // namespace pwmesh
