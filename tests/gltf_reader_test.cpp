// readGltf and decodeAccessor on small documents built here: every component
// type, normalized values, strides, matrix padding, sparse accessors, strips
// and fans, data URIs, external files and GLB; and the errors for bad input.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "gltf_test_assets.h"
#include "pwmesh/draco_baseline.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using test::Json;
using test::TestAsset;

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;

Scene readOk(const std::string& path) {
  Result<Scene> scene = readGltf(path);
  EXPECT_TRUE(scene.isOk()) << scene.status().message();
  if (!scene) return Scene{};
  EXPECT_NE(scene->gltf, nullptr);
  return std::move(scene).value();
}

// Expects a failure whose message is one line naming the file and containing `what`.
void expectError(const std::string& path, const std::string& what, StatusCode code) {
  Result<Scene> scene = readGltf(path);
  ASSERT_FALSE(scene.isOk()) << "expected an error containing: " << what;
  const std::string& message = scene.status().message();
  EXPECT_EQ(scene.status().code(), code) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

std::vector<double> decoded(const Scene& scene, int accessor) {
  Result<AccessorValues> values = decodeAccessor(*scene.gltf, static_cast<size_t>(accessor));
  EXPECT_TRUE(values.isOk()) << values.status().message();
  return values ? values->values : std::vector<double>{};
}

// A triangle of three float positions.
int addTrianglePositions(TestAsset& asset) {
  return asset.addAccessorOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
}

TEST(GltfReader, DecodesEveryComponentType) {
  TestAsset asset;
  const int i8 = asset.addAccessorOf(std::vector<int8_t>{-128, -1, 0, 127}, kByte, "SCALAR", 1);
  const int u8 = asset.addAccessorOf(std::vector<uint8_t>{0, 1, 255, 7}, kUByte, "SCALAR", 1);
  const int i16 = asset.addAccessorOf(std::vector<int16_t>{-32768, 5, 32767, 0}, kShort, "SCALAR", 1);
  const int u16 = asset.addAccessorOf(std::vector<uint16_t>{65535, 2, 3, 4}, kUShort, "SCALAR", 1);
  const int u32 = asset.addAccessorOf(std::vector<uint32_t>{4000000000u, 1, 2, 16777217}, kUInt, "SCALAR", 1);
  const int f32 = asset.addAccessorOf(std::vector<float>{1.5f, -2.25f, 0.f, 1e30f}, kFloat, "VEC2", 2);
  const Scene scene = readOk(asset.writeGltfDataUri("component_types"));
  ASSERT_NE(scene.gltf, nullptr);
  EXPECT_EQ(decoded(scene, i8), (std::vector<double>{-128, -1, 0, 127}));
  EXPECT_EQ(decoded(scene, u8), (std::vector<double>{0, 1, 255, 7}));
  EXPECT_EQ(decoded(scene, i16), (std::vector<double>{-32768, 5, 32767, 0}));
  EXPECT_EQ(decoded(scene, u16), (std::vector<double>{65535, 2, 3, 4}));
  EXPECT_EQ(decoded(scene, u32), (std::vector<double>{4000000000.0, 1, 2, 16777217}));  // exact, beyond float
  EXPECT_EQ(decoded(scene, f32), (std::vector<double>{1.5, -2.25, 0, double(1e30f)}));
  Result<AccessorValues> vec2 = decodeAccessor(*scene.gltf, static_cast<size_t>(f32));
  ASSERT_TRUE(vec2.isOk());
  EXPECT_EQ(vec2->count, 2u);
  EXPECT_EQ(vec2->components, 2);
  EXPECT_EQ(vec2->at(1, 0), 0.0);
}

TEST(GltfReader, InterleavedStrideAndNormalizedColors) {
  TestAsset asset;
  // Per vertex: float3 position, 4 normalized bytes of colour, 4 bytes padding: stride 20.
  std::vector<uint8_t> vertices;
  const float positions[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}};
  const uint8_t colors[3][4] = {{255, 0, 51, 255}, {0, 255, 102, 128}, {1, 2, 3, 4}};
  for (int v = 0; v < 3; ++v) {
    test::appendRaw(vertices, std::vector<float>(positions[v], positions[v] + 3));
    vertices.insert(vertices.end(), colors[v], colors[v] + 4);
    vertices.insert(vertices.end(), {0xEE, 0xEE, 0xEE, 0xEE});
  }
  const int view = asset.addView(asset.addBytes(vertices), vertices.size(), 20);
  const int pos = asset.addAccessor({{"bufferView", view}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}});
  const int col = asset.addAccessor({{"bufferView", view}, {"byteOffset", 12}, {"componentType", kUByte},
                                     {"normalized", true}, {"count", 3}, {"type", "VEC4"}});
  asset.addPrimitive({{"attributes", {{"POSITION", pos}, {"COLOR_0", col}}}});
  const Scene scene = readOk(asset.writeGltfDataUri("interleaved"));
  ASSERT_EQ(scene.primitives.size(), 1u);
  const Primitive& p = scene.primitives[0];
  EXPECT_EQ(p.positions, (std::vector<float>{0, 0, 0, 2, 0, 0, 0, 3, 0}));
  EXPECT_FALSE(p.sourceIndexed);
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2}));
  const VertexAttribute* color = p.findAttribute("COLOR_0");
  ASSERT_NE(color, nullptr);
  EXPECT_TRUE(color->normalized);
  EXPECT_EQ(color->sourceType, ComponentType::UInt8);
  EXPECT_EQ(color->components, 4);
  ASSERT_EQ(color->values.size(), 12u);
  for (int v = 0; v < 3; ++v)
    for (int c = 0; c < 4; ++c) EXPECT_FLOAT_EQ(color->values[v * 4 + c], colors[v][c] / 255.0f);
  EXPECT_EQ(decoded(scene, col)[4], 0.0);  // raw values stay raw
  EXPECT_EQ(decoded(scene, col)[5], 255.0);
}

