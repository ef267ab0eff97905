// The binary glTF container: a 12-byte header, a JSON chunk, an optional BIN
// chunk. Only what the loader needs; every length is checked against the bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/loader.h"

namespace pwmesh::detail {

constexpr size_t kGlbHeaderBytes = 12;
constexpr size_t kGlbChunkHeaderBytes = 8;

bool looksLikeGlb(const uint8_t* data, size_t size);

struct GlbChunks {
  ByteSpan json;
  bool hasBin = false;
  uint64_t binOffset = 0;   // of the BIN chunk's data in the file
  uint64_t binLength = 0;   // as the chunk header declares it (for a prefix without it: the most the file length allows)
  size_t binAvailable = 0;  // of those, the bytes actually given (a prefix or a cut file has fewer)
};

// Splits a .glb (or a prefix of one that holds the whole JSON chunk).
Result<GlbChunks> splitGlb(const uint8_t* data, size_t size);

// Decodes the base64 payload of a data: URI; ParseError if it is not one.
Result<std::vector<uint8_t>> decodeDataUri(const std::string& uri);

}  // namespace pwmesh::detail
