// The Draco baseline: libdraco behind a small interface, so that compare, the
// tests and the benchmarks measure pwmesh against Draco at the same
// quantization. This header includes no Draco header.
//
// Encoding follows Debian's `draco_encoder -qp Q -cl N` (Draco 1.5.5):
//   speed = 10 - compressionLevel, Encoder::SetSpeedOptions(speed, speed),
//   Encoder::SetAttributeQuantization(POSITION, quantPosition).
// The mesh is handed to Draco the way its OBJ loader builds one: a point per
// triangle corner, then repeated attribute values and repeated points merged,
// so points are numbered in order of first use. The output is then the same
// bytes as draco_encoder writes for an OBJ of these vertices and triangles
// (checked for cl 0..10 on the shared models, with repeated and unused
// vertices). Unused vertices are not encoded but still widen the grid.
//
// Draco's position grid (AttributeQuantizationTransform in Draco 1.5.5, read
// from its headers and checked against the disassembly of libdraco.so.7).
// Every step is IEEE single precision, one rounding per operation, no fused
// multiply-add; pwmesh's own codec uses the same grid:
//   origin[c]  = the smallest value of axis c over ALL given positions
//                (unreferenced vertices included)
//   range      = the largest (max[c] - min[c]) over the axes, a float
//                subtraction; 1.0f if every extent is 0
//   maxQ       = 2^q - 1
//   quantize   : d = v - origin[c];  s = d * (float(maxQ) / range);
//                q = int32(floorf(s + 0.5f))
//   dequantize : v' = float(q) * (range / float(maxQ)) + origin[c]
// Note that the quantizer multiplies by float(maxQ) / range while the
// dequantizer multiplies by range / float(maxQ): each factor is rounded to
// float on its own, so neither is the exact inverse of the other.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh::draco_baseline {

struct DracoOptions {
  int quantPosition = 12;     // bits, 1..30; 0 keeps float positions
  int compressionLevel = 10;  // 0..10 as in draco_encoder -cl (10 = smallest)
  // The rest apply only to encodePrimitive with positionsOnly == false, and only
  // to float attributes (integer attributes are always coded losslessly).
  // 0 keeps the floats as they are.
  int quantNormal = 10, quantTexcoord = 12, quantColor = 10, quantGeneric = 8;
  bool positionsOnly = true;  // encodePrimitive: ignore every attribute but POSITION
};

// Draco's quantization grid for positions: see the header comment.
struct DracoGrid {
  float origin[3];
  float range;
  int bits;
};

struct DracoDecoded {
  std::vector<float> positions;   // x, y, z per decoded point
  std::vector<uint32_t> indices;  // 3 per triangle
};

// The libdraco version this build links, e.g. "1.5.5".
std::string version();

// A positions-only mesh, byte for byte what `draco_encoder -qp Q -cl N` writes
// for the same vertices and triangles. indices holds 3 * triangleCount entries.
Result<std::vector<uint8_t>> encodeMesh(const float* positions, size_t vertexCount, const uint32_t* indices,
                                        size_t triangleCount, const DracoOptions& options);

// A primitive with its attributes: NORMAL, TEXCOORD_n, COLOR_n and every other
// attribute as GENERIC, each at its quantization. Draco attribute ids follow
// the order POSITION (0), then the primitive's attributes in source order.
Result<std::vector<uint8_t>> encodePrimitive(const Primitive& primitive, const DracoOptions& options);

// Decodes a Draco mesh: its POSITION attribute and triangles. Draco reorders
// points and faces and splits non-manifold vertices, so the result matches
// the input only up to a renumbering.
Result<DracoDecoded> decodeMesh(const uint8_t* data, size_t size);

// The grid Draco quantizes these positions to at `bits` (1..30).
Result<DracoGrid> positionGrid(const float* positions, size_t vertexCount, int bits);

// One coordinate on the grid, exactly as Draco computes it. Keep these in
// plain float arithmetic: contracting them into an FMA would change results.
inline int32_t quantizeCoordinate(const DracoGrid& grid, int axis, float value) {
  const float maxQ = static_cast<float>((uint32_t{1} << grid.bits) - 1);
  const float inverseDelta = maxQ / grid.range;
  const float scaled = (value - grid.origin[axis]) * inverseDelta;
  return static_cast<int32_t>(std::floor(scaled + 0.5f));
}

inline float dequantizeCoordinate(const DracoGrid& grid, int axis, int32_t q) {
  const float maxQ = static_cast<float>((uint32_t{1} << grid.bits) - 1);
  const float delta = grid.range / maxQ;
  const float scaled = static_cast<float>(q) * delta;
  return scaled + grid.origin[axis];
}

}  // namespace pwmesh::draco_baseline
