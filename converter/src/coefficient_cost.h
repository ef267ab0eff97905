// What the encoder's estimates take a coded coefficient to cost, and what a
// level's details would cost under each predictor.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "pwmesh/codec/vertex_predictor.h"

namespace pwmesh {

// 2 log2(1 + m) + 1 for m below kEstimatedBitsTableSize: roughly what a
// coefficient of magnitude m costs (its exponent, mantissa and sign). A table,
// since the predictor choice asks 243 times per new vertex.
constexpr int64_t kEstimatedBitsTableSize = 4096;
inline const double* estimatedBitsTable() {
  static const std::vector<double> table = [] {
    std::vector<double> t(kEstimatedBitsTableSize);
    for (size_t i = 0; i < t.size(); ++i) t[i] = 2.0 * std::log2(1.0 + double(i)) + 1.0;
    return t;
  }();
  return table.data();
}
inline double estimatedBits(int64_t m, const double* table) {
  return m < kEstimatedBitsTableSize ? table[size_t(m)] : 2.0 * std::log2(1.0 + double(m)) + 1.0;
}
inline double estimatedBits(int64_t m) { return estimatedBits(m, estimatedBitsTable()); }

// floor(x) as an integer, for |x| < 2^62: a truncation, one lower for a
// negative x with a fraction. The same value as std::floor, without its call
// on a CPU that has no SSE4.1 rounding instruction.
inline int64_t floorToInt(double x) {
  const int64_t t = static_cast<int64_t>(x);
  return t - (double(t) > x ? 1 : 0);
}

// The estimated bits of a level's details under every predictor (t, u) of
// vertex_predictor.h. In floating point, which is as good for an estimate and
// spares 243 integer divisions per new vertex. The level oracle chooses the
// weights of an unlifted level with it, and the lifting analysis those of a
// lifted one.
class PredictorCosts {
 public:
  static constexpr int kT = codec::kPredictorWeights, kU = codec::kMaxCurvatureWeight + 1;

  // Adds axis k of a new vertex whose true coordinate is `truth`.
  void add(const codec::PredictionInputs& in, int k, double truth) {
    const double mid = 0.5 * double(in.ends[k]), towardsCentroid = double(in.sum[k]) / double(in.ring) - mid;
    const double laplacian = double(in.curve[k]) / (2.0 * double(in.ringProduct));
    // Each term once, summed in the same order as before (the same doubles).
    double curvature[kU];
    for (int u = 0; u < kU; ++u) curvature[u] = u / 16.0 * laplacian;
    const double* table = estimatedBitsTable();
    const int64_t exact = static_cast<int64_t>(truth);
    for (int t = 0; t < kT; ++t) {
      const double centred = mid + t / 8.0 * towardsCentroid;
      double* cost = &cost_[size_t(t) * kU];
      for (int u = 0; u < kU; ++u) {
        const int64_t d = exact - floorToInt(centred + curvature[u] + 0.5);
        cost[u] += estimatedBits(d < 0 ? -d : d, table);
      }
    }
  }
  double at(int t, int u) const { return cost_[size_t(t) * kU + size_t(u)]; }
  // The cheapest t without the curvature term, and the cheapest (t, u > 0)
  // with it; the first of equals.
  void best(int& plainT, int& curvedT, int& curvedU) const {
    plainT = 0;
    curvedT = 0;
    curvedU = 1;
    for (int t = 0; t < kT; ++t) {
      if (at(t, 0) < at(plainT, 0)) plainT = t;
      for (int u = 1; u < kU; ++u)
        if (at(t, u) < at(curvedT, curvedU)) {
          curvedT = t;
          curvedU = u;
        }
    }
  }

 private:
  std::vector<double> cost_ = std::vector<double>(size_t(kT) * kU, 0.0);
};

}  // namespace pwmesh
