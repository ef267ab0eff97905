// The pwmesh encoder: one triangle mesh in, one progressive stream out.
#pragma once

#include <cstdint>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/status.h"

namespace pwmesh {

struct EncodeOptions {
  int quantBits = 12;          // position grid, 4..20
  bool wgc = false;            // Wavelet Geometric Criterion: refuse merges that cut sharp features
  uint32_t baseVertices = 0;   // stop simplifying at or below this many vertices (0: as far as it goes)
  uint32_t maxLevels = codec::kMaxLevels;  // levels including the base, 2..64
  // Adaptive precision: quantBits becomes the maximum precision Qm, and each
  // vertex is sent with only the bits its nearest-neighbour distance needs.
  bool adaptive = false;
  int threshold = 200;  // squared quantized distance a vertex must keep to its neighbour
  // Where that neighbour is looked for. In the final mesh (the default), or
  // among the vertices of the level that introduces the vertex, as the paper
  // reads: coarse levels are sparse, so their vertices get fewer bits. The
  // second makes the coarse levels closer at equal bytes and the final level
  // coarser (docs/adaptive-threshold.md).
  enum class Neighbours { FinalMesh, OwnLevel };
  Neighbours neighbours = Neighbours::FinalMesh;
  // When the mesh is largely a 1:4 subdivision, also try taking the
  // subdivision's vertices out first, and keep that stream if it is smaller.
  bool subdivisionAware = true;
  // The lifting update step (loader/include/pwmesh/codec/lifting.h): the
  // coarse levels follow the surface more closely, for a slightly larger
  // stream; still lossless at the last level. Uniform precision only.
  bool lifting = false;
};

struct EncodedLevel {
  uint32_t vertices = 0;
  uint32_t triangles = 0;
  uint32_t bytes = 0;
  double connectivityBits = 0;  // ideal code length of the connectivity symbols
  double geometryBits = 0;      // ideal code length of the positions or coefficients
  bool subdivision = false;     // a subdivision level (pwmesh/codec/subdivision_level.h), not a general one
  int liftingWeight = 0;        // lambda of a lifted level (pwmesh/codec/lifting.h), 0 for none
};

struct EncodedStream {
  std::vector<uint8_t> bytes;
  codec::QuantGrid grid;
  std::vector<codec::AttributeDescriptor> attributes;
  std::vector<EncodedLevel> levels;       // level 0 is the base mesh, the last is the full mesh
  // Without attributes: decoded vertex i is source vertex decodedToSource[i].
  // With attributes: decoded wedge i is (one of the identical) source vertices decodedToSource[i].
  std::vector<uint32_t> decodedToSource;
  uint32_t droppedDegenerateTriangles = 0;  // a repeated vertex (after welding, with attributes)
  uint32_t droppedUnusedVertices = 0;       // attribute variants no triangle uses
  // Vertices taken out along the coarse edges of a detected 1:4 subdivision
  // (0 when none was found, or when the general analysis gave a smaller stream).
  uint32_t subdivisionMidpoints = 0;
  // Adaptive mode: the largest position error the precision adds, per axis, in
  // grid units (half the coarsest cell) and in mesh units. 0 in uniform mode.
  double maxErrorGridUnits = 0;
  double maxError = 0;
  std::vector<uint8_t> precisionShifts;  // per decoded vertex, adaptive mode only
  // The stream lifts (EncodeOptions::lifting, unless a lifted position would
  // have left the bounds a decoder accepts; then it is coded without).
  bool lifted = false;
};

// One vertex attribute to carry through the levels. The descriptor's name,
// kind, components, bits, normalized and componentType are the caller's; the
// quantization range is computed from the values.
struct AttributeInput {
  codec::AttributeDescriptor descriptor;
  const float* values = nullptr;  // descriptor.components per source vertex
};

// Encodes a triangle mesh. Without attributes, vertices are coded as given.
// With attributes, source vertices are glTF vertices: those at bit-identical
// positions are welded into one geometry vertex whose attribute variants
// (wedges) ride along, so that seams cannot crack at any level.
Result<EncodedStream> encodeMesh(const float* positions, uint32_t vertexCount, const uint32_t* indices, uint32_t triangleCount,
                                 const EncodeOptions& options = {}, const std::vector<AttributeInput>& attributes = {});

}  // namespace pwmesh
