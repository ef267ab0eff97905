#include "pwmesh/codec/attribute_coding.h"

#include <cmath>

namespace pwmesh::codec {

void encodeOctahedral(const float* unit, int bits, int32_t* out) {
  const double x = unit[0], y = unit[1], z = unit[2];
  const double l1 = std::fabs(x) + std::fabs(y) + std::fabs(z);
  double u = l1 > 0 ? x / l1 : 0, v = l1 > 0 ? y / l1 : 0;
  if (z < 0) {  // fold the lower half over the diagonals
    const double fu = (1 - std::fabs(v)) * (u >= 0 ? 1 : -1);
    const double fv = (1 - std::fabs(u)) * (v >= 0 ? 1 : -1);
    u = fu;
    v = fv;
  }
  const double scale = double((1u << bits) - 1u);
  out[0] = static_cast<int32_t>(std::floor((u * 0.5 + 0.5) * scale + 0.5));
  out[1] = static_cast<int32_t>(std::floor((v * 0.5 + 0.5) * scale + 0.5));
}

void decodeOctahedral(const int32_t* in, int bits, float* unit) {
  const double scale = double((1u << bits) - 1u);
  double u = in[0] / scale * 2 - 1, v = in[1] / scale * 2 - 1;
  const double z = 1 - std::fabs(u) - std::fabs(v);
  if (z < 0) {
    const double fu = (1 - std::fabs(v)) * (u >= 0 ? 1 : -1);
    const double fv = (1 - std::fabs(u)) * (v >= 0 ? 1 : -1);
    u = fu;
    v = fv;
  }
  const double len = std::sqrt(u * u + v * v + z * z);
  unit[0] = static_cast<float>(u / len);
  unit[1] = static_cast<float>(v / len);
  unit[2] = static_cast<float>(z / len);
}

void dequantizeAttribute(const AttributeDescriptor& a, const int32_t* coded, int stride, size_t wedges, float* out) {
  const int n = a.components;
  for (size_t w = 0; w < wedges; ++w) {
    const int32_t* q = coded + w * size_t(stride);
    float* o = out + w * size_t(n);
    switch (a.kind) {
      case AttributeKind::Quantized: {
        const float delta = a.range / static_cast<float>((1u << a.bits) - 1u);
        for (int c = 0; c < n; ++c) o[c] = static_cast<float>(q[c]) * delta + a.minimum[c];
        break;
      }
      case AttributeKind::Octahedral:
        decodeOctahedral(q, a.bits, o);
        if (n == 4) o[3] = q[2] ? 1.0f : -1.0f;
        break;
      case AttributeKind::Integer:
        for (int c = 0; c < n; ++c) o[c] = static_cast<float>(q[c]);
        break;
    }
  }
}

}  // namespace pwmesh::codec