TEST(GltfReader, QuantizedPositionsAndSignedNormalizedClamp) {
  TestAsset asset;
  asset.requireExtension("KHR_mesh_quantization");
  // Positions as normalized shorts, each vertex padded to 8 bytes (0x7777 must be skipped).
  const int pos = asset.addAccessor(
      {{"bufferView", asset.addViewOf(std::vector<int16_t>{-32768, 0, 32767, 0x7777, 16384, 0, 0, 0x7777, 0, -16384, 0, 0x7777}, 8)},
       {"componentType", kShort}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}});
  // Normals as normalized bytes, each padded to 4 bytes (vertex attribute alignment).
  const int nrm = asset.addAccessor({{"bufferView", asset.addViewOf(std::vector<int8_t>{-128, -127, 127, 0, 64, 0, 0, 0, 0, 0, 0, 0}, 4)},
                                     {"componentType", kByte}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}});
  const int uv = asset.addAccessorOf(std::vector<uint16_t>{0, 1000, 65535, 7, 3, 4}, kUShort, "VEC2", 2);
  asset.addPrimitive({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}});
  const Scene scene = readOk(asset.writeGltfDataUri("quantized"));
  ASSERT_EQ(scene.primitives.size(), 1u);
  const Primitive& p = scene.primitives[0];
  ASSERT_EQ(p.positions.size(), 9u);
  EXPECT_FLOAT_EQ(p.positions[0], -1.0f);  // -32768 / 32767 clamps to -1
  EXPECT_FLOAT_EQ(p.positions[2], 1.0f);
  EXPECT_FLOAT_EQ(p.positions[3], 16384.0f / 32767.0f);
  EXPECT_FLOAT_EQ(p.positions[7], -16384.0f / 32767.0f);
  const VertexAttribute* normal = p.findAttribute("NORMAL");
  ASSERT_NE(normal, nullptr);
  EXPECT_FLOAT_EQ(normal->values[0], -1.0f);
  EXPECT_FLOAT_EQ(normal->values[1], -1.0f);
  EXPECT_FLOAT_EQ(normal->values[2], 1.0f);
  EXPECT_FLOAT_EQ(normal->values[3], 64.0f / 127.0f);  // second vertex starts at byte 4
  const VertexAttribute* texcoord = p.findAttribute("TEXCOORD_0");
  ASSERT_NE(texcoord, nullptr);
  EXPECT_FALSE(texcoord->normalized);
  EXPECT_EQ(texcoord->values, (std::vector<float>{0, 1000, 65535, 7, 3, 4}));
}

