// Bjøntegaard delta rate: the average rate difference between two
// rate-distortion curves at equal distortion, over their overlapping range.
#pragma once

#include <optional>
#include <vector>

namespace pwmesh {

struct RatePoint {
  double bpv = 0;       // rate
  double distortion = 0;  // e.g. RMS / bounding-box diagonal; must be > 0
};

// Percent of rate `test` needs more (+) or less (-) than `reference` at equal
// distortion. Each curve: log(rate) fitted as a cubic (fewer points: lower
// degree) in log(distortion) by least squares, both integrated over the shared
// log-distortion range. Empty when a curve has fewer than 2 usable points or
// the ranges do not overlap.
std::optional<double> bdRatePercent(const std::vector<RatePoint>& reference, const std::vector<RatePoint>& test);

// The lowest rate at which a curve reaches `distortion` (log-log interpolation
// between its points); empty if it never does.
std::optional<double> rateAtDistortion(const std::vector<RatePoint>& curve, double distortion);
// The distortion a curve has at rate `bpv` (log-log interpolation between its
// points); empty outside the curve's range of rates or where a distortion is 0.
std::optional<double> distortionAtRate(const std::vector<RatePoint>& curve, double bpv);
// Of the points of `test` within the range of rates of `reference`: how many
// there are, and at how many `test` has less distortion than `reference` at
// the same rate (a progressive stream's levels against a discrete LOD chain).
// `referenceBelowLast` counts those compared points at whose rate `reference`
// already has less distortion than test's last point: a stream lossless at Q
// ends on the quantized mesh, and where a chain of simplified meshes at the
// same Q sits closer to the original than that mesh does, none of its levels
// short of the final can be expected below the chain.
struct CurveBelow {
  int compared = 0;
  int below = 0;
  int referenceBelowLast = 0;
};
CurveBelow pointsBelow(const std::vector<RatePoint>& reference, const std::vector<RatePoint>& test);

}  // namespace pwmesh
