// OutputFormat::Quantized: at every level of a few assets, the integers
// dequantized with the parameters the loader returns are the Float32 output,
// they lie within their bits and their glTF type, and the deltas say which
// vertices are new in both formats alike.
#include <gtest/gtest.h>

#include <set>

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "loader_test_assets.h"
#include "pwmesh/codec/attribute_coding.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/loader.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

int64_t typeMaximum(uint16_t componentType) {
  switch (componentType) {
    case kComponentByte: return std::numeric_limits<int8_t>::max();
    case kComponentUnsignedByte: return std::numeric_limits<uint8_t>::max();
    case kComponentShort: return std::numeric_limits<int16_t>::max();
    case kComponentUnsignedShort: return std::numeric_limits<uint16_t>::max();
    default: return std::numeric_limits<uint32_t>::max();
  }
}

int64_t typeMinimum(uint16_t componentType) {
  if (componentType == kComponentByte) return std::numeric_limits<int8_t>::min();
  if (componentType == kComponentShort) return std::numeric_limits<int16_t>::min();
  return 0;
}

size_t bytesOf(uint16_t componentType) {
  if (componentType == kComponentByte || componentType == kComponentUnsignedByte) return 1;
  if (componentType == kComponentShort || componentType == kComponentUnsignedShort) return 2;
  return 4;
}

// Everything but `data` is the same in both formats.
void expectSameLayout(const QuantizedData& a, const QuantizedData& b) {
  EXPECT_EQ(a.componentType, b.componentType);
  EXPECT_EQ(a.components, b.components);
  EXPECT_EQ(a.stride, b.stride);
  EXPECT_EQ(a.encoding, b.encoding);
  EXPECT_EQ(a.bits, b.bits);
  EXPECT_EQ(0, std::memcmp(a.offset, b.offset, sizeof a.offset));
  EXPECT_EQ(0, std::memcmp(a.scale, b.scale, sizeof a.scale));
}

// The integers of every vertex: in the type's range and in [0, 2^bits - 1]
// where bits are given (up to 2^(bits+1) - 1 for the positions of a lifted
// level before the last, A.3's bounds), padding 0, and a vertex a multiple of 4 bytes.
void checkIntegers(const QuantizedData& q, uint32_t vertexCount, bool liftedPositions = false) {
  ASSERT_NE(q.data, nullptr);
  ASSERT_GE(q.stride, q.components);
  EXPECT_EQ(q.vertexBytes(), q.stride * bytesOf(q.componentType));
  EXPECT_EQ(q.vertexBytes() % 4, 0u);
  const int64_t bitsMax = q.bits > 0 ? (int64_t(1) << (q.bits + (liftedPositions ? 1 : 0))) - 1 : typeMaximum(q.componentType);
  for (uint32_t v = 0; v < vertexCount; ++v) {
    for (uint32_t c = 0; c < q.components; ++c) {
      const int64_t x = q.value(v, c);
      ASSERT_GE(x, typeMinimum(q.componentType));
      ASSERT_LE(x, typeMaximum(q.componentType));
      const bool sign = q.encoding == QuantizedEncoding::Octahedral && c == 2;  // a tangent's w
      ASSERT_LE(x, sign ? 1 : bitsMax) << "vertex " << v << " component " << c;
      if (q.bits > 0) {
        ASSERT_GE(x, 0);
      }
    }
    for (uint32_t c = q.components; c < q.stride; ++c) ASSERT_EQ(q.value(v, c), 0) << "padding";
  }
}

// What the integer q would dequantize to on component c.
float linearAt(const QuantizedData& q, int64_t value, uint32_t c) { return static_cast<float>(value) * q.scale[c] + q.offset[c]; }

float linear(const QuantizedData& q, uint32_t v, uint32_t c) {
  return static_cast<float>(q.value(v, c)) * q.scale[c] + q.offset[c];
}

