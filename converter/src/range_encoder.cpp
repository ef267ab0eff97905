#include "pwmesh/codec/range_encoder.h"

#include <cmath>

namespace pwmesh::codec {

double RangeEncoder::bitCost(uint16_t p0, int bit) {
  const double p = bit == 0 ? p0 / double(kProbOne) : 1.0 - p0 / double(kProbOne);
  return -std::log2(p);
}

double RangeEncoder::symbolCost(const FrequencyModel& m, int s) {
  return -std::log2(static_cast<double>(m.frequency(s)) / m.total());
}

}  // namespace pwmesh::codec