TEST(GltfReader, SparseAccessorsWithAndWithoutBufferView) {
  TestAsset asset;
  const int indices16 = asset.addViewOf(std::vector<uint16_t>{1, 4});
  const int values = asset.addViewOf(std::vector<float>{10, 40});
  const int base = asset.addViewOf(std::vector<float>{0, 1, 2, 3, 4, 5});
  const int withView = asset.addAccessor(
      {{"bufferView", base}, {"componentType", kFloat}, {"count", 6}, {"type", "SCALAR"},
       {"sparse", {{"count", 2}, {"indices", {{"bufferView", indices16}, {"componentType", kUShort}}},
                   {"values", {{"bufferView", values}}}}}});
  const int indices8 = asset.addViewOf(std::vector<uint8_t>{0, 3});
  const int values2 = asset.addViewOf(std::vector<float>{1, 2, 3, 4, 99});
  const int zeros = asset.addAccessor(
      {{"componentType", kFloat}, {"count", 5}, {"type", "VEC2"},
       {"sparse", {{"count", 2}, {"indices", {{"bufferView", indices8}, {"componentType", kUByte}}},
                   {"values", {{"bufferView", values2}}}}}});
  const int plainZeros = asset.addAccessor({{"componentType", kUShort}, {"count", 3}, {"type", "SCALAR"}});
  const Scene scene = readOk(asset.writeGltfDataUri("sparse"));
  ASSERT_NE(scene.gltf, nullptr);
  EXPECT_EQ(decoded(scene, withView), (std::vector<double>{0, 10, 2, 3, 40, 5}));
  EXPECT_EQ(decoded(scene, zeros), (std::vector<double>{1, 2, 0, 0, 0, 0, 3, 4, 0, 0}));
  EXPECT_EQ(decoded(scene, plainZeros), (std::vector<double>{0, 0, 0}));
}