// The Quantized view `qv`, dequantized, against the Float32 view `fv`.
// `lifted`: a level of a lifted stream before the last.
void expectDequantizesToFloats(const MeshView& qv, const MeshView& fv, bool lifted) {
  ASSERT_EQ(qv.vertexCount, fv.vertexCount);
  ASSERT_EQ(qv.triangleCount, fv.triangleCount);
  EXPECT_EQ(qv.positions, nullptr);
  EXPECT_EQ(fv.quantizedPositions.data, nullptr);
  ASSERT_NE(fv.positions, nullptr);
  ASSERT_TRUE(std::equal(qv.indices, qv.indices + 3 * size_t(qv.triangleCount), fv.indices));
  const QuantizedData& p = qv.quantizedPositions;
  expectSameLayout(p, fv.quantizedPositions);
  EXPECT_EQ(p.components, 3u);
  EXPECT_EQ(p.componentType, p.bits <= 16 ? kComponentUnsignedShort : kComponentUnsignedInt);
  checkIntegers(p, qv.vertexCount, lifted);
  // A lifted level before the last may hold a position below the grid (A.3's
  // bounds): its unsigned integer is clamped to 0, and it is the only difference.
  const float low[3] = {linearAt(p, 0, 0), linearAt(p, 0, 1), linearAt(p, 0, 2)};
  for (uint32_t v = 0; v < qv.vertexCount; ++v)
    for (uint32_t k = 0; k < 3; ++k) {
      if (fv.positions[3 * v + k] < low[k]) ASSERT_EQ(p.value(v, k), 0) << "vertex " << v;
      else ASSERT_FLOAT_EQ(linear(p, v, k), fv.positions[3 * v + k]) << "vertex " << v;
    }

  ASSERT_EQ(qv.attributeCount, fv.attributeCount);
  for (size_t a = 0; a < qv.attributeCount; ++a) {
    const AttributeView& qa = qv.attributes[a];
    const AttributeView& fa = fv.attributes[a];
    SCOPED_TRACE(std::string(qa.name));
    ASSERT_EQ(qa.name, fa.name);
    EXPECT_EQ(qa.data, nullptr);
    EXPECT_EQ(fa.quantized.data, nullptr);
    expectSameLayout(qa.quantized, fa.quantized);
    const QuantizedData& q = qa.quantized;
    checkIntegers(q, qv.vertexCount);
    const uint32_t n = fa.components;
    const bool weights = qa.name.rfind("WEIGHTS_", 0) == 0;
    for (uint32_t v = 0; v < qv.vertexCount; ++v) {
      float value[4] = {0, 0, 0, 0};
      if (q.encoding == QuantizedEncoding::Octahedral) {
        ASSERT_EQ(q.components, n == 4 ? 3u : 2u);
        const int32_t coded[2] = {int32_t(q.value(v, 0)), int32_t(q.value(v, 1))};
        codec::decodeOctahedral(coded, q.bits, value);
        if (n == 4) value[3] = q.value(v, 2) ? 1.0f : -1.0f;
      } else {
        ASSERT_EQ(q.components, n);
        float sum = 0;
        for (uint32_t c = 0; c < n; ++c) sum += value[c] = linear(q, v, c);
        if (weights && sum > 0)  // the Float32 output renormalizes weights
          for (uint32_t c = 0; c < n; ++c) value[c] /= sum;
      }
      for (uint32_t c = 0; c < n; ++c) ASSERT_FLOAT_EQ(value[c], fa.data[size_t(v) * n + c]) << "vertex " << v << " component " << c;
    }
  }
}

// The bytes of every output buffer of a Quantized view, to see that a level leaves old vertices alone.
std::vector<std::vector<uint8_t>> quantizedBytes(const MeshView& v) {
  std::vector<std::vector<uint8_t>> out;
  auto add = [&](const QuantizedData& q) {
    const auto* p = static_cast<const uint8_t*>(q.data);
    out.emplace_back(p, p + size_t(v.vertexCount) * q.stride * bytesOf(q.componentType));
  };
  add(v.quantizedPositions);
  for (size_t a = 0; a < v.attributeCount; ++a) add(v.attributes[a].quantized);
  return out;
}

