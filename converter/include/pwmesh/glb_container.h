// The GLB container (glTF 2.0 binary): a 12-byte header, a JSON chunk and an
// optional BIN chunk, all little-endian and 4-byte aligned.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "pwmesh/status.h"

namespace pwmesh {

inline constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
inline constexpr uint32_t kGlbVersion = 2;
inline constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"
inline constexpr size_t kGlbHeaderSize = 12;
inline constexpr size_t kGlbChunkHeaderSize = 8;

// Views into the bytes given to parseGlb (which must outlive them).
struct GlbChunks {
  std::string_view json;
  const uint8_t* bin = nullptr;  // the BIN chunk including its padding; null if absent
  size_t binSize = 0;
  uint32_t declaredLength = 0;   // the header's total length
};

// True if the bytes start with the GLB magic.
bool hasGlbMagic(const uint8_t* data, size_t size);

// Splits a GLB into its chunks, checking the header, the version and every
// chunk length against the data size. Chunks of unknown type are skipped.
Result<GlbChunks> parseGlb(const uint8_t* data, size_t size);

}  // namespace pwmesh