TEST(GltfReader, MatrixColumnsArePaddedToFourBytes) {
  TestAsset asset;
  // MAT2 of bytes: each 2-byte column padded to 4, so 8 bytes per element.
  const int mat2 = asset.addAccessor({{"bufferView", asset.addViewOf(std::vector<uint8_t>{1, 2, 0, 0, 3, 4, 0, 0,
                                                                                          5, 6, 0, 0, 7, 8, 0, 0})},
                                      {"componentType", kUByte}, {"count", 2}, {"type", "MAT2"}});
  // MAT3 of shorts: each 6-byte column padded to 8, 24 bytes per element.
  const int mat3 = asset.addAccessor({{"bufferView", asset.addViewOf(std::vector<int16_t>{1, 2, 3, -1, 4, 5, 6, -1, 7, 8, 9, -1})},
                                      {"componentType", kShort}, {"count", 1}, {"type", "MAT3"}});
  const Scene scene = readOk(asset.writeGltfDataUri("matrices"));
  ASSERT_NE(scene.gltf, nullptr);
  EXPECT_EQ(decoded(scene, mat2), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(decoded(scene, mat3), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

// z of the normal of triangle t: positive when counter-clockwise seen from +z.
float windingZ(const Primitive& p, size_t t) {
  const float* a = &p.positions[3 * p.indices[3 * t]];
  const float* b = &p.positions[3 * p.indices[3 * t + 1]];
  const float* c = &p.positions[3 * p.indices[3 * t + 2]];
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

TEST(GltfReader, StripsAndFansBecomeListsWithTheirWinding) {
  TestAsset asset;
  // A strip zig-zagging up a column, every triangle counter-clockwise from +z.
  const int stripPos = asset.addAccessorOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0},
                                           kFloat, "VEC3", 3);
  const int stripIdx = asset.addAccessorOf(std::vector<uint16_t>{0, 1, 2, 3, 4, 5}, kUShort, "SCALAR", 1);
  // The same strip with a repeated index: its two degenerate triangles go.
  const int stitched = asset.addAccessorOf(std::vector<uint8_t>{0, 1, 2, 2, 3, 4}, kUByte, "SCALAR", 1);
  // A fan around the origin.
  const int fanPos = asset.addAccessorOf(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0},
                                         kFloat, "VEC3", 3);
  asset.addPrimitive({{"attributes", {{"POSITION", stripPos}}}, {"indices", stripIdx}, {"mode", 5}});
  asset.addPrimitive({{"attributes", {{"POSITION", stripPos}}}, {"mode", 5}});  // non-indexed strip
  asset.addPrimitive({{"attributes", {{"POSITION", stripPos}}}, {"indices", stitched}, {"mode", 5}});
  asset.addPrimitive({{"attributes", {{"POSITION", fanPos}}}, {"mode", 6}}, 1);  // a second mesh
  const Scene scene = readOk(asset.writeGltfDataUri("strips_fans"));
  ASSERT_EQ(scene.primitives.size(), 4u);
  const std::vector<uint32_t> strip = {0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4};
  EXPECT_EQ(scene.primitives[0].indices, strip);
  EXPECT_TRUE(scene.primitives[0].sourceIndexed);
  EXPECT_EQ(scene.primitives[0].sourceMode, 5);
  EXPECT_EQ(scene.primitives[1].indices, strip);
  EXPECT_FALSE(scene.primitives[1].sourceIndexed);
  EXPECT_EQ(scene.primitives[2].indices, (std::vector<uint32_t>{0, 1, 2, 2, 4, 3}));
  const Primitive& fan = scene.primitives[3];
  EXPECT_EQ(fan.mesh, 1);
  EXPECT_EQ(fan.primitive, 0);
  EXPECT_EQ(fan.sourceMode, 6);
  EXPECT_EQ(fan.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
  // (The stitched strip is left out: its repeated index flips the parity of what follows.)
  for (const Primitive* p : {&scene.primitives[0], &scene.primitives[1], &fan})
    for (size_t t = 0; t < p->triangleCount(); ++t) EXPECT_GT(windingZ(*p, t), 0.0f) << "triangle " << t;
}

TEST(GltfReader, PointsLinesAndMorphTargetsArePassedThroughAndNamed) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  const int delta = addTrianglePositions(asset);
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}});
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"mode", 0}});
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"mode", 1}});
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"targets", {{{"POSITION", delta}}}}});
  asset.addPrimitive({{"attributes", {{"NORMAL", pos}}}});
  const Scene scene = readOk(asset.writeGltfDataUri("passthrough"));
  ASSERT_NE(scene.gltf, nullptr);
  ASSERT_EQ(scene.primitives.size(), 1u);
  EXPECT_EQ(scene.primitives[0].primitive, 0);
  const auto& passed = scene.gltf->passedThrough;
  ASSERT_EQ(passed.size(), 4u);
  EXPECT_EQ(passed[0].primitive, 1);
  EXPECT_NE(passed[0].reason.find("POINTS"), std::string::npos) << passed[0].reason;
  EXPECT_NE(passed[1].reason.find("LINES"), std::string::npos) << passed[1].reason;
  EXPECT_NE(passed[2].reason.find("morph targets"), std::string::npos) << passed[2].reason;
  EXPECT_NE(passed[3].reason.find("POSITION"), std::string::npos) << passed[3].reason;
  int passWarnings = 0;
  for (const auto& w : scene.warnings) passWarnings += w.find("passed through") != std::string::npos;
  EXPECT_EQ(passWarnings, 4);
}

