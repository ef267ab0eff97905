// rewriteAsGlb and its parts on documents built here: extensions on
// bufferViews and accessors survive, buffers collapse into the BIN chunk with
// unreferenced bytes dropped, URI images are embedded, meshopt data is
// re-pointed, dropped bufferViews are remapped.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gltf_test_assets.h"
#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_passthrough.h"
#include "pwmesh/scene_reader.h"

namespace pwmesh {
namespace {

using test::Json;
using test::TestAsset;

constexpr int kUShort = 5123, kFloat = 5126;

Scene readOk(const std::string& path) {
  Result<Scene> scene = readGltf(path);
  EXPECT_TRUE(scene.isOk()) << scene.status().message();
  return scene ? std::move(scene).value() : Scene{};
}

Scene rewriteAndRead(const Scene& in, const std::string& name) {
  Result<std::vector<uint8_t>> glb = rewriteAsGlb(*in.gltf);
  EXPECT_TRUE(glb.isOk()) << glb.status().message();
  if (!glb) return Scene{};
  const std::string path = test::tempPath(name + ".glb");
  EXPECT_TRUE(writeFileBytes(path, *glb).isOk());
  return readOk(path);
}

// Two buffers (an external file with unreferenced bytes, and a data URI),
// extensions and extras on bufferViews and accessors, and three kinds of image.
TEST(GltfPassThrough, KeepsExtensionsDropsUnreferencedBytesEmbedsImages) {
  TestAsset asset;
  asset.addBytes(std::vector<uint8_t>(100, 0xCC));  // referenced by nothing
  const int pos = asset.addAccessorOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  const int idx = asset.addAccessorOf(std::vector<uint16_t>{0, 1, 2}, kUShort, "SCALAR", 1);
  asset.addBytes(std::vector<uint8_t>(50, 0xDD));  // referenced by nothing
  asset.doc["bufferViews"][0]["extensions"] = {{"EXT_made_up_view", {{"level", 3}}}};
  asset.doc["bufferViews"][0]["extras"] = {{"note", "kept"}};
  asset.doc["bufferViews"][1]["name"] = "indices";
  asset.doc["accessors"][pos]["extensions"] = {{"EXT_made_up_accessor", {{"scale", 0.5}}}};
  asset.doc["accessors"][pos]["min"] = {0, 0, 0};
  asset.doc["accessors"][pos]["max"] = {1, 1, 0};
  asset.doc["extensionsUsed"] = {"EXT_made_up_view", "EXT_made_up_accessor"};
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"extras", {{"id", 42}}}});
  asset.doc["nodes"] = {{{"mesh", 0}, {"name", "n"}}};
  asset.doc["scenes"] = {{{"nodes", {0}}}};
  asset.doc["scene"] = 0;

  // A second buffer, as a data URI, holding an image.
  const std::vector<uint8_t> viewPng = test::fakePng(1);
  test::writeBytes(test::tempPath("pass_file.png"), test::fakePng(2));
  const std::string path = test::tempPath("pass_two_buffers.gltf");
  Json doc = asset.documentWithBuffer({{"byteLength", asset.bin.size()}, {"uri", "pass_two_buffers.bin"}});
  doc["buffers"].push_back({{"byteLength", viewPng.size()},
                            {"uri", "data:application/octet-stream;base64," + test::base64(viewPng)}});
  doc["bufferViews"].push_back({{"buffer", 1}, {"byteLength", viewPng.size()}});
  doc["images"] = {{{"bufferView", 2}, {"mimeType", "image/png"}},
                   {{"uri", "pass_file.png"}, {"name", "file"}},
                   {{"uri", "data:image/png;base64," + test::base64(test::fakePng(3))}}};
  test::writeBytes(test::tempPath("pass_two_buffers.bin"), asset.bin);
  test::writeText(path, doc.dump());

  const Scene in = readOk(path);
  ASSERT_NE(in.gltf, nullptr);
  const Scene out = rewriteAndRead(in, "pass_two_buffers_out");
  ASSERT_NE(out.gltf, nullptr);
  const Json& d = out.gltf->document;

  EXPECT_EQ(d["bufferViews"][0]["extensions"], asset.doc["bufferViews"][0]["extensions"]);
  EXPECT_EQ(d["bufferViews"][0]["extras"]["note"], "kept");
  EXPECT_EQ(d["bufferViews"][1]["name"], "indices");
  EXPECT_EQ(d["accessors"][pos], doc["accessors"][pos]);
  EXPECT_EQ(d["meshes"], doc["meshes"]);
  EXPECT_EQ(d["extensionsUsed"], doc["extensionsUsed"]);
  EXPECT_EQ(d["nodes"], doc["nodes"]);

  // One buffer; the 150 unreferenced bytes are gone.
  ASSERT_EQ(d["buffers"].size(), 1u);
  EXPECT_FALSE(d["buffers"][0].contains("uri"));
  const size_t referenced = 36 + 6 + viewPng.size() + test::fakePng(2).size() + test::fakePng(3).size();
  EXPECT_GE(out.gltf->buffers[0].size(), referenced);
  EXPECT_LT(out.gltf->buffers[0].size(), referenced + 4 * 5);  // at most padding on top
  // Images: the view one stays in its view, the others are embedded with a mimeType.
  EXPECT_EQ(d["images"][0]["bufferView"], 2);
  EXPECT_EQ(d["images"][1]["name"], "file");
  EXPECT_EQ(d["images"][1]["mimeType"], "image/png");
  EXPECT_FALSE(d["images"][1].contains("uri"));
  EXPECT_FALSE(d["images"][2].contains("uri"));
  EXPECT_EQ(out.gltf->images[0].bytes, viewPng);
  EXPECT_EQ(out.gltf->images[1].bytes, test::fakePng(2));
  EXPECT_EQ(out.gltf->images[2].bytes, test::fakePng(3));
  ASSERT_EQ(out.primitives.size(), 1u);
  EXPECT_EQ(out.primitives[0].positions, in.primitives[0].positions);
  EXPECT_EQ(out.primitives[0].indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(GltfPassThrough, KeepsAccessorAlignmentOfOddlyPlacedViews) {
  TestAsset asset;
  // A view starting at byte 2 whose float accessor starts 2 bytes in: aligned in total.
  std::vector<uint8_t> bytes(2 + 2 + 12, 0);
  const float one = 1.0f;
  std::memcpy(bytes.data() + 4, &one, 4);
  asset.bin = bytes;
  const int view = asset.addView(2, 14);
  asset.addAccessor({{"bufferView", view}, {"byteOffset", 2}, {"componentType", kFloat}, {"count", 3}, {"type", "SCALAR"}});
  const Scene in = readOk(asset.writeGltfDataUri("odd_view"));
  ASSERT_NE(in.gltf, nullptr);
  const Scene out = rewriteAndRead(in, "odd_view_out");
  ASSERT_NE(out.gltf, nullptr);
  const uint64_t start = out.gltf->document["bufferViews"][0]["byteOffset"].get<uint64_t>() + 2;
  EXPECT_EQ(start % 4, 0u);
  Result<AccessorValues> values = decodeAccessor(*out.gltf, 0);
  ASSERT_TRUE(values.isOk()) << values.status().message();
  EXPECT_EQ(values->values, (std::vector<double>{1, 0, 0}));
}

TEST(GltfPassThrough, OptionalMeshoptDataIsCopiedAndRepointed) {
  TestAsset asset;
  const int pos = asset.addAccessorOf(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, kFloat, "VEC3", 3);
  // Pretend-compressed bytes for view 0 live elsewhere in the buffer.
  const std::vector<uint8_t> compressed = {0xA0, 1, 2, 3, 4, 5, 6};
  const size_t at = asset.addBytes(compressed);
  asset.doc["bufferViews"][0]["extensions"] = {
      {"EXT_meshopt_compression",
       {{"buffer", 0}, {"byteOffset", at}, {"byteLength", compressed.size()}, {"byteStride", 12}, {"count", 3},
        {"mode", "ATTRIBUTES"}}}};
  asset.doc["extensionsUsed"] = {"EXT_meshopt_compression"};
  asset.addPrimitive({{"attributes", {{"POSITION", pos}}}});
  const Scene in = readOk(asset.writeGlb("meshopt_optional"));
  ASSERT_NE(in.gltf, nullptr);
  bool warned = false;
  for (const auto& w : in.warnings) warned |= w.find("EXT_meshopt_compression is optional") != std::string::npos;
  EXPECT_TRUE(warned);
  const Scene out = rewriteAndRead(in, "meshopt_optional_out");
  ASSERT_NE(out.gltf, nullptr);
  const Json& ext = out.gltf->document["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
  EXPECT_EQ(ext["buffer"], 0);
  EXPECT_EQ(ext["count"], 3);
  const size_t offset = ext["byteOffset"].get<size_t>();
  ASSERT_LE(offset + compressed.size(), out.gltf->buffers[0].size());
  EXPECT_EQ(std::vector<uint8_t>(out.gltf->buffers[0].begin() + static_cast<std::ptrdiff_t>(offset),
                                 out.gltf->buffers[0].begin() + static_cast<std::ptrdiff_t>(offset + compressed.size())),
            compressed);
}

TEST(GltfPassThrough, DroppedBufferViewsAreRemapped) {
  TestAsset asset;
  asset.addAccessorOf(std::vector<float>{1, 2}, kFloat, "SCALAR", 1);  // view 0
  asset.addAccessorOf(std::vector<float>{3, 4}, kFloat, "SCALAR", 1);  // view 1
  asset.addAccessorOf(std::vector<float>{5, 6}, kFloat, "SCALAR", 1);  // view 2
  const Scene in = readOk(asset.writeGltfDataUri("remap"));
  ASSERT_NE(in.gltf, nullptr);

  GlbBuilder builder(documentWithoutBinary(*in.gltf));
  Result<std::vector<int>> remap = copyBufferViews(*in.gltf, builder, {true, false, true});
  ASSERT_TRUE(remap.isOk()) << remap.status().message();
  EXPECT_EQ(*remap, (std::vector<int>{0, -1, 1}));
  EXPECT_EQ(builder.document()["bufferViews"].size(), 2u);
  // Accessor 1 still points at the dropped view: that is an error...
  Status status = remapBufferViewReferences(builder.document(), *remap);
  ASSERT_FALSE(status.isOk());
  EXPECT_NE(status.message().find("accessor 1 refers to bufferView 1, which was dropped"), std::string::npos)
      << status.message();
  // ...until the caller re-points it (here: at no view, i.e. zeros).
  GlbBuilder again(documentWithoutBinary(*in.gltf));
  again.document()["accessors"][1].erase("bufferView");
  remap = copyBufferViews(*in.gltf, again, {true, false, true});
  ASSERT_TRUE(remap.isOk());
  ASSERT_TRUE(remapBufferViewReferences(again.document(), *remap).isOk());
  EXPECT_EQ(again.document()["accessors"][2]["bufferView"], 1);
  Result<std::vector<uint8_t>> glb = again.finish();
  ASSERT_TRUE(glb.isOk());
  const std::string path = test::tempPath("remap_out.glb");
  ASSERT_TRUE(writeFileBytes(path, *glb).isOk());
  const Scene out = readOk(path);
  ASSERT_NE(out.gltf, nullptr);
  EXPECT_EQ(decodeAccessor(*out.gltf, 0)->values, (std::vector<double>{1, 2}));
  EXPECT_EQ(decodeAccessor(*out.gltf, 1)->values, (std::vector<double>{0, 0}));
  EXPECT_EQ(decodeAccessor(*out.gltf, 2)->values, (std::vector<double>{5, 6}));
  EXPECT_EQ(out.gltf->buffers[0].size(), 16u);  // view 1's bytes are gone
}

TEST(GltfPassThrough, ImageWithoutKnownFormatCannotBeEmbedded) {
  TestAsset asset;
  asset.addAccessorOf(std::vector<float>{1}, kFloat, "SCALAR", 1);
  test::writeBytes(test::tempPath("mystery.bin_image"), {1, 2, 3, 4});
  asset.doc["images"] = {{{"uri", "mystery.bin_image"}}};
  const Scene in = readOk(asset.writeGltfDataUri("mystery_image"));
  ASSERT_NE(in.gltf, nullptr);
  Result<std::vector<uint8_t>> glb = rewriteAsGlb(*in.gltf);
  ASSERT_FALSE(glb.isOk());
  EXPECT_EQ(glb.status().code(), StatusCode::Unsupported);
  EXPECT_NE(glb.status().message().find("image 0"), std::string::npos);
}

}  // namespace
}  // namespace pwmesh
