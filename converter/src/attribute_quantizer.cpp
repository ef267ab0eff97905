#include "pwmesh/attribute_quantizer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pwmesh/codec/attribute_coding.h"

namespace pwmesh {

Status quantizeAttribute(codec::AttributeDescriptor& d, const float* values, size_t count, int32_t* out, int stride) {
  const int n = d.components;
  switch (d.kind) {
    case codec::AttributeKind::Quantized: {
      float lo[4] = {0, 0, 0, 0}, hi[4] = {0, 0, 0, 0};
      for (size_t v = 0; v < count; ++v)
        for (int c = 0; c < n; ++c) {
          const float x = values[v * size_t(n) + size_t(c)];
          if (v == 0 || x < lo[c]) lo[c] = x;
          if (v == 0 || x > hi[c]) hi[c] = x;
        }
      float range = 0;
      for (int c = 0; c < n; ++c) {
        d.minimum[c] = lo[c];
        range = std::max(range, hi[c] - lo[c]);
      }
      d.range = range > 0 ? range : 1.0f;
      const float inverseDelta = static_cast<float>((1u << d.bits) - 1u) / d.range;
      if (!std::isfinite(range) || !std::isfinite(inverseDelta))
        return Status(StatusCode::InvalidArgument, "attribute " + d.name + " spans a range of " + std::to_string(range) +
                                                       ", which cannot be quantized");
      for (size_t v = 0; v < count; ++v)
        for (int c = 0; c < n; ++c)
          out[v * size_t(stride) + size_t(c)] =
              static_cast<int32_t>(std::floor((values[v * size_t(n) + size_t(c)] - d.minimum[c]) * inverseDelta + 0.5f));
      break;
    }
    case codec::AttributeKind::Octahedral:
      for (size_t v = 0; v < count; ++v) {
        const float* x = values + v * size_t(n);
        float unit[3] = {x[0], x[1], x[2]};
        const float len = std::sqrt(unit[0] * unit[0] + unit[1] * unit[1] + unit[2] * unit[2]);
        if (len > 0 && std::isfinite(len)) {
          for (float& u : unit) u /= len;
        } else {
          unit[0] = unit[1] = 0;
          unit[2] = 1;
        }
        codec::encodeOctahedral(unit, d.bits, out + v * size_t(stride));
        if (n == 4) out[v * size_t(stride) + 2] = x[3] < 0 ? 0 : 1;
      }
      break;
    case codec::AttributeKind::Integer:
      for (size_t v = 0; v < count; ++v)
        for (int c = 0; c < n; ++c) out[v * size_t(stride) + size_t(c)] = static_cast<int32_t>(std::lround(values[v * size_t(n) + size_t(c)]));
      break;
  }
  return Status::ok();
}

}  // namespace pwmesh