TEST(GltfReader, DataUriImagesKeepTheirEncodedBytes) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}});
  asset.doc["images"] = {{{"uri", "data:image/png;base64," + test::base64(test::fakePng(7))}}};
  const Scene scene = readOk(asset.writeGltfDataUri("data_uri_image"));
  ASSERT_NE(scene.gltf, nullptr);
  ASSERT_EQ(scene.gltf->images.size(), 1u);
  EXPECT_EQ(scene.gltf->images[0].bytes, test::fakePng(7));
  EXPECT_EQ(scene.gltf->images[0].mimeType, "image/png");
  ASSERT_EQ(scene.gltf->buffers.size(), 1u);
  EXPECT_EQ(scene.gltf->buffers[0], asset.bin);
  EXPECT_FALSE(scene.gltf->binary);
  EXPECT_EQ(scene.format, "gltf");
}

TEST(GltfReader, ExternalBufferAndPercentEncodedImageFile) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}});
  test::writeBytes(test::tempPath("ext image.png"), test::fakePng(9));
  asset.doc["images"] = {{{"uri", "ext%20image.png"}}};
  const std::string path = asset.writeGltfExternal("external");
  const Scene scene = readOk(path);
  ASSERT_NE(scene.gltf, nullptr);
  EXPECT_EQ(scene.gltf->buffers[0], asset.bin);
  ASSERT_EQ(scene.gltf->images.size(), 1u);
  EXPECT_EQ(scene.gltf->images[0].bytes, test::fakePng(9));
  EXPECT_EQ(scene.gltf->images[0].mimeType, "image/png");  // sniffed from the bytes
  // The document is the source JSON itself.
  EXPECT_EQ(scene.gltf->document, asset.documentWithBuffer({{"byteLength", asset.bin.size()}, {"uri", "external.bin"}}));
  ASSERT_EQ(scene.primitives.size(), 1u);
  EXPECT_EQ(scene.primitives[0].positions, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
}

TEST(GltfReader, GlbWithBinChunkAndBufferViewImage) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  const int idx = asset.addAccessorOf(std::vector<uint32_t>{2, 1, 0}, kUInt, "SCALAR", 1);
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 4}});
  const std::vector<uint8_t> png = test::fakePng(3);
  asset.doc["images"] = {{{"bufferView", asset.addView(asset.addBytes(png), png.size())}, {"mimeType", "image/png"}}};
  asset.bin.push_back(0xAB);  // an odd-sized buffer: the BIN chunk is padded past byteLength
  const Scene scene = readOk(asset.writeGlb("glb_image"));
  ASSERT_NE(scene.gltf, nullptr);
  EXPECT_TRUE(scene.gltf->binary);
  EXPECT_EQ(scene.format, "glb");
  EXPECT_EQ(scene.gltf->buffers[0], asset.bin);  // exactly byteLength, without the padding
  EXPECT_EQ(scene.gltf->images[0].bytes, png);
  ASSERT_EQ(scene.primitives.size(), 1u);
  EXPECT_EQ(scene.primitives[0].indices, (std::vector<uint32_t>{2, 1, 0}));
}

TEST(GltfReader, MorphStressTestRecordsItsMorphTargetPrimitives) {
  const std::string path = test::sharedModel("MorphStressTest/MorphStressTest.gltf");
  if (path.empty()) GTEST_SKIP() << "shared models not present";
  const Scene scene = readOk(path);
  ASSERT_NE(scene.gltf, nullptr);
  size_t withTargets = 0;
  for (const auto& mesh : scene.gltf->document["meshes"])
    for (const auto& primitive : mesh["primitives"]) withTargets += primitive.contains("targets");
  EXPECT_GT(withTargets, 0u);
  EXPECT_EQ(scene.gltf->passedThrough.size(), withTargets);
  EXPECT_EQ(scene.gltf->images.size(), scene.gltf->document["images"].size());
  for (const auto& image : scene.gltf->images) EXPECT_EQ(image.mimeType, "image/png");
}

