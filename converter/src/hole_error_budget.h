// How much surface error a general simplification pass may leave per removed
// vertex, and how that limit grows from pass to pass.
//
// A pass takes out an independent set of vertices, about a quarter of them,
// wherever they are. Without a limit the coarse levels thin out flat and
// curved regions alike, so at the same vertex count they sit much further from
// the surface than a simplifier that spends its vertices where the surface
// bends (the discrete LOD chain of `pwmesh compare`). With a limit, the
// candidates whose best removal leaves a hole error (Option::error, grid
// units) above it wait; the limit starts small and doubles when a pass could
// take out too few of the vertices, so flat regions go first and the curved
// ones follow a few levels later.
//
// Measured on the 15 shared models with a baselines row, against the encoder
// of 07a3685, which had no budget: streams 0.68% larger on average (Q10
// +0.79%, Q12 +0.58%; the small ones most, venus_body +2.6% at Q10), and at
// Q12 the BD-rate against Draco cl10 lower on each of fandisk, cow, horse,
// feline and armadillo (cow +21.2% -> +1.8%), more levels below the LOD chain
// (horse and feline 4 -> 6, cow 3 -> 6, armadillo 5 -> 6) and less error at
// the chain's 1/16 point (cow 2.13 -> 1.34 times the chain's, fandisk 6.99 ->
// 5.59). Starting at a fixed 4 units instead cost small meshes up to 9%.
//
// How it starts and grows (kStart, kRetryPassShare) was measured again on
// the encoder of 0134afe, which started at a tenth of the mean edge length,
// kept every pass of at least kMinRemovedPerLevel vertices and doubled the
// limit after a kept pass of less than a quarter: on a CAD model like fandisk
// that start (8.5 units at Q12) admits the curved regions' vertices beside the
// flat ones, so at 1,403 vertices its level kept 919 vertices where the
// surface is flat within 5 degrees and 484 on curves and creases, where
// meshoptimizer's 1,402 keep 620 and 782, with a quarter of the error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

namespace pwmesh {

class HoleErrorBudget {
 public:
  // The starting limit, in grid units: about how far a flat region's
  // vertices sit off its plane after quantization (a smaller limit would keep
  // them and take out the gently curved ones instead).
  static constexpr double kStart = 2.0;
  // A pass that takes out less than this share of the vertices is tried again
  // with the limit doubled, so that each pass runs at the smallest limit (from
  // kStart up) that still gives a full level: a level that adds few vertices
  // costs more bits per vertex it adds. Against 0134afe's rule, at Q12:
  // fandisk's error at the LOD chain's 1/16 point 2.47 -> 1.74 times the
  // chain's, 2 of 9 -> 6 of 10 levels below the chain; the 30 streams of
  // docs/sizes.md +0.25%. A smaller share with the old doubling after a kept
  // pass below 22% (0.2) gave fandisk 1.50 for +0.63%, and adaptive streams
  // 0.6 to 2% larger (cow above the paper's Table 1.1).
  static constexpr double kRetryPassShare = 0.22;
  // In the coarse passes (at most kCoarsePassShare of the mesh's vertices
  // left) under a limit of at most kThinPassLimit grid units, a pass is kept
  // from kThinRetryPassShare on. There the last vertices of the flat regions
  // go, and an independent set takes at most about a third of them per pass:
  // asking for 22% doubled the limit and took curved vertices beside them, so
  // the coarse levels thinned flat and curved regions alike. Against the
  // 22% rule everywhere (1b9e854), on fandisk, cow, horse, feline and
  // armadillo at Q12: error at the LOD chain's 1/16 point 1.74, 1.35, 1.28,
  // 1.36, 1.19 -> 1.32, 1.35, 1.14, 1.17, 1.15 times the chain's, 36 of 50 ->
  // 42 of 57 levels below it, mean BD-rate against Draco cl10 -57.1% ->
  // -57.7% (Q10 -70.9% -> -72.0%); the 30 streams of docs/sizes.md +0.52%
  // (Q10 +0.70%, Q12 +0.34%), since a level that adds few vertices costs more
  // bits per vertex. Without the limit on the limit, +1.0% and cow's adaptive
  // stream above the paper's Table 1.1 (22.74 bpv); a limit of 16, +0.64%.
  static constexpr double kCoarsePassShare = 0.25;
  static constexpr double kThinPassLimit = 8.0;
  static constexpr double kThinRetryPassShare = 0.12;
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

  // For a grid of quantBits bits per axis.
  explicit HoleErrorBudget(int quantBits);

  double limit() const { return limit_; }
  // The limit below which a pass over `remaining` of the mesh's `vertices`
  // prefers its candidates (infinite: no preference).
  double lowErrorLimit(size_t remaining, size_t vertices) const;
  bool unlimited() const { return limit_ == std::numeric_limits<double>::infinity(); }
  // Whether a pass that took out `removed` of the `live` vertices left of
  // the mesh's `vertices` is too thin to keep under a finite limit: less than
  // kRetryPassShare of them (kThinRetryPassShare in a coarse pass under a
  // small limit). simplifyOnce then grows the limit and runs its greedy again
  // (SimplifierOptions::budget).
  bool tooThin(size_t removed, size_t live, size_t vertices) const;
  // Doubles the limit (unlimited past the grid): for a pass that took out
  // too few vertices to keep, which is tried again.
  void grow();

 private:
  double limit_;
  double ceiling_;  // past this no hole can be larger: the limit becomes unlimited
};

}  // namespace pwmesh
