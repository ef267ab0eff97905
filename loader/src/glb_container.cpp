#include "glb_container.h"

#include <algorithm>
#include <cstring>

namespace pwmesh::detail {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;     // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;      // "BIN\0"

uint32_t readU32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

}  // namespace

bool looksLikeGlb(const uint8_t* data, size_t size) { return size >= 4 && readU32(data) == kGlbMagic; }

Result<GlbChunks> splitGlb(const uint8_t* data, size_t size) {
  if (size < kGlbHeaderBytes + kGlbChunkHeaderBytes) return Status(StatusCode::Truncated, "glb: shorter than its header");
  if (readU32(data) != kGlbMagic) return Status(StatusCode::ParseError, "glb: bad magic");
  if (readU32(data + 4) != 2) return Status(StatusCode::Unsupported, "glb: container version " + std::to_string(readU32(data + 4)) + " (only 2 exists)");
  const uint64_t declared = readU32(data + 8);
  const uint64_t jsonLength = readU32(data + 12);
  if (readU32(data + 16) != kChunkJson) return Status(StatusCode::ParseError, "glb: the first chunk is not JSON");
  const uint64_t jsonEnd = kGlbHeaderBytes + kGlbChunkHeaderBytes + jsonLength;
  if (jsonEnd > declared) return Status(StatusCode::ParseError, "glb: the JSON chunk runs past the declared file length");
  if (jsonEnd > size) return Status(StatusCode::Truncated, "glb: the JSON chunk needs " + std::to_string(jsonEnd) + " bytes, got " + std::to_string(size));
  GlbChunks out;
  out.json = {data + kGlbHeaderBytes + kGlbChunkHeaderBytes, static_cast<size_t>(jsonLength)};
  // Chunks are 4-byte aligned; the BIN chunk, if any, comes right after.
  const uint64_t binHeader = (jsonEnd + 3) & ~uint64_t(3);
  if (binHeader + kGlbChunkHeaderBytes > declared) return out;
  if (binHeader + kGlbChunkHeaderBytes > size) {
    // A prefix that ends before the BIN chunk's header: the chunk, if any,
    // starts there and ends by the declared file length. None of it is at hand.
    out.hasBin = true;
    out.binOffset = binHeader + kGlbChunkHeaderBytes;
    out.binLength = declared - out.binOffset;
    return out;
  }
  if (readU32(data + binHeader + 4) != kChunkBin) return out;
  out.hasBin = true;
  out.binOffset = binHeader + kGlbChunkHeaderBytes;
  out.binLength = readU32(data + binHeader);
  if (out.binOffset + out.binLength > declared) return Status(StatusCode::ParseError, "glb: the BIN chunk runs past the declared file length");
  out.binAvailable = static_cast<size_t>(std::min<uint64_t>(out.binLength, size - out.binOffset));
  return out;
}

Result<std::vector<uint8_t>> decodeDataUri(const std::string& uri) {
  const size_t comma = uri.find(',');
  if (uri.rfind("data:", 0) != 0 || comma == std::string::npos || comma < 7 || uri.compare(comma - 7, 7, ";base64") != 0)
    return Status(StatusCode::ParseError, "buffer uri is not a base64 data: URI");
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<uint8_t> out;
  out.reserve((uri.size() - comma) / 4 * 3);
  uint32_t bits = 0;
  int count = 0;
  for (size_t i = comma + 1; i < uri.size() && uri[i] != '='; ++i) {
    const int v = value(uri[i]);
    if (v < 0) return Status(StatusCode::ParseError, "buffer data: URI has a character outside base64");
    bits = (bits << 6) | uint32_t(v);
    if (++count == 4) {
      out.push_back(uint8_t(bits >> 16));
      out.push_back(uint8_t(bits >> 8));
      out.push_back(uint8_t(bits));
      bits = 0;
      count = 0;
    }
  }
  if (count == 1) return Status(StatusCode::ParseError, "buffer data: URI has a dangling base64 character");
  if (count == 2) out.push_back(uint8_t(bits >> 4));
  if (count == 3) {
    out.push_back(uint8_t(bits >> 10));
    out.push_back(uint8_t(bits >> 2));
  }
  return out;
}

}  // namespace pwmesh::detail
