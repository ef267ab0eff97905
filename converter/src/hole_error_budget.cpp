#include "hole_error_budget.h"

#include <cmath>

namespace pwmesh {

HoleErrorBudget::HoleErrorBudget(int quantBits)
    : limit_(kStart),
      // The grid's diagonal: no point of a hole is further than that from its triangles.
      ceiling_(std::ldexp(2.0, quantBits)) {}

void HoleErrorBudget::grow() {
  limit_ *= 2;
  if (limit_ > ceiling_) limit_ = std::numeric_limits<double>::infinity();
}

bool HoleErrorBudget::tooThin(size_t removed, size_t live, size_t vertices) const {
  if (unlimited()) return false;
  const bool coarse = double(live) <= kCoarsePassShare * double(vertices) && limit_ <= kThinPassLimit;
  return double(removed) < (coarse ? kThinRetryPassShare : kRetryPassShare) * double(live);
}

double HoleErrorBudget::lowErrorLimit(size_t remaining, size_t vertices) const {
  if (unlimited() || double(remaining) > kLowErrorPassShare * double(vertices)) return std::numeric_limits<double>::infinity();
  return kLowErrorShare * limit_;
}

}  // namespace pwmesh
