#include "pwmesh/glb_container.h"

#include <string>

namespace pwmesh {
namespace {

uint32_t readLe32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

}  // namespace

bool hasGlbMagic(const uint8_t* data, size_t size) { return size >= 4 && readLe32(data) == kGlbMagic; }

Result<GlbChunks> parseGlb(const uint8_t* data, size_t size) {
  if (size < kGlbHeaderSize)
    return errorStatus(StatusCode::Truncated, "GLB is only " + std::to_string(size) + " bytes; its header needs 12");
  if (!hasGlbMagic(data, size)) return errorStatus(StatusCode::ParseError, "not a GLB file (bad magic, expected 'glTF')");
  const uint32_t version = readLe32(data + 4);
  if (version != kGlbVersion)
    return errorStatus(StatusCode::UnsupportedVersion, "GLB version " + std::to_string(version) + " is not supported (only 2)");
  GlbChunks chunks;
  chunks.declaredLength = readLe32(data + 8);
  if (chunks.declaredLength > size)
    return errorStatus(StatusCode::Truncated, "GLB is truncated: its header says " + std::to_string(chunks.declaredLength) +
                                                  " bytes but the file has " + std::to_string(size));
  if (chunks.declaredLength < kGlbHeaderSize + kGlbChunkHeaderSize)
    return errorStatus(StatusCode::ParseError, "GLB length " + std::to_string(chunks.declaredLength) + " leaves no room for the JSON chunk");

  size_t pos = kGlbHeaderSize;
  const size_t end = chunks.declaredLength;
  bool first = true;
  while (pos < end) {
    if (end - pos < kGlbChunkHeaderSize)
      return errorStatus(StatusCode::Truncated, "GLB chunk header at byte " + std::to_string(pos) + " is cut off");
    const uint32_t chunkLength = readLe32(data + pos);
    const uint32_t chunkType = readLe32(data + pos + 4);
    pos += kGlbChunkHeaderSize;
    if (chunkLength > end - pos)
      return errorStatus(StatusCode::Truncated, "GLB chunk at byte " + std::to_string(pos - kGlbChunkHeaderSize) + " says " +
                                                    std::to_string(chunkLength) + " bytes but only " +
                                                    std::to_string(end - pos) + " remain");
    if (first) {
      if (chunkType != kGlbChunkJson)
        return errorStatus(StatusCode::ParseError, "the first GLB chunk is not JSON");
      chunks.json = std::string_view(reinterpret_cast<const char*>(data + pos), chunkLength);
      first = false;
    } else if (chunkType == kGlbChunkBin && chunks.bin == nullptr) {
      chunks.bin = data + pos;
      chunks.binSize = chunkLength;
    }  // other chunk types are ignored, as the spec asks
    pos += chunkLength;
  }
  if (first) return errorStatus(StatusCode::ParseError, "GLB has no JSON chunk");
  return chunks;
}

}  // namespace pwmesh