// Every primitive of the asset, decoded level by level in both formats.
// `lifted`: its streams lift (positions before the last level may leave the grid).
void checkAsset(const std::vector<uint8_t>& glb, bool lifted = false) {
  LoaderOptions quantized;
  quantized.outputFormat = OutputFormat::Quantized;
  Result<ProgressiveAsset> qAsset = ProgressiveAsset::fromBytes(glb.data(), glb.size(), quantized);
  Result<ProgressiveAsset> fAsset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(qAsset.isOk()) << qAsset.status().message();
  ASSERT_TRUE(fAsset.isOk()) << fAsset.status().message();
  ASSERT_FALSE(qAsset->primitives().empty());
  for (size_t p = 0; p < qAsset->primitives().size(); ++p) {
    SCOPED_TRACE("primitive " + std::to_string(p));
    Result<ProgressiveMesh> q = qAsset->createMesh(p), f = fAsset->createMesh(p);
    ASSERT_TRUE(q.isOk() && f.isOk());
    std::vector<std::vector<uint8_t>> before;
    for (uint32_t k = 0; k < q->levelCount(); ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      Status qs = q->decodeNext(qAsset->levelBytes(p, k)), fs = f->decodeNext(fAsset->levelBytes(p, k));
      ASSERT_TRUE(qs.isOk()) << qs.message();
      ASSERT_TRUE(fs.isOk()) << fs.message();
      const MeshView qv = q->view();
      expectDequantizesToFloats(qv, f->view(), lifted && k + 1 < q->levelCount());
      const MeshDelta qd = q->delta(), fd = f->delta();
      EXPECT_EQ(qd.appendedVertices.first, fd.appendedVertices.first);
      EXPECT_EQ(qd.appendedVertices.count, fd.appendedVertices.count);
      EXPECT_EQ(qd.appendedTriangles.first, fd.appendedTriangles.first);
      EXPECT_EQ(qd.appendedTriangles.count, fd.appendedTriangles.count);
      ASSERT_EQ(qd.rewrittenTriangleCount, fd.rewrittenTriangleCount);
      EXPECT_TRUE(std::equal(qd.rewrittenTriangles, qd.rewrittenTriangles + qd.rewrittenTriangleCount, fd.rewrittenTriangles));
      // Vertices below appendedVertices.first keep their bytes, but for the
      // positions of changedVertices (a lifted level), the same in both formats.
      const std::vector<std::vector<uint8_t>> now = quantizedBytes(qv);
      EXPECT_EQ(qd.appendedVertices.first + qd.appendedVertices.count, qv.vertexCount);
      ASSERT_EQ(qd.changedVertexCount, fd.changedVertexCount);
      EXPECT_TRUE(std::equal(qd.changedVertexList, qd.changedVertexList + qd.changedVertexCount, fd.changedVertexList));
      const std::set<uint32_t> moved(qd.changedVertexList, qd.changedVertexList + qd.changedVertexCount);
      const size_t positionBytes = qv.quantizedPositions.vertexBytes();
      for (size_t b = 0; b < before.size(); ++b) {
        ASSERT_GE(now[b].size(), before[b].size());
        for (size_t i = 0; i < before[b].size(); ++i) {
          if (b == 0 && moved.count(static_cast<uint32_t>(i / positionBytes))) continue;
          ASSERT_EQ(before[b][i], now[b][i]) << "buffer " << b << " changed below the appended range, at byte " << i;
        }
      }
      before = now;
    }
    // decodeTo in one go gives the same integers as level by level.
    Result<ProgressiveMesh> direct = qAsset->createMesh(p);
    ASSERT_TRUE(direct.isOk());
    ASSERT_TRUE(direct->decodeTo(direct->levelCount() - 1).isOk());
    EXPECT_EQ(quantizedBytes(direct->view()), before);
  }
}

std::vector<uint8_t> convertedGlb(const std::string& path) {
  Result<Scene> scene = readScene(path);
  if (!scene) return {};
  Result<ConvertResult> converted = convertScene(*scene);
  return converted ? converted->glb : std::vector<uint8_t>();
}

TEST(LoaderQuantized, AttributedTorusEveryAttributeKind) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
  checkAsset(test::makeTestAsset({{0, &s}}).glb());
}

TEST(LoaderQuantized, LiftedTorusEveryAttributeKind) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12), true);
  ASSERT_TRUE(s.lifted);
  checkAsset(test::makeTestAsset({{0, &s}}).glb(), true);
}

TEST(LoaderQuantized, WidePositionsComeAsUInt32) {
  const EncodedStream s = test::encodeTestMesh(test::makeSphere(12, 16), 18);
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  checkAsset(glb);
  LoaderOptions options;
  options.outputFormat = OutputFormat::Quantized;
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
  ASSERT_TRUE(asset.isOk());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk() && mesh->decodeTo(0).isOk());
  EXPECT_EQ(mesh->view().quantizedPositions.bits, 18);
  EXPECT_EQ(mesh->view().quantizedPositions.componentType, kComponentUnsignedInt);
  EXPECT_EQ(mesh->view().quantizedPositions.stride, 3u);
}

TEST(LoaderQuantized, ConvertedFox) {
  const std::vector<uint8_t> glb = convertedGlb(test::samplePath("Fox.glb"));
  ASSERT_FALSE(glb.empty());
  checkAsset(glb);
}

TEST(LoaderQuantized, ConvertedBoxTextured) {
  const std::vector<uint8_t> glb = convertedGlb(test::samplePath("BoxTextured.glb"));
  ASSERT_FALSE(glb.empty());
  checkAsset(glb);
}

TEST(LoaderQuantized, ConvertedDuck) {
  const std::string path = test::sharedModel("Duck.glb");
  if (path.empty()) GTEST_SKIP() << "Duck.glb is not in the shared models";
  const std::vector<uint8_t> glb = convertedGlb(path);
  ASSERT_FALSE(glb.empty());
  checkAsset(glb);
}

// The quantized output is smaller than the floats it stands for.
TEST(LoaderQuantized, TakesLessMemoryThanFloats) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(48, 24));
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  size_t bytes[2] = {0, 0};
  for (int format = 0; format < 2; ++format) {
    LoaderOptions options;
    options.outputFormat = format ? OutputFormat::Quantized : OutputFormat::Float32;
    Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size(), options);
    ASSERT_TRUE(asset.isOk());
    Result<ProgressiveMesh> mesh = asset->createMesh(0);
    ASSERT_TRUE(mesh.isOk() && mesh->decodeTo(mesh->levelCount() - 1).isOk());
    bytes[format] = mesh->memoryBytes();
  }
  EXPECT_LT(bytes[1], bytes[0]);
}

}  // namespace
}  // namespace pwmesh
