#include "hole_error_budget.h"

#include <algorithm>
#include <cmath>

namespace pwmesh {

double meanEdgeLength(const std::vector<int32_t>& positions, const std::vector<uint32_t>& triangles) {
  double sum = 0;
  size_t edges = 0;
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const int32_t* a = &positions[3 * size_t(triangles[t + size_t(k)])];
      const int32_t* b = &positions[3 * size_t(triangles[t + size_t((k + 1) % 3)])];
      const double dx = double(a[0]) - b[0], dy = double(a[1]) - b[1], dz = double(a[2]) - b[2];
      sum += std::sqrt(dx * dx + dy * dy + dz * dz);
      ++edges;
    }
  }
  return edges ? sum / double(edges) : 0.0;
}

HoleErrorBudget::HoleErrorBudget(const std::vector<int32_t>& positions, const std::vector<uint32_t>& triangles, int quantBits)
    : limit_(std::max(kFloor, kEdgeShare * meanEdgeLength(positions, triangles))),
      // The grid's diagonal: no point of a hole is further than that from its triangles.
      ceiling_(std::ldexp(2.0, quantBits)) {}

void HoleErrorBudget::grow() {
  limit_ *= 2;
  if (limit_ > ceiling_) limit_ = std::numeric_limits<double>::infinity();
}

double HoleErrorBudget::lowErrorLimit(size_t remaining, size_t vertices) const {
  if (unlimited() || double(remaining) > kLowErrorPassShare * double(vertices)) return std::numeric_limits<double>::infinity();
  return kLowErrorShare * limit_;
}

bool HoleErrorBudget::afterPass(size_t removed, size_t vertices) {
  if (unlimited() || double(removed) >= kFullPassShare * double(vertices)) return false;
  grow();
  return true;
}

}  // namespace pwmesh
