// The meshes of chosen levels of a progressive stream, decoded in order, with
// what each cost to fetch. The level bytes come as one span per level, so the
// same decoding serves a .pwm file (spans from its level table) and a glTF
// asset (spans from the extension's level bufferViews, via ProgressiveAsset).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/loader.h"  // ByteSpan
#include "pwmesh/status.h"

namespace pwmesh {

struct LevelMesh {
  uint32_t level = 0;
  std::vector<float> positions;     // 3 per vertex, dequantized
  std::vector<uint32_t> triangles;  // 3 per triangle
  uint64_t cumulativeBytes = 0;     // bytes of levels 0..level: what a loader fetched to show it
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
  uint32_t triangleCount() const { return static_cast<uint32_t>(triangles.size() / 3); }
};

struct DecodedLevels {
  codec::StreamHeader header;
  std::vector<LevelMesh> levels;     // the wanted levels, ascending
  std::vector<float> finalPositions; // the last level's positions, whether wanted or not (pictures frame on it)
  uint64_t totalBytes = 0;           // every level's bytes
};

// The byte range of every level of a whole stream in memory (a .pwm file),
// from its header's level table; fails if the table and the size disagree.
Result<std::vector<ByteSpan>> streamLevelSpans(const uint8_t* data, size_t size);

// Decodes every level in order and keeps the wanted ones. `wanted` empty
// means every level; a level beyond the stream is an error.
Result<DecodedLevels> decodeLevelMeshes(const std::vector<ByteSpan>& levels, std::vector<uint32_t> wanted);

}  // namespace pwmesh
