// Decodes a pwmesh stream level by level. Every byte is untrusted: counts are
// checked against limits before allocation, and a failed level leaves the
// mesh of the previous level intact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pwmesh/codec/base_mesh_coder.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/codec/refinement.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {

class StreamDecoder {
 public:
  explicit StreamDecoder(DecodeLimits limits = {}) : limits_(limits) {}

  // Level 0: the header and the base mesh, from exactly level 0's bytes (or more).
  Status decodeBase(const uint8_t* data, size_t size);
  // The next level, from exactly that level's bytes.
  Status decodeNext(const uint8_t* data, size_t size);
  // Levels 0..lastLevel from a whole stream in memory (all levels by default).
  Status decodeStream(const uint8_t* data, size_t size, uint32_t lastLevel = UINT32_MAX);
  // Allocates room for the mesh of `lastLevel` up front (decodeStream does this;
  // callers feeding decodeNext themselves may too, once they know their target).
  void reserveFor(uint32_t lastLevel);

  const StreamHeader& header() const { return header_; }
  uint32_t levelsDecoded() const { return levelsDecoded_; }
  uint32_t levelCount() const { return static_cast<uint32_t>(header_.levels.size()); }
  // Byte offset of a level within the stream.
  uint64_t levelOffset(uint32_t level) const;
  // The mesh of the last decoded level. Its twins are released after the
  // stream's final level, since only refinement needs them.
  const MeshState& mesh() const { return mesh_; }
  std::vector<float> positionsAsFloat() const;
  // Attribute `index` of every wedge as floats (dequantized, decoded from
  // octahedral, or the exact integers), `components` per wedge.
  std::vector<float> attributeAsFloat(size_t index) const;
  // After a successful decodeNext: the triangle slots that level rewrote (the
  // slots of the triangles it replaced, reused by the first triangles of each
  // new fan). Its other triangles were appended. Empty after decodeBase.
  const std::vector<uint32_t>& rewrittenTriangles() const { return scratch_.holeFaces; }
  // After a successful decodeNext: the old vertices the level moved back
  // (lifting.h), in split order, a vertex once per split edge it ends. Empty
  // when the level did not lift, and after decodeBase.
  const std::vector<uint32_t>& liftedVertices() const { return scratch_.liftedVertices; }
  // Heap bytes held now: the mesh and the working buffers kept between levels.
  size_t memoryBytes() const;

 private:
  // The level to reserve for when level `level` outgrows the mesh: about 1.5 x its size.
  uint32_t growthTarget(uint32_t level) const;

  DecodeLimits limits_;
  StreamHeader header_;
  std::vector<int32_t> attributeMaxima_;
  uint32_t levelsDecoded_ = 0;
  MeshState mesh_;
  BaseMeshModels baseModels_;
  RefinementModels models_;
  RefinementScratch scratch_;
};

}  // namespace pwmesh::codec
