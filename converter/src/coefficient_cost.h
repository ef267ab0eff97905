// What the encoder's estimates take a coded coefficient to cost.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace pwmesh {

// 2 log2(1 + m) + 1: roughly what a coefficient of magnitude m costs (its
// exponent, mantissa and sign). A table for the common magnitudes, since the
// predictor choice asks 243 times per new vertex.
inline double estimatedBits(int64_t m) {
  static const std::vector<double> table = [] {
    std::vector<double> t(4096);
    for (size_t i = 0; i < t.size(); ++i) t[i] = 2.0 * std::log2(1.0 + double(i)) + 1.0;
    return t;
  }();
  return m < int64_t(table.size()) ? table[size_t(m)] : 2.0 * std::log2(1.0 + double(m)) + 1.0;
}

}  // namespace pwmesh
