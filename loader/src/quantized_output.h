// The Quantized output format (OutputFormat::Quantized): which glTF integer
// type holds POSITION's and each attribute's coded integers, with how to turn
// them into values, and copying the codec's integers into that layout.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pwmesh/codec/format.h"
#include "pwmesh/loader.h"

namespace pwmesh::detail {

// The layout of the grid integers: UNSIGNED_SHORT x 4 up to 16 bits, else UNSIGNED_INT x 3.
QuantizedData positionLayout(const codec::QuantGrid& grid);
// The layout of one attribute's coded integers.
QuantizedData attributeLayout(const codec::AttributeDescriptor& attribute);

// Bytes per integer of a glTF componentType.
size_t componentBytes(uint16_t componentType);

// Writes vertices first..end-1 at `out` (the start of the whole buffer), the
// integers of vertex i being coded[i * codedStride ..], `layout.components` of
// them, clamped to the type's range (only a malformed stream needs that).
void storeQuantized(const QuantizedData& layout, const int32_t* coded, size_t codedStride, size_t first, size_t end, void* out);
// The same for positions: vertex i's three integers are
// positions[3 * wedgeVertex[i]] (or positions[3 * i] when wedgeVertex is null).
void storeQuantizedPositions(const QuantizedData& layout, const int32_t* positions, const uint32_t* wedgeVertex, size_t first,
                             size_t end, void* out);

}  // namespace pwmesh::detail
