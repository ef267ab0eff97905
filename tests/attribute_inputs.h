// The attribute inputs the codec tests hand to encodeMesh, set up as the
// converter sets up a glTF primitive's.
#pragma once

#include "pwmesh/encoder.h"

namespace pwmesh::test {

// TEXCOORD_0 on a 12-bit grid: 2 floats per vertex.
inline AttributeInput texcoordInput(const float* uvs) {
  AttributeInput uv;
  uv.descriptor.name = "TEXCOORD_0";
  uv.descriptor.kind = codec::AttributeKind::Quantized;
  uv.descriptor.components = 2;
  uv.descriptor.bits = 12;
  uv.values = uvs;
  return uv;
}

// NORMAL, coded octahedrally in 10 bits: `components` floats per vertex
// (3 for a valid one).
inline AttributeInput normalInput(const float* normals, uint8_t components = 3) {
  AttributeInput normal;
  normal.descriptor.name = "NORMAL";
  normal.descriptor.kind = codec::AttributeKind::Octahedral;
  normal.descriptor.components = components;
  normal.descriptor.bits = 10;
  normal.values = normals;
  return normal;
}

}  // namespace pwmesh::test
