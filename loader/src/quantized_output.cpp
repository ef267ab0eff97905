#include "quantized_output.h"

#include <algorithm>
#include <limits>

namespace pwmesh::detail {
namespace {

uint16_t unsignedTypeForBits(int bits) {
  if (bits <= 8) return kComponentUnsignedByte;
  if (bits <= 16) return kComponentUnsignedShort;
  return kComponentUnsignedInt;
}

// The fewest integers per vertex, at least `components`, that fill a multiple of 4 bytes.
uint32_t paddedStride(uint32_t components, uint16_t componentType) {
  const size_t bytes = componentBytes(componentType);
  uint32_t stride = components;
  while ((stride * bytes) % 4 != 0) ++stride;
  return stride;
}

template <class T>
T clampTo(int32_t v) {
  const int64_t lo = std::numeric_limits<T>::min(), hi = std::numeric_limits<T>::max();
  return static_cast<T>(std::clamp<int64_t>(v, lo, hi));
}

// Vertex i's integers come from source(i); padding is written as 0.
template <class T, class Source>
void storeAs(const QuantizedData& layout, size_t first, size_t end, void* out, Source source) {
  T* o = static_cast<T*>(out) + first * layout.stride;
  for (size_t i = first; i < end; ++i, o += layout.stride) {
    const int32_t* q = source(i);
    uint32_t c = 0;
    for (; c < layout.components; ++c) o[c] = clampTo<T>(q[c]);
    for (; c < layout.stride; ++c) o[c] = 0;
  }
}

template <class Source>
void store(const QuantizedData& layout, size_t first, size_t end, void* out, Source source) {
  switch (layout.componentType) {
    case kComponentByte: return storeAs<int8_t>(layout, first, end, out, source);
    case kComponentUnsignedByte: return storeAs<uint8_t>(layout, first, end, out, source);
    case kComponentShort: return storeAs<int16_t>(layout, first, end, out, source);
    case kComponentUnsignedShort: return storeAs<uint16_t>(layout, first, end, out, source);
    default: return storeAs<uint32_t>(layout, first, end, out, source);
  }
}

}  // namespace

size_t componentBytes(uint16_t componentType) {
  switch (componentType) {
    case kComponentByte:
    case kComponentUnsignedByte: return 1;
    case kComponentShort:
    case kComponentUnsignedShort: return 2;
    default: return 4;
  }
}

QuantizedData positionLayout(const codec::QuantGrid& grid) {
  QuantizedData q;
  q.componentType = grid.bits <= 16 ? kComponentUnsignedShort : kComponentUnsignedInt;
  q.components = 3;
  q.stride = paddedStride(3, q.componentType);
  q.encoding = QuantizedEncoding::Linear;
  q.bits = grid.bits;
  for (int k = 0; k < 3; ++k) {
    q.offset[k] = grid.origin[k];
    q.scale[k] = grid.delta();
  }
  return q;
}

QuantizedData attributeLayout(const codec::AttributeDescriptor& d) {
  QuantizedData q;
  q.components = static_cast<uint32_t>(d.codedComponents());
  switch (d.kind) {
    case codec::AttributeKind::Quantized: {
      q.componentType = unsignedTypeForBits(d.bits);
      q.bits = d.bits;
      // The same binary32 step as codec::dequantizeAttribute.
      const float delta = d.range / static_cast<float>((1u << d.bits) - 1u);
      for (uint32_t c = 0; c < q.components; ++c) {
        q.offset[c] = d.minimum[c];
        q.scale[c] = delta;
      }
      break;
    }
    case codec::AttributeKind::Octahedral:
      q.componentType = unsignedTypeForBits(d.bits);
      q.encoding = QuantizedEncoding::Octahedral;
      q.bits = d.bits;
      break;
    case codec::AttributeKind::Integer: {
      // The accessor's own integer type; an integer attribute presented as floats takes uint32.
      const uint16_t t = d.componentType;
      const bool integerType = t == kComponentByte || t == kComponentUnsignedByte || t == kComponentShort ||
                               t == kComponentUnsignedShort || t == kComponentUnsignedInt;
      q.componentType = integerType ? t : kComponentUnsignedInt;
      for (uint32_t c = 0; c < q.components; ++c) q.scale[c] = 1;
      break;
    }
  }
  q.stride = paddedStride(q.components, q.componentType);
  return q;
}

void storeQuantized(const QuantizedData& layout, const int32_t* coded, size_t codedStride, size_t first, size_t end, void* out) {
  store(layout, first, end, out, [&](size_t i) { return coded + i * codedStride; });
}

void storeQuantizedPositions(const QuantizedData& layout, const int32_t* positions, const uint32_t* wedgeVertex, size_t first,
                             size_t end, void* out) {
  store(layout, first, end, out, [&](size_t i) { return positions + 3 * size_t(wedgeVertex ? wedgeVertex[i] : i); });
}

}  // namespace pwmesh::detail

namespace pwmesh {

size_t QuantizedData::vertexBytes() const { return stride * detail::componentBytes(componentType); }

int64_t QuantizedData::value(uint32_t vertex, uint32_t c) const {
  const size_t i = size_t(vertex) * stride + c;
  switch (componentType) {
    case kComponentByte: return static_cast<const int8_t*>(data)[i];
    case kComponentUnsignedByte: return static_cast<const uint8_t*>(data)[i];
    case kComponentShort: return static_cast<const int16_t*>(data)[i];
    case kComponentUnsignedShort: return static_cast<const uint16_t*>(data)[i];
    default: return static_cast<const uint32_t*>(data)[i];
  }
}

}  // namespace pwmesh
