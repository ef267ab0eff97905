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
// 1.17, 1.15 -> 1.16, 1.31, 1.18, 1.12, 1.12 times the chain's, 42 of 57 ->
// 48 of 57 levels below the chain, mean BD-rate against Draco cl10 -57.7% ->
// -58.8%; at Q10 1.82, 1.36, 1.30, 1.28, 1.18 -> 1.61, 1.37, 1.17, 1.30, 1.08,
// 30 of 54 -> 35 of 55 levels below, -72.0% -> -72.9%. The 30 streams of
// docs/sizes.md -0.06% (Q10 -0.12%, Q12 +0.01%). Encoding takes 20 to 30%
// longer (encode_bench; cow 7.6 -> 9.4 x Draco cl10's time).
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
// the cost of weighing them stays bounded however coarse the level. 8 gave
// the same BD-rate (48 of 56 levels below the chain at Q12, 1/16-point
// ratios 1.14, 1.30, 1.15, 1.17, 1.09; Q10 -73.0%) but took cow to 10 x Draco
// cl10's encode time, the limit; no limit, -59.0% for about 70% more
// time than b2ce676's encoder; the first 8 handed over instead of the
// nearest, -58.6%.
constexpr size_t kMaxCarried = 4;
static_assert(kMaxCarried < 256, "a vertex counts its carried vertices in a byte");

// The vertices one vertex stands for, in no particular order.
struct CarriedList {
  const uint32_t* first;
  size_t count;
  const uint32_t* begin() const { return first; }
  const uint32_t* end() const { return first + count; }
  size_t size() const { return count; }
  bool empty() const { return count == 0; }
  uint32_t operator[](size_t i) const { return first[i]; }
};

class CarriedVertices {
 public:
  explicit CarriedVertices(uint32_t vertexCount) : slots_(size_t(vertexCount) * kMaxCarried), counts_(vertexCount, 0) {}

  // The vertices removed earlier that v stands for (not v itself).
  CarriedList of(uint32_t v) const { return {&slots_[size_t(v) * kMaxCarried], counts_[v]}; }

  // v now stands for u too; past kMaxCarried, v drops the furthest of them.
  void add(const std::vector<int32_t>& positions, uint32_t v, uint32_t u);

  // After a kept pass that took `removed` out of `fineTriangles`: each removed
  // vertex and those it stood for go to the nearest vertex of its ring in
  // `fineTriangles` (the nearer end of its split edge when it has no ring).
  void handOver(const std::vector<int32_t>& positions, const std::vector<uint32_t>& fineTriangles,
                const std::vector<RemovedVertex>& removed);

 private:
  // kMaxCarried slots per vertex, in one block: the analysis reads them for
  // every candidate of every pass, and a list per vertex cost horse 7% more time.
  std::vector<uint32_t> slots_;
  std::vector<uint8_t> counts_;
};

}  // namespace pwmesh