// ---- errors --------------------------------------------------------------------

TEST(GltfReaderErrors, IndexBeyondTheVertexCount) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  const int idx = asset.addAccessorOf(std::vector<uint16_t>{0, 1, 5}, kUShort, "SCALAR", 1);
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  expectError(asset.writeGltfDataUri("bad_index"), "index 5 at position 2 is out of range", StatusCode::ParseError);
}

TEST(GltfReaderErrors, BufferViewPastTheEndOfItsBuffer) {
  TestAsset asset;
  addTrianglePositions(asset);
  asset.doc["bufferViews"][0]["byteLength"] = asset.bin.size() + 4;
  expectError(asset.writeGltfDataUri("view_past_buffer"), "runs past the end of buffer 0", StatusCode::ParseError);
}

TEST(GltfReaderErrors, AccessorPastTheEndOfItsBufferView) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  asset.doc["accessors"][pos]["count"] = 4;
  expectError(asset.writeGltfDataUri("accessor_past_view"), "runs past the end of bufferView 0", StatusCode::ParseError);
}

TEST(GltfReaderErrors, SparseIndexOutOfRange) {
  TestAsset asset;
  const int indices = asset.addViewOf(std::vector<uint8_t>{9});
  const int values = asset.addViewOf(std::vector<float>{1});
  asset.addAccessor({{"componentType", kFloat}, {"count", 3}, {"type", "SCALAR"},
                     {"sparse", {{"count", 1}, {"indices", {{"bufferView", indices}, {"componentType", kUByte}}},
                                 {"values", {{"bufferView", values}}}}}});
  const int pos = asset.addAccessor({{"bufferView", indices}, {"componentType", kUByte}, {"count", 1}, {"type", "SCALAR"}});
  (void)pos;
  const Scene scene = readOk(asset.writeGltfDataUri("sparse_range"));  // no mesh uses it, so it reads
  ASSERT_NE(scene.gltf, nullptr);
  Result<AccessorValues> bad = decodeAccessor(*scene.gltf, 0);
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.status().message().find("sparse index 9 is out of range"), std::string::npos) << bad.status().message();
}

TEST(GltfReaderErrors, MissingBufferFile) {
  TestAsset asset;
  addTrianglePositions(asset);
  const std::string path = test::tempPath("missing_buffer.gltf");
  test::writeText(path, asset.documentWithBuffer({{"byteLength", asset.bin.size()}, {"uri", "no_such_file.bin"}}).dump());
  expectError(path, "no_such_file.bin", StatusCode::IoError);
}

TEST(GltfReaderErrors, MissingImageFile) {
  TestAsset asset;
  addTrianglePositions(asset);
  asset.doc["images"] = {{{"uri", "no_such_image.png"}}};
  expectError(asset.writeGltfDataUri("missing_image"), "no_such_image.png", StatusCode::IoError);
}

TEST(GltfReaderErrors, TruncatedGlb) {
  TestAsset asset;
  addTrianglePositions(asset);
  std::vector<uint8_t> bytes = asset.glbBytes();
  bytes.resize(bytes.size() - 10);
  const std::string path = test::tempPath("truncated.glb");
  test::writeBytes(path, bytes);
  expectError(path, "truncated", StatusCode::Truncated);
  test::writeBytes(path, std::vector<uint8_t>(bytes.begin(), bytes.begin() + 7));
  expectError(path, "header needs 12", StatusCode::Truncated);
}

TEST(GltfReaderErrors, BadGlbMagic) {
  TestAsset asset;
  addTrianglePositions(asset);
  std::vector<uint8_t> bytes = asset.glbBytes();
  bytes[3] = 'X';
  const std::string path = test::tempPath("bad_magic.glb");
  test::writeBytes(path, bytes);
  expectError(path, "bad magic", StatusCode::ParseError);
}

