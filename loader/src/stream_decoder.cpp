#include "pwmesh/codec/stream_decoder.h"

#include <algorithm>
#include <string>

#include "pwmesh/codec/attribute_coding.h"
#include "pwmesh/codec/range_decoder.h"
#include "huge_pages.h"

namespace pwmesh::codec {

Status StreamDecoder::decodeBase(const uint8_t* data, size_t size) {
  if (levelsDecoded_ != 0) return Status(StatusCode::InvalidArgument, "the base level was already decoded");
  Result<StreamHeader> header = readStreamHeader(data, size, limits_);
  if (!header) return header.status();
  const LevelEntry& base = header->levels[0];
  if (size < base.byteLength)
    return Status(StatusCode::Truncated, "level 0 needs " + std::to_string(base.byteLength) + " bytes, got " + std::to_string(size));
  const size_t headerBytes = header->headerBytes;
  RangeDecoder coder(data + headerBytes, base.byteLength - headerBytes);
  NoBaseOracle oracle;
  MeshState mesh;
  BaseMeshModels models;
  const std::vector<int32_t> maxima = attributeMaxima(*header);
  PWMESH_RETURN_IF_ERROR(codeBaseMesh(coder, oracle, models, mesh, base, header->grid, maxima, (header->flags & kFlagAdaptive) != 0,
                                      (header->flags & kFlagLifting) != 0, header->levels.size() == 1).withContext("level 0"));
  attributeMaxima_ = maxima;
  header_ = std::move(*header);
  mesh_ = std::move(mesh);
  if (header_.levels.size() == 1) releaseMemory(mesh_.twins);  // no refinement will walk them
  baseModels_ = models;
  levelsDecoded_ = 1;
  return Status::ok();
}

Status StreamDecoder::decodeNext(const uint8_t* data, size_t size) {
  if (levelsDecoded_ == 0) return Status(StatusCode::InvalidArgument, "decode the base level first");
  if (levelsDecoded_ >= header_.levels.size()) return Status(StatusCode::InvalidArgument, "every level is already decoded");
  const uint32_t level = levelsDecoded_;
  const LevelEntry& entry = header_.levels[level];
  if (size < entry.byteLength)
    return Status(StatusCode::Truncated, "level " + std::to_string(level) + " needs " + std::to_string(entry.byteLength) +
                                             " bytes, got " + std::to_string(size));
  // Streaming level by level: grow the mesh geometrically (never past the
  // last level's declared size), so it is copied a few times, not per level.
  // The working buffers go first (a new scratch is as good between levels),
  // so as not to hold them and both copies of the growing arrays at once.
  if (mesh_.triangles.capacity() < 3 * size_t(entry.triangleCount)) {
    scratch_ = RefinementScratch();
    reserveFor(growthTarget(level));
  }
  RangeDecoder coder(data, entry.byteLength);
  NoOracle oracle;
  // Refinement checks everything before it touches the mesh; the models are
  // restored on failure so a retry with good bytes decodes the same.
  RefinementModels saved = models_;
  const bool finalLevel = level + 1 == header_.levels.size();
  Status status = refineLevel(coder, oracle, models_, scratch_, mesh_, header_.grid, entry, attributeMaxima_, finalLevel);
  if (!status) {
    models_ = saved;
    return status.withContext("level " + std::to_string(level));
  }
  ++levelsDecoded_;
  // After the last level only the mesh (and the list of rewritten slots) is
  // needed: give the working buffers back (refineLevel has released the twins).
  if (finalLevel) {
    std::vector<uint32_t> rewritten = std::move(scratch_.holeFaces), lifted = std::move(scratch_.liftedVertices);
    scratch_ = RefinementScratch();
    scratch_.holeFaces = std::move(rewritten);
    scratch_.liftedVertices = std::move(lifted);
  }
  return Status::ok();
}

uint64_t StreamDecoder::levelOffset(uint32_t level) const {
  uint64_t offset = 0;
  for (uint32_t i = 0; i < level && i < header_.levels.size(); ++i) offset += header_.levels[i].byteLength;
  return offset;
}

uint32_t StreamDecoder::growthTarget(uint32_t level) const {
  const uint64_t wanted = uint64_t(header_.levels[level].triangleCount) * 3 / 2;
  uint32_t target = level;
  while (target + 1 < header_.levels.size() && header_.levels[target].triangleCount < wanted) ++target;
  return target;
}

void StreamDecoder::reserveFor(uint32_t lastLevel) {
  if (header_.levels.empty()) return;
  // The counts were checked against the limits when the header was read.
  const uint32_t last = static_cast<uint32_t>(std::min<size_t>(lastLevel, header_.levels.size() - 1));
  const LevelEntry& e = header_.levels[last];
  // What the walks read at random gets huge pages where it is large enough (huge_pages.h).
  reserveWithHugePages(mesh_.positions, 3 * size_t(e.vertexCount));
  reserveWithHugePages(mesh_.triangles, 3 * size_t(e.triangleCount));
  // The final level neither walks nor keeps the twins of its own triangles.
  const uint32_t walked = last > 0 && last + 1 == header_.levels.size() ? last - 1 : last;
  reserveWithHugePages(mesh_.twins, 3 * size_t(header_.levels[walked].triangleCount));
  if (mesh_.adaptive) mesh_.precisionShift.reserve(e.vertexCount);
  if (mesh_.hasWedges()) {
    reserveWithHugePages(mesh_.cornerWedges, 3 * size_t(e.triangleCount));
    mesh_.wedgeVertex.reserve(e.wedgeCount);
    mesh_.wedgeValues.reserve(size_t(e.wedgeCount) * size_t(mesh_.attributeStride));
  }
}

Status StreamDecoder::decodeStream(const uint8_t* data, size_t size, uint32_t lastLevel) {
  if (levelsDecoded_ == 0) PWMESH_RETURN_IF_ERROR(decodeBase(data, size));
  // Every level is at hand: allocate the target level's mesh once, instead of
  // growing it level by level (fewer copies and page faults, a lower peak).
  reserveFor(lastLevel);
  while (levelsDecoded_ < header_.levels.size() && levelsDecoded_ <= lastLevel) {
    const uint64_t offset = levelOffset(levelsDecoded_);
    if (offset > size) return Status(StatusCode::Truncated, "stream ends before level " + std::to_string(levelsDecoded_));
    PWMESH_RETURN_IF_ERROR(decodeNext(data + offset, size - static_cast<size_t>(offset)));
  }
  return Status::ok();
}

size_t StreamDecoder::memoryBytes() const {
  return mesh_.memoryBytes() + scratch_.memoryBytes() + sizeof(RefinementModels) + models_.attribute.size() * sizeof(IntegerModel);
}

std::vector<float> StreamDecoder::attributeAsFloat(size_t index) const {
  if (index >= header_.attributes.size() || !mesh_.hasWedges()) return {};
  int offset = 0;
  for (size_t i = 0; i < index; ++i) offset += header_.attributes[i].codedComponents();
  const AttributeDescriptor& a = header_.attributes[index];
  const size_t wedges = mesh_.wedgeCount();
  std::vector<float> out(wedges * a.components);
  dequantizeAttribute(a, mesh_.wedgeValues.data() + offset, mesh_.attributeStride, wedges, out.data());
  return out;
}

std::vector<float> StreamDecoder::positionsAsFloat() const {
  std::vector<float> out(mesh_.positions.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = header_.grid.dequantize(static_cast<int>(i % 3), mesh_.positions[i]);
  return out;
}

}  // namespace pwmesh::codec
