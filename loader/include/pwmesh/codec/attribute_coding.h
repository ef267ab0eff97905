// Turning attribute values into the integers the codec codes, and back.
// Quantization is the encoder's (converter/); dequantization is here because
// every decoder needs it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pwmesh/codec/format.h"

namespace pwmesh::codec {

// Writes `components` floats per wedge from the coded integers (which start at
// `coded` and repeat every `stride` integers).
void dequantizeAttribute(const AttributeDescriptor& attribute, const int32_t* coded, int stride, size_t wedges, float* out);

// Octahedral mapping of a unit vector onto two integers of `bits` each.
void encodeOctahedral(const float* unit, int bits, int32_t* out);
void decodeOctahedral(const int32_t* in, int bits, float* unit);

}  // namespace pwmesh::codec