TEST(GltfReaderErrors, BufferLongerThanTheBinChunk) {
  TestAsset asset;
  addTrianglePositions(asset);
  const std::string path = test::tempPath("short_bin.glb");
  test::writeBytes(path, asset.glbBytes(asset.bin.size() + 100));
  expectError(path, "BIN chunk has only", StatusCode::Truncated);
}

TEST(GltfReaderErrors, RequiredExtensions) {
  struct Case {
    const char* extension;
    const char* message;
  };
  for (const Case& c : {Case{"EXT_meshopt_compression",
                             "EXT_meshopt_compression is not supported; decode it first (e.g. gltfpack -noq)"},
                        Case{"EXT_made_up_geometry", "required extension EXT_made_up_geometry is not supported"}}) {
    TestAsset asset;
    addTrianglePositions(asset);
    asset.requireExtension(c.extension);
    expectError(asset.writeGltfDataUri(std::string("required_") + c.extension), c.message, StatusCode::Unsupported);
  }
  // Extensions that leave the geometry alone, or that pwmesh decodes, may be required.
  TestAsset fine;
  fine.addPrimitive({{"attributes", {{"POSITION", addTrianglePositions(fine)}}}});
  fine.requireExtension("KHR_texture_transform");
  fine.requireExtension("KHR_materials_emissive_strength");
  fine.requireExtension("KHR_draco_mesh_compression");  // decoded (tests/draco_input_test.cpp)
  EXPECT_EQ(readOk(fine.writeGltfDataUri("required_fine")).primitives.size(), 1u);
}

TEST(GltfReaderErrors, MalformedJson) {
  const std::string path = test::tempPath("malformed.gltf");
  test::writeText(path, "{\"asset\": {\"version\": \"2.0\"}, \"accessors\": [");
  expectError(path, "invalid JSON", StatusCode::ParseError);
  test::writeText(path, R"({"asset": {"version": "2.0"}, "accessors": [{"componentType": 5126, "count": "three", "type": "SCALAR"}]})");
  expectError(path, "accessor 0: 'count' must be a non-negative integer", StatusCode::ParseError);
  test::writeText(path, R"({"asset": {"version": "1.0"}})");
  expectError(path, "glTF version 1.0 is not supported", StatusCode::UnsupportedVersion);
  test::writeText(path, R"({"asset": {"version": "2.0"}, "accessors": [{"componentType": 5124, "count": 1, "type": "SCALAR"}]})");
  expectError(path, "componentType 5124", StatusCode::ParseError);
}

TEST(GltfReaderErrors, HugeZeroFilledAccessorIsRefusedBeforeAllocating) {
  const std::string path = test::tempPath("huge_zeros.gltf");
  test::writeText(path, R"({"asset": {"version": "2.0"}, "accessors": [{"componentType": 5126, "count": 4000000000, "type": "MAT4"}]})");
  expectError(path, "accessor 0 has no bufferView", StatusCode::LimitExceeded);
  expectError(path, "4000000000 MAT4 elements are 64000000000 values: more than the 16777216", StatusCode::LimitExceeded);
}

TEST(GltfReaderErrors, MissingFile) {
  expectError(test::tempPath("does_not_exist.glb"), "file not found", StatusCode::IoError);
}

