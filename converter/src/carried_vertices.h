// The original vertices each live vertex of the analysis stands for.
//
// A pass measures a removal's hole error against the level it simplifies,
// so over many passes the coarse levels drift from the original surface a
// little at a time, each step within the budget. Here every removed vertex,
// with all it stood for, goes to the nearest vertex of its ring, and the hole
// error of a later removal also weighs how much further it moves those
// vertices from the surface (SimplifierOptions::carried).
//
// Measured against the encoder of b2ce676 on fandisk, cow, horse, feline and
// armadillo: at Q12 the error at the LOD chain's 1/16 point 1.32, 1.35, 1.14,
// 1.17, 1.15 -> 1.14, 1.30, 1.15, 1.17, 1.09 times the chain's, 42 of 57 ->
// 48 of 56 levels below the chain, mean BD-rate against Draco cl10 -57.7% ->
// -58.8%; at Q10 1.82, 1.36, 1.30, 1.28, 1.18 -> 1.53, 1.29, 1.14, 1.28, 1.05,
// 30 of 54 -> 35 of 55 levels below, -72.0% -> -73.0%. The 30 streams of
// docs/sizes.md -0.06% (Q10 -0.17%, Q12 +0.05%). `pwmesh encode` of horse
// takes 29% more instructions (1.72 G -> 2.22 G, callgrind).
// Weighing a carried vertex's own distance to the new triangles instead of
// how much further it gets cost 10 points of BD-rate (-47.9%): a vertex
// beside a crease may stand for one across it, which no removal of its own
// brings closer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh_simplifier.h"

namespace pwmesh {

// How much a carried vertex's move counts against the removed vertex's own
// distance. Measured with no limit on how many a vertex keeps: 1.5 gave the
// BD-rate -59.2% and 48 of 56 levels below the chain at Q12; 1 gave -58.3%
// and 40 of 57; 2 -59.3% and 45 of 56 with the Q10 streams +0.02%; 3 the same
// BD-rate for +0.26% of size.
constexpr double kCarriedWeight = 1.5;

// A vertex keeps at most this many of the vertices it stands for, the
// nearest ones: a removal moves the surface most near the removed vertex, and
// the cost of weighing them stays bounded however coarse the level. With no
// limit: BD-rate -59.0% for about 70% more encode time than b2ce676's encoder
// (feline), against about 33%; the first 8 handed over instead of the
// nearest: -58.6%.
constexpr size_t kMaxCarried = 8;

class CarriedVertices {
 public:
  explicit CarriedVertices(uint32_t vertexCount) : carried_(vertexCount) {}

  // The vertices removed earlier that v stands for (not v itself).
  const std::vector<uint32_t>& of(uint32_t v) const { return carried_[v]; }

  // v now stands for u too; past kMaxCarried, v drops the furthest of them.
  void add(const std::vector<int32_t>& positions, uint32_t v, uint32_t u);

  // After a kept pass that took `removed` out of `fineTriangles`: each removed
  // vertex and those it stood for go to the nearest vertex of its ring in
  // `fineTriangles` (the nearer end of its split edge when it has no ring).
  void handOver(const std::vector<int32_t>& positions, const std::vector<uint32_t>& fineTriangles,
                const std::vector<RemovedVertex>& removed);

 private:
  std::vector<std::vector<uint32_t>> carried_;
};

}  // namespace pwmesh
