// The base mesh coder (spec A.6) since bitstream 10: plain coordinates for a
// small base and predictions for a large one, and triangles attached to an
// edge of an earlier triangle, written here symbol by symbol as the spec
// orders them and read back by the decoder, and the bounds it checks.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/codec/range_decoder.h"
#include "pwmesh/codec/range_encoder.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/encoder.h"
#include "test_meshes.h"

namespace pwmesh {
namespace {

// The first symbol of a stream's base payload: whether its positions are plain (A.6.1).
bool basePositionsArePlain(const std::vector<uint8_t>& stream) {
  Result<codec::StreamHeader> h = codec::readStreamHeader(stream.data(), stream.size());
  EXPECT_TRUE(h.isOk());
  if (!h.isOk()) return false;
  codec::RangeDecoder d(stream.data() + h->headerBytes, h->levels[0].byteLength - h->headerBytes);
  codec::BitModel fresh;
  return d.codeBit(fresh) == 1;
}

TEST(BaseMeshCoder, ASmallBaseIsSentAsPlainCoordinates) {
  const test::TestMesh mesh = test::makeTorus(24, 12);
  auto encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount());
  ASSERT_TRUE(encoded.isOk()) << encoded.status().message();
  ASSERT_LT(encoded->levels[0].vertices, 30u);
  EXPECT_TRUE(basePositionsArePlain(encoded->bytes));
}

TEST(BaseMeshCoder, ALargeDenseBaseIsPredicted) {
  // Unsimplified, a fine torus's neighbours are a few grid cells apart: its
  // predictions cost fewer bits than the 12 of a plain coordinate.
  const test::TestMesh mesh = test::makeTorus(96, 48);
  EncodeOptions options;
  options.maxLevels = 2;
  options.baseVertices = mesh.vertexCount();
  auto encoded = encodeMesh(mesh.positions.data(), mesh.vertexCount(), mesh.indices.data(), mesh.triangleCount(), options);
  ASSERT_TRUE(encoded.isOk()) << encoded.status().message();
  ASSERT_EQ(encoded->levels.size(), 1u);
  EXPECT_FALSE(basePositionsArePlain(encoded->bytes));
  codec::StreamDecoder decoder;
  ASSERT_TRUE(decoder.decodeStream(encoded->bytes.data(), encoded->bytes.size()).isOk());
  EXPECT_EQ(decoder.mesh().triangleCount(), mesh.triangleCount());
}

// Level 0 as a stream: a 12-bit grid, a header declaring `vertices` (as many
// wedges) and `triangles` with `attributes`, then the coded payload.
std::vector<uint8_t> baseStream(uint32_t vertices, uint32_t triangles, const std::vector<uint8_t>& payload,
                                const std::vector<codec::AttributeDescriptor>& attributes = {}) {
  codec::StreamHeader h;
  h.grid.bits = 12;
  h.grid.range = 1;
  h.attributes = attributes;
  codec::LevelEntry base;
  base.vertexCount = base.wedgeCount = vertices;
  base.triangleCount = triangles;
  h.levels.push_back(base);
  std::vector<uint8_t> bytes = codec::writeStreamHeader(h, payload.size());
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  return bytes;
}

// A level 0 of 4 vertices and 2 triangles at 12 bits: triangle 0 of three new
// vertices in plain coordinates, then triangle 1 attached at `offset` from
// triangle 0's first half-edge, with a new third vertex.
std::vector<uint8_t> handWrittenBase(int32_t offset, const int32_t positions[4][3]) {
  codec::RangeEncoder coder;
  codec::BaseMeshModels models;  // fresh, as the decoder starts
  bool ok = true;
  coder.codeBit(models.rawPositions, 1);
  auto newVertex = [&](int context, int v) {
    coder.codeBit(models.newVertex[context], 1);
    for (int a = 0; a < 3; ++a) coder.codeDirect(12, static_cast<uint32_t>(positions[v][a]));
  };
  for (int k = 0; k < 3; ++k) newVertex(k, k);
  coder.codeBit(models.attached, 1);
  codec::codeInteger(coder, models.parentOffset, offset, ok);
  newVertex(3, 3);
  return baseStream(4, 2, coder.finish());
}

constexpr int32_t kPositions[4][3] = {{0, 0, 0}, {4095, 0, 7}, {0, 4095, 100}, {4000, 4000, 4095}};

TEST(BaseMeshCoder, AnAttachedTriangleStartsWithItsEdgeReversed) {
  for (int32_t offset : {0, 1, 2}) {
    SCOPED_TRACE("offset " + std::to_string(offset));
    const std::vector<uint8_t> bytes = handWrittenBase(offset, kPositions);
    codec::StreamDecoder decoder;
    Status st = decoder.decodeBase(bytes.data(), bytes.size());
    ASSERT_TRUE(st.isOk()) << st.message();
    const codec::MeshState& m = decoder.mesh();
    ASSERT_EQ(m.triangleCount(), 2u);
    EXPECT_EQ(m.triangles[0], 0u);
    EXPECT_EQ(m.triangles[1], 1u);
    EXPECT_EQ(m.triangles[2], 2u);
    // Half-edge `offset` of triangle 0 runs from corner offset to the next.
    EXPECT_EQ(m.triangles[3], uint32_t((offset + 1) % 3));
    EXPECT_EQ(m.triangles[4], uint32_t(offset));
    EXPECT_EQ(m.triangles[5], 3u);
    for (int v = 0; v < 4; ++v)
      for (int a = 0; a < 3; ++a) EXPECT_EQ(m.positions[3 * size_t(v) + size_t(a)], kPositions[v][a]);
  }
}

TEST(BaseMeshCoder, AnAttachmentToAnEdgeNotYetDecodedIsCorrupt) {
  for (int32_t offset : {3, 4, -1}) {
    SCOPED_TRACE("offset " + std::to_string(offset));
    const std::vector<uint8_t> bytes = handWrittenBase(offset, kPositions);
    codec::StreamDecoder decoder;
    Status st = decoder.decodeBase(bytes.data(), bytes.size());
    ASSERT_FALSE(st.isOk());
    EXPECT_EQ(st.code(), StatusCode::Corrupt);
    EXPECT_NE(st.message().find("attaches to an edge not yet decoded"), std::string::npos) << st.message();
  }
}

// A level 0 of `count` isolated vertices with one Integer attribute, each
// wedge `step` above the one before (the largest step a coded integer allows
// is under 2^24, so only a long chain of wedges can leave int32).
std::vector<uint8_t> handWrittenIntegerChain(uint32_t count, int32_t step) {
  codec::RangeEncoder coder;
  codec::BaseMeshModels models;
  models.attribute.resize(1);
  bool ok = true;
  coder.codeBit(models.rawPositions, 1);
  for (uint32_t v = 0; v < count; ++v) {
    for (int a = 0; a < 3; ++a) coder.codeDirect(12, (v * 31u + uint32_t(a) * 7u) % 4096u);
    codec::codeInteger(coder, models.attribute[0], step, ok);
  }
  EXPECT_TRUE(ok);
  codec::AttributeDescriptor id;
  id.name = "_ID";
  id.kind = codec::AttributeKind::Integer;
  id.components = 1;
  id.componentType = 5125;  // UNSIGNED_INT
  return baseStream(count, 0, coder.finish(), {id});
}

TEST(BaseMeshCoder, AnIntegerAttributeOutsideInt32IsCorrupt) {
  constexpr int32_t kStep = (1 << 24) - 1;
  // Wedge k holds k+1 steps: 128 steps are 2^31 - 128, the last that fits.
  for (int32_t step : {kStep, -kStep}) {
    SCOPED_TRACE("step " + std::to_string(step));
    const std::vector<uint8_t> fits = handWrittenIntegerChain(128, step);
    codec::StreamDecoder a;
    Status st = a.decodeBase(fits.data(), fits.size());
    ASSERT_TRUE(st.isOk()) << st.message();
    EXPECT_EQ(a.mesh().wedgeValues.back(), 128 * step);

    const std::vector<uint8_t> past = handWrittenIntegerChain(129, step);
    codec::StreamDecoder b;
    st = b.decodeBase(past.data(), past.size());
    ASSERT_FALSE(st.isOk());
    EXPECT_EQ(st.code(), StatusCode::Corrupt);
    EXPECT_NE(st.message().find("base wedge out of range"), std::string::npos) << st.message();
  }
}

}  // namespace
}  // namespace pwmesh
