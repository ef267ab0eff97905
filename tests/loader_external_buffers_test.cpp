// ProgressiveAsset with levels in external buffers (pwmesh convert --split-levels):
// files are read relative to the document, only as far as their byteLength,
// and URIs that are absolute or climb out of the directory are refused.
#include <gtest/gtest.h>

#include <filesystem>

#include "loader_test_assets.h"
#include "pwmesh/loader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;

struct SplitAsset {
  EncodedStream sphere = test::encodeTestMesh(test::makeSphere(10, 12));
  std::string dir;
  test::TestAsset asset;
  explicit SplitAsset(const std::string& name) : dir(test::tempPath("loader_external_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    asset = test::makeTestAsset({{0, &sphere}}, test::AssetLayout::GltfSplitLevels, "split");
  }
  std::string write() { return test::writeTestAsset(asset, test::AssetLayout::GltfSplitLevels, dir, "split"); }
  nlohmann::json& buffer(size_t level) { return asset.json["buffers"][level + 1]; }  // buffer 0 holds the filler
};

TEST(LoaderExternalBuffers, ResolvesRelativeAndPercentEncodedUris) {
  SplitAsset a("good");
  // A file name with a space, written percent-encoded, in a subdirectory.
  fs::create_directories(a.dir + "/levels");
  a.asset.fileNames[0] = "levels/level 0.bin";
  a.buffer(0)["uri"] = "levels/level%200.bin";
  const std::string path = a.write();
  ASSERT_FALSE(path.empty());
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(path);
  ASSERT_TRUE(asset) << asset.status().message();
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh) << mesh.status().message();
  const uint32_t last = mesh->levelCount() - 1;
  ASSERT_TRUE(mesh->decodeTo(last).isOk());
  EXPECT_EQ(mesh->view().triangleCount, a.sphere.levels.back().triangles);
  EXPECT_EQ(mesh->level(0).uri, "levels/level%200.bin");
}

TEST(LoaderExternalBuffers, ReadsNoMoreThanTheDeclaredLength) {
  SplitAsset a("long");
  a.asset.files[0].resize(a.asset.files[0].size() + 1000000, 0x5A);  // a file far longer than its buffer
  const std::string path = a.write();
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(path);
  ASSERT_TRUE(asset) << asset.status().message();
  const ByteSpan level0 = asset->levelBytes(0, 0);
  ASSERT_NE(level0.data, nullptr);
  EXPECT_EQ(level0.size, a.buffer(0)["byteLength"].get<size_t>());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh);
  EXPECT_TRUE(mesh->decodeTo(mesh->levelCount() - 1).isOk());
}

TEST(LoaderExternalBuffers, MissingLevelFileStopsDecodingThere) {
  SplitAsset a("missing");
  const std::string path = a.write();
  ASSERT_GE(a.asset.fileNames.size(), 2u);
  fs::remove(a.dir + "/" + a.asset.fileNames[1]);
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(path);
  ASSERT_TRUE(asset) << asset.status().message();
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh);
  const Status st = mesh->decodeTo(mesh->levelCount() - 1);
  EXPECT_EQ(st.code(), StatusCode::Truncated) << st.message();
  EXPECT_EQ(mesh->decodedLevels(), 1u);
}

TEST(LoaderExternalBuffers, RefusesUrisOutsideTheDirectory) {
  // A file the bad URIs could reach if they were followed.
  const std::string outside = test::tempPath("loader_external_outside.bin");
  {
    SplitAsset a("outside_source");
    ASSERT_TRUE(test::writeBytes(outside, a.asset.files[0]));
  }
  for (const std::string uri : {"../loader_external_outside.bin", "levels/../../loader_external_outside.bin",
                                "%2E%2E/loader_external_outside.bin", "..", "/etc/hostname", "file:///etc/hostname",
                                "http://example.com/level.bin", "C:%5Cwindows%5Clevel.bin", "..%5Clevel.bin", ""}) {
    SCOPED_TRACE(uri);
    SplitAsset a("bad");
    a.buffer(0)["uri"] = uri;
    const std::string path = a.write();
    Result<ProgressiveAsset> opened = ProgressiveAsset::openFile(path);
    ASSERT_FALSE(opened);
    EXPECT_EQ(opened.status().code(), StatusCode::ParseError);
    EXPECT_NE(opened.status().message().find("not a relative path"), std::string::npos) << opened.status().message();
    // Also when the caller fetches the levels itself: LevelInfo::uri is never a bad one.
    const std::string text = a.asset.json.dump();
    Result<ProgressiveAsset> fromBytes = ProgressiveAsset::fromBytes(reinterpret_cast<const uint8_t*>(text.data()), text.size());
    EXPECT_FALSE(fromBytes);
  }
}

}  // namespace
}  // namespace pwmesh