// Every prefix of a small GLB, and deterministic corruptions of its JSON
// digits and bytes: each read either succeeds or returns an error (under
// ASan/UBSan: without touching memory it should not), and whatever reads
// also decodes and rewrites.
TEST(GltfReaderErrors, TruncatedAndCorruptedGlbsNeverCrash) {
  TestAsset asset;
  const int pos = addTrianglePositions(asset);
  const int idx = asset.addAccessorOf(std::vector<uint16_t>{0, 1, 2}, kUShort, "SCALAR", 1);
  const int indices = asset.addViewOf(std::vector<uint8_t>{1});
  const int values = asset.addViewOf(std::vector<float>{7, 8, 9});
  asset.addAccessor({{"bufferView", 0}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"},
                     {"sparse", {{"count", 1}, {"indices", {{"bufferView", indices}, {"componentType", kUByte}}},
                                 {"values", {{"bufferView", values}}}}}});
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 5}});
  const std::vector<uint8_t> good = asset.glbBytes();
  const std::string path = test::tempPath("corrupt.glb");
  auto readAndUse = [&path](const std::vector<uint8_t>& bytes) {
    test::writeBytes(path, bytes);
    Result<Scene> scene = readGltf(path);
    if (!scene) {
      EXPECT_EQ(scene.status().message().find('\n'), std::string::npos) << scene.status().message();
      return false;
    }
    for (size_t i = 0; i < scene->gltf->document.value("accessors", Json::array()).size(); ++i)
      (void)decodeAccessor(*scene->gltf, i);
    return true;
  };
  for (size_t n = 0; n < good.size(); ++n)
    EXPECT_FALSE(readAndUse(std::vector<uint8_t>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)))) << n;
  EXPECT_TRUE(readAndUse(good));

  uint32_t state = 12345;  // a fixed LCG: the same corruptions every run
  auto next = [&state]() { return state = state * 1664525u + 1013904223u; };
  const size_t jsonEnd = 20 + (good[12] | good[13] << 8);
  int readable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bytes = good;
    const size_t at = 20 + next() % (jsonEnd - 20);
    bytes[at] = std::isdigit(bytes[at]) ? static_cast<uint8_t>('0' + next() % 10) : static_cast<uint8_t>(next() >> 24);
    readable += readAndUse(bytes);
  }
  EXPECT_GT(readable, 0);  // some digit changes keep the file valid
}

// ---- tinygltf and libdraco in one binary ---------------------------------------

// Debian's libdraco exports its own copy of tinygltf's symbols. This test binary
// links both (through pwmesh_draco_baseline); TinyGLTF comes first on the link
// line, so every tinygltf symbol readGltf calls must bind to libtinygltf.
TEST(GltfReaderLinking, TinygltfSymbolsBindToLibtinygltfNotLibdraco) {
  EXPECT_FALSE(draco_baseline::version().empty());  // libdraco really is linked in
  void* draco = dlopen("libdraco.so.7", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(draco, nullptr) << "libdraco is not loaded in this test binary";
  const char* const kSymbols[] = {
      "_ZN8tinygltf8TinyGLTF19LoadASCIIFromStringEPNS_5ModelEPNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEES9_PKcjRKS8_j",
      "_ZN8tinygltf8TinyGLTF20LoadBinaryFromMemoryEPNS_5ModelEPNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEES9_PKhjRKS8_j",
      "_ZN8tinygltf8TinyGLTF14SetFsCallbacksENS_11FsCallbacksE",
      "_ZN8tinygltf8TinyGLTF14SetImageLoaderEPFbPNS_5ImageEiPNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEES9_iiPKhiPvESC_",
  };
  for (const char* symbol : kSymbols) {
    void* bound = dlsym(RTLD_DEFAULT, symbol);
    ASSERT_NE(bound, nullptr) << symbol;
    Dl_info info{};
    ASSERT_NE(dladdr(bound, &info), 0) << symbol;
    EXPECT_NE(std::string(info.dli_fname).find("libtinygltf"), std::string::npos)
        << symbol << " binds to " << info.dli_fname;
    // The clash is real: libdraco has a definition of its own.
    void* dracoCopy = dlsym(draco, symbol);
    EXPECT_NE(dracoCopy, nullptr) << symbol;
    EXPECT_NE(dracoCopy, bound) << symbol;
  }
  dlclose(draco);
  // And the reader works in this binary, external files (FS callbacks) included.
  TestAsset asset;
  asset.addPrimitive({{"attributes", {{"POSITION", addTrianglePositions(asset)}}}});
  const Scene scene = readOk(asset.writeGltfExternal("linking"));
  EXPECT_EQ(scene.primitives.size(), 1u);
  EXPECT_EQ(readOk(asset.writeGlb("linking")).primitives.size(), 1u);
}

}  // namespace
}  // namespace pwmesh
