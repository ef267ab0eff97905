#include "pwmesh/codec/range_encoder.h"

#include <cmath>
#include <vector>

namespace pwmesh::codec {

double RangeEncoder::bitCost(uint16_t p0, int bit) {
  // -log2(q / kProbOne) for every q, worked out once: a logarithm per coded
  // bit was 2% of an encode. 1 - p0 / kProbOne is (kProbOne - p0) / kProbOne
  // exactly (both are multiples of 2^-15), so one table serves both bits.
  static const std::vector<double> table = [] {
    std::vector<double> t(kProbOne + 1);
    for (uint32_t q = 0; q <= kProbOne; ++q) t[q] = -std::log2(q / double(kProbOne));
    return t;
  }();
  return table[bit == 0 ? p0 : kProbOne - p0];
}

double RangeEncoder::symbolCost(const FrequencyModel& m, int s) {
  return -std::log2(static_cast<double>(m.frequency(s)) / m.total());
}

}  // namespace pwmesh::codec
