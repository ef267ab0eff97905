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
};

struct EncodedLevel {
  uint32_t vertices = 0;
  uint32_t triangles = 0;
  uint32_t bytes = 0;
  double connectivityBits = 0;  // ideal code length of the connectivity symbols
  double geometryBits = 0;      // ideal code length of the positions or coefficients
};

struct EncodedStream {
  std::vector<uint8_t> bytes;
  codec::QuantGrid grid;
  std::vector<EncodedLevel> levels;       // level 0 is the base mesh, the last is the full mesh
  std::vector<uint32_t> decodedToSource;  // vertex i of the decoded mesh is source vertex decodedToSource[i]
  uint32_t droppedDegenerateTriangles = 0;
};

Result<EncodedStream> encodeMesh(const float* positions, uint32_t vertexCount, const uint32_t* indices, uint32_t triangleCount,
                                 const EncodeOptions& options = {});

}  // namespace pwmesh
