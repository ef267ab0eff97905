#include "pwmesh/level_meshes.h"

#include <algorithm>
#include <string>

#include "pwmesh/codec/stream_decoder.h"

namespace pwmesh {

Result<std::vector<ByteSpan>> streamLevelSpans(const uint8_t* data, size_t size) {
  Result<codec::StreamHeader> header = codec::readStreamHeader(data, size);
  if (!header) return header.status();
  std::vector<ByteSpan> spans;
  spans.reserve(header->levels.size());
  uint64_t offset = 0;
  for (size_t k = 0; k < header->levels.size(); ++k) {
    const uint64_t length = header->levels[k].byteLength;
    if (offset + length > size)
      return Status(StatusCode::Truncated, "level " + std::to_string(k) + " needs bytes " + std::to_string(offset) + ".." +
                                               std::to_string(offset + length) + " but the stream has " + std::to_string(size));
    spans.push_back({data + offset, size_t(length)});
    offset += length;
  }
  return spans;
}

Result<DecodedLevels> decodeLevelMeshes(const std::vector<ByteSpan>& levels, std::vector<uint32_t> wanted) {
  if (levels.empty()) return Status(StatusCode::InvalidArgument, "the stream has no levels");
  if (wanted.empty())
    for (uint32_t k = 0; k < levels.size(); ++k) wanted.push_back(k);
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());

  if (wanted.back() >= levels.size())
    return Status(StatusCode::InvalidArgument,
                  "has levels 0.." + std::to_string(levels.size() - 1) + ", not " + std::to_string(wanted.back()));

  codec::StreamDecoder decoder;
  DecodedLevels out;
  uint64_t fetched = 0;
  size_t next = 0;  // index into `wanted`
  for (uint32_t k = 0; k < levels.size(); ++k) {
    const ByteSpan& span = levels[k];
    const Status status = k == 0 ? decoder.decodeBase(span.data, span.size) : decoder.decodeNext(span.data, span.size);
    if (!status) return status;  // the decoder names the level
    if (k == 0) {
      out.header = decoder.header();
      if (decoder.levelCount() != levels.size())
        return Status(StatusCode::Corrupt, "the header lists " + std::to_string(decoder.levelCount()) + " levels, the container " +
                                               std::to_string(levels.size()));
    }
    fetched += span.size;
    if (k + 1 == levels.size()) out.finalPositions = decoder.positionsAsFloat();
    if (next == wanted.size() || k != wanted[next]) continue;
    LevelMesh mesh;
    mesh.level = k;
    mesh.positions = decoder.positionsAsFloat();
    mesh.triangles = decoder.mesh().triangles;
    mesh.cumulativeBytes = fetched;
    out.levels.push_back(std::move(mesh));
    ++next;
  }
  out.totalBytes = fetched;
  return out;
}

}  // namespace pwmesh
