// The pwmesh bitstream, version 1: the constants and the level table. The
// extension spec's Appendix A describes the same layout in prose.
//
// A stream is a sequence of levels, each in its own contiguous byte range:
//   level 0: the stream header, the level table, then the range-coded base mesh;
//   level k: one range-coded refinement that turns level k-1 into level k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh::codec {

constexpr uint8_t kMagic[4] = {'P', 'W', 'M', 'W'};
constexpr uint8_t kVersionMajor = 1;  // a decoder refuses other majors
constexpr uint8_t kVersionMinor = 0;  // minors only add things a decoder may ignore

constexpr int kMinQuantBits = 4;
constexpr int kMaxQuantBits = 20;
constexpr uint32_t kMaxLevels = 64;
constexpr int kMaxSideVertices = 15;  // ring vertices on one side of a split edge

// Fixed-size part of the header: magic, version, quant bits, flags, origin, range, level count.
constexpr size_t kHeaderFixedBytes = 4 + 1 + 1 + 1 + 1 + 4 * 3 + 4 + 4;
constexpr size_t kLevelEntryBytes = 12;  // vertexCount, triangleCount, byteLength

// The uniform grid positions are quantized on. The same convention as Draco's
// position quantization: one cube for all axes, round to nearest.
struct QuantGrid {
  int bits = 12;
  float origin[3] = {0, 0, 0};
  float range = 1;  // extent of the largest axis

  uint32_t maxValue() const { return (1u << bits) - 1u; }
  float delta() const { return range / static_cast<float>(maxValue()); }
  float dequantize(int axis, int32_t q) const { return static_cast<float>(q) * delta() + origin[axis]; }
};

struct LevelEntry {
  uint32_t vertexCount = 0;    // vertices of the mesh after this level
  uint32_t triangleCount = 0;  // triangles of the mesh after this level
  uint32_t byteLength = 0;     // bytes of this level's range (level 0 includes the header)
};

struct StreamHeader {
  uint8_t versionMajor = kVersionMajor;
  uint8_t versionMinor = kVersionMinor;
  uint8_t flags = 0;
  QuantGrid grid;
  std::vector<LevelEntry> levels;

  size_t byteSize() const { return kHeaderFixedBytes + kLevelEntryBytes * levels.size(); }
};

// Limits a decoder enforces before allocating anything.
struct DecodeLimits {
  uint32_t maxVertices = 1u << 26;
  uint32_t maxTriangles = 1u << 27;
};

std::vector<uint8_t> writeStreamHeader(const StreamHeader& header);
// Parses and checks the header at the start of level 0. Needs only its bytes.
Result<StreamHeader> readStreamHeader(const uint8_t* data, size_t size, const DecodeLimits& limits = {});

}  // namespace pwmesh::codec
