// Quantizing vertex attributes into the integers the codec codes: the
// encoder's half of loader/include/pwmesh/codec/attribute_coding.h.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pwmesh/codec/format.h"
#include "pwmesh/status.h"

namespace pwmesh {

// Fills the descriptor's quantization range from the values (Quantized kind:
// per-component minimum and one range over all components, as Draco does),
// then writes codedComponents() integers per vertex to out[v * stride + ...].
// InvalidArgument, with nothing written, when finite values still span more
// than a float holds, or so little that steps per unit overflow.
Status quantizeAttribute(codec::AttributeDescriptor& descriptor, const float* values, size_t count, int32_t* out, int stride);

}  // namespace pwmesh
