// GlbBuilder: container layout and padding, alignment of bufferViews and
// accessors, determinism; and the Khronos validator on a GLB it builds (plus
// a broken one, to show the validator check can fail).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "node_tools.h"
#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/glb_writer.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using Json = nlohmann::json;

uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

std::vector<uint8_t> floatBytes(const std::vector<float>& values) {
  std::vector<uint8_t> out(values.size() * 4);
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

// A one-triangle GLB; `mode` goes into the primitive as given.
Result<std::vector<uint8_t>> triangleGlb(int mode) {
  GlbBuilder builder(Json{{"asset", {{"version", "2.0"}, {"generator", "pwmesh test"}}}});
  const int positions = builder.addBufferView(floatBytes({0, 0, 0, 1, 0, 0, 0, 1, 0}), 0, kTargetArrayBuffer);
  const std::vector<uint8_t> indexBytes = {0, 0, 1, 0, 2, 0};
  const int indices = builder.addBufferView(indexBytes, 0, kTargetElementArrayBuffer);
  AccessorSpec pos;
  pos.bufferView = positions;
  pos.count = 3;
  pos.type = "VEC3";
  pos.min = {0, 0, 0};
  pos.max = {1, 1, 0};
  Result<int> posIndex = builder.addAccessor(pos);
  if (!posIndex) return posIndex.status();
  AccessorSpec idx;
  idx.bufferView = indices;
  idx.componentType = ComponentType::UInt16;
  idx.count = 3;
  Result<int> idxIndex = builder.addAccessor(idx);
  if (!idxIndex) return idxIndex.status();
  const Json primitive = {{"attributes", {{"POSITION", *posIndex}}}, {"indices", *idxIndex}, {"mode", mode}};
  builder.document()["meshes"] = Json::array({Json{{"primitives", Json::array({primitive})}}});
  builder.document()["nodes"] = {{{"mesh", 0}}};
  builder.document()["scenes"] = {{{"nodes", {0}}}};
  builder.document()["scene"] = 0;
  return builder.finish();
}

TEST(GlbBuilder, HeaderChunksAndPadding) {
  GlbBuilder builder(Json{{"asset", {{"version", "2.0"}}}, {"x", "abc"}});
  const std::vector<uint8_t> three = {1, 2, 3};
  EXPECT_EQ(builder.addBufferView(three), 0);
  EXPECT_EQ(builder.addBufferView(three, 0, 0, 4), 1);
  Result<std::vector<uint8_t>> glb = builder.finish();
  ASSERT_TRUE(glb.isOk()) << glb.status().message();
  const std::vector<uint8_t>& b = *glb;
  EXPECT_EQ(le32(b, 0), kGlbMagic);
  EXPECT_EQ(le32(b, 4), 2u);
  EXPECT_EQ(le32(b, 8), b.size());
  const uint32_t jsonLength = le32(b, 12);
  EXPECT_EQ(jsonLength % 4, 0u);
  EXPECT_EQ(le32(b, 16), kGlbChunkJson);
  const std::string json(b.begin() + 20, b.begin() + 20 + jsonLength);
  const size_t end = json.find_last_not_of(' ');
  EXPECT_EQ(json.substr(end + 1), std::string(json.size() - end - 1, ' '));  // padded with spaces
  const Json doc = Json::parse(json);
  EXPECT_EQ(doc["buffers"], Json::parse(R"([{"byteLength": 7}])"));  // 3 bytes, 1 of padding, 3 bytes
  EXPECT_EQ(doc["bufferViews"][1]["byteOffset"], 4);
  const size_t bin = 20 + jsonLength;
  EXPECT_EQ(le32(b, bin), 8u);  // padded to a multiple of 4
  EXPECT_EQ(le32(b, bin + 4), kGlbChunkBin);
  EXPECT_EQ(std::vector<uint8_t>(b.begin() + bin + 8, b.end()), (std::vector<uint8_t>{1, 2, 3, 0, 1, 2, 3, 0}));
  Result<GlbChunks> parsed = parseGlb(b.data(), b.size());
  ASSERT_TRUE(parsed.isOk()) << parsed.status().message();
  EXPECT_EQ(parsed->binSize, 8u);
}

TEST(GlbBuilder, NoBinaryMeansNoBinChunkAndNoBuffers) {
  GlbBuilder builder(Json{{"asset", {{"version", "2.0"}}}, {"buffers", {{{"byteLength", 4}, {"uri", "x.bin"}}}}});
  Result<std::vector<uint8_t>> glb = builder.finish();
  ASSERT_TRUE(glb.isOk());
  EXPECT_EQ(le32(*glb, 8), glb->size());
  EXPECT_EQ(glb->size(), 20 + le32(*glb, 12));
  EXPECT_FALSE(builder.document().contains("buffers"));
}

TEST(GlbBuilder, AppendBinaryHonoursAlignmentAndPhase) {
  GlbBuilder builder;
  const uint8_t byte = 9;
  EXPECT_EQ(builder.appendBinary(&byte, 1, 1), 0u);
  EXPECT_EQ(builder.appendBinary(&byte, 1, 8), 8u);
  EXPECT_EQ(builder.appendBinary(&byte, 1, 4, 2), 10u);
  EXPECT_EQ(builder.binary().size(), 11u);
  EXPECT_EQ(builder.binary()[1], 0);  // gaps are zeros
}

TEST(GlbBuilder, AccessorsAreCheckedAgainstTheirBufferView) {
  GlbBuilder builder;
  const int view = builder.addBufferView(std::vector<uint8_t>(24, 0), 12);
  AccessorSpec spec;
  spec.bufferView = view;
  spec.type = "VEC3";
  spec.count = 2;
  Result<int> first = builder.addAccessor(spec);
  ASSERT_TRUE(first.isOk()) << first.status().message();
  EXPECT_EQ(*first, 0);
  spec.count = 3;  // 3 elements at stride 12 need 36 bytes
  EXPECT_FALSE(builder.addAccessor(spec).isOk());
  spec.count = 1;
  spec.byteOffset = 2;  // floats must start on a multiple of 4
  Result<int> misaligned = builder.addAccessor(spec);
  ASSERT_FALSE(misaligned.isOk());
  EXPECT_NE(misaligned.status().message().find("aligned"), std::string::npos);
  spec.byteOffset = 0;
  spec.bufferView = 5;
  EXPECT_FALSE(builder.addAccessor(spec).isOk());
  spec.bufferView = -1;  // no bufferView: zeros, always fine
  Result<int> zeros = builder.addAccessor(spec);
  ASSERT_TRUE(zeros.isOk());
  EXPECT_EQ(*zeros, 1);
  EXPECT_FALSE(builder.document()["accessors"][1].contains("bufferView"));
}

TEST(GlbBuilder, OutputIsDeterministic) {
  Result<std::vector<uint8_t>> a = triangleGlb(4);
  Result<std::vector<uint8_t>> b = triangleGlb(4);
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_TRUE(*a == *b);
}

TEST(GlbBuilder, KhronosValidatorAcceptsItsOutputAndRejectsABrokenOne) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  Result<std::vector<uint8_t>> good = triangleGlb(4);
  ASSERT_TRUE(good.isOk());
  const std::string goodPath = test::tempPath("builder_triangle.glb");
  ASSERT_TRUE(writeFileBytes(goodPath, *good).isOk());
  const test::CommandResult ok = test::validateGltf(goodPath);
  EXPECT_EQ(ok.exitCode, 0) << ok.output;
  EXPECT_NE(ok.output.find(" 0 errors"), std::string::npos) << ok.output;

  Result<std::vector<uint8_t>> bad = triangleGlb(99);  // not a primitive mode
  ASSERT_TRUE(bad.isOk());
  const std::string badPath = test::tempPath("builder_bad_mode.glb");
  ASSERT_TRUE(writeFileBytes(badPath, *bad).isOk());
  const test::CommandResult fails = test::validateGltf(badPath);
  EXPECT_EQ(fails.exitCode, 1) << fails.output;
  EXPECT_NE(fails.output.find("VALUE_NOT_IN_RANGE"), std::string::npos) << fails.output;
}

}  // namespace
}  // namespace pwmesh
