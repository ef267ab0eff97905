// How much surface error a general simplification pass may leave per removed
// vertex, and how that limit grows from pass to pass.
//
// A pass takes out an independent set of vertices, about a quarter of them,
// wherever they are. Without a limit the coarse levels thin out flat and
// curved regions alike, so at the same vertex count they sit much further from
// the surface than a simplifier that spends its vertices where the surface
// bends (the discrete LOD chain of `pwmesh compare`). With a limit, the
// candidates whose best removal leaves a hole error (Option::error, grid
// units) above it wait; the limit starts small and doubles after every pass
// that could take out less than a quarter of the vertices, so flat regions go
// first and the curved ones follow a few levels later.
//
// Measured on the 15 shared models with a baselines row, against the encoder
// of 07a3685, which had no budget: streams 0.68% larger on average (Q10
// +0.79%, Q12 +0.58%; the small ones most, venus_body +2.6% at Q10), and at
// Q12 the BD-rate against Draco cl10 lower on each of fandisk, cow, horse,
// feline and armadillo (cow +21.2% -> +1.8%), more levels below the LOD chain
// (horse and feline 4 -> 6, cow 3 -> 6, armadillo 5 -> 6) and less error at
// the chain's 1/16 point (cow 2.13 -> 1.34 times the chain's, fandisk 6.99 ->
// 5.59). Starting at a fixed 4 units instead cost small meshes up to 9%.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace pwmesh {

class HoleErrorBudget {
 public:
  // The starting limit: kEdgeShare of the mesh's mean edge length, and at
  // least kFloor grid units, since a flat region's vertices are that far off
  // its plane after quantization (a smaller limit would keep them and take
  // out the gently curved ones instead).
  static constexpr double kFloor = 2.0;
  static constexpr double kEdgeShare = 0.1;
  // A pass that takes out less than this share of the vertices doubles the limit.
  static constexpr double kFullPassShare = 0.25;
  // Once no more than kLowErrorPassShare of the mesh's vertices remain, a pass
  // prefers the candidates within kLowErrorShare of the limit
  // (SimplifierOptions::lowErrorLimit). Within a full pass the limit still
  // admits curved regions beside flat ones, and the fewest-neighbours greedy
  // takes them alike: fandisk's coarse levels kept a quarter of their vertices
  // on its flat faces. The finer passes, which hold most of the bytes, keep
  // the plain order: there the preference cost 0.7 to 1.2% of size on horse,
  // feline and armadillo. Measured against d11be69's encoder: the 30 uniform
  // streams of docs/sizes.md 0.26% larger, and at Q12 the BD-rate against
  // Draco cl10 lower on 12 of the 15 shared models (mean over fandisk, cow,
  // horse, feline and armadillo -53.9% -> -55.8%).
  static constexpr double kLowErrorPassShare = 0.6;
  static constexpr double kLowErrorShare = 0.5;

  // `positions` are grid coordinates, 3 per vertex; `triangles` 3 indices each.
  HoleErrorBudget(const std::vector<int32_t>& positions, const std::vector<uint32_t>& triangles, int quantBits);

  double limit() const { return limit_; }
  // The limit below which a pass over `remaining` of the mesh's `vertices`
  // prefers its candidates (infinite: no preference).
  double lowErrorLimit(size_t remaining, size_t vertices) const;
  bool unlimited() const { return limit_ == std::numeric_limits<double>::infinity(); }
  // After a pass took out `removed` of `vertices`: doubles the limit when
  // that was less than kFullPassShare of them; true if it did.
  bool afterPass(size_t removed, size_t vertices);
  // Doubles the limit (unlimited past the grid): for a pass that took out
  // too few vertices to keep, which is tried again.
  void grow();

 private:
  double limit_;
  double ceiling_;  // past this no hole can be larger: the limit becomes unlimited
};

// The mean length of the triangles' edges (each interior edge counted from
// both sides), 0 for no triangles.
double meanEdgeLength(const std::vector<int32_t>& positions, const std::vector<uint32_t>& triangles);

}  // namespace pwmesh
