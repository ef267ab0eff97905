// decodeTo(k) for every k against decodeNext level by level, and the
// stream_levels sample on a file cut short: it decodes up to the last complete
// level, then stops with a message.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "loader_test_assets.h"
#include "pwmesh/loader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;

// The view's buffers, copied.
struct Snapshot {
  uint32_t vertexCount = 0, triangleCount = 0;
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::vector<std::vector<float>> attributes;
};

Snapshot snapshotOf(const MeshView& v) {
  Snapshot s;
  s.vertexCount = v.vertexCount;
  s.triangleCount = v.triangleCount;
  s.positions.assign(v.positions, v.positions + 3 * size_t(v.vertexCount));
  s.indices.assign(v.indices, v.indices + 3 * size_t(v.triangleCount));
  for (size_t a = 0; a < v.attributeCount; ++a)
    s.attributes.emplace_back(v.attributes[a].data, v.attributes[a].data + size_t(v.vertexCount) * v.attributes[a].components);
  return s;
}

void expectSame(const Snapshot& a, const Snapshot& b) {
  ASSERT_EQ(a.vertexCount, b.vertexCount);
  ASSERT_EQ(a.triangleCount, b.triangleCount);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.attributes, b.attributes);
}

TEST(LoaderLevels, DecodeToEachLevelEqualsDecodingItsLevelsOneByOne) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  Result<ProgressiveMesh> stepwise = asset->createMesh(0);
  ASSERT_TRUE(stepwise.isOk());
  const uint32_t n = stepwise->levelCount();
  ASSERT_GE(n, 4u);
  for (uint32_t k = 0; k < n; ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    ASSERT_TRUE(stepwise->decodeNext(asset->levelBytes(0, k)).isOk());
    Result<ProgressiveMesh> direct = asset->createMesh(0);
    ASSERT_TRUE(direct.isOk());
    Status st = direct->decodeTo(k);
    ASSERT_TRUE(st.isOk()) << st.message();
    EXPECT_EQ(direct->decodedLevels(), k + 1);
    expectSame(snapshotOf(direct->view()), snapshotOf(stepwise->view()));
    EXPECT_EQ(direct->view().vertexCount, direct->level(k).vertexCount);
    EXPECT_EQ(direct->view().triangleCount, direct->level(k).triangleCount);
    // One delta covering levels 0..k: everything is appended, nothing rewritten.
    const MeshDelta d = direct->delta();
    EXPECT_EQ(d.firstLevel, 0u);
    EXPECT_EQ(d.levelsDecoded, k + 1);
    EXPECT_EQ(d.appendedVertices.first, 0u);
    EXPECT_EQ(d.appendedVertices.count, direct->view().vertexCount);
    EXPECT_EQ(d.appendedTriangles.first, 0u);
    EXPECT_EQ(d.rewrittenTriangleCount, 0u);
    // Going on from k with decodeTo reaches the same last mesh.
    if (k + 1 < n) {
      ASSERT_TRUE(direct->decodeTo(n - 1).isOk());
      EXPECT_EQ(direct->delta().firstLevel, k + 1);
      EXPECT_EQ(direct->delta().levelsDecoded, n - 1 - k);
      EXPECT_EQ(direct->view().triangleCount, direct->level(n - 1).triangleCount);
    }
  }
}


TEST(LoaderLevels, StreamLevelsOnATruncatedFileStopsAfterTheLastCompleteLevel) {
  const std::string tool = std::string(PWMESH_BINARY_DIR) + "/samples/stream_levels";
  if (!fs::exists(tool)) GTEST_SKIP() << "samples not built (PWMESH_BUILD_SAMPLES=OFF)";
  const EncodedStream s = test::encodeTestMesh(test::makeSphere(12, 16));
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  Result<ProgressiveAsset> whole = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(whole.isOk());
  const std::vector<LevelInfo>& levels = whole->primitives()[0].levels;
  ASSERT_GE(levels.size(), 3u);
  const std::string dir = test::tempPath("loader_levels_truncated");
  fs::create_directories(dir);
  std::string out;
  // The whole file: every level.
  const std::string full = dir + "/whole.glb";
  ASSERT_TRUE(test::writeBytes(full, glb));
  ASSERT_EQ(test::runTool(tool + " " + full, out), 0) << out;
  EXPECT_EQ(test::countLines(out, "  range "), levels.size()) << out;
  // Cut in the middle of each level in turn: the levels before it are shown, then a message naming the level.
  for (size_t cut = 0; cut < levels.size(); ++cut) {
    SCOPED_TRACE("cut in level " + std::to_string(cut));
    const size_t end = size_t(levels[cut].byteOffset + levels[cut].byteLength / 2);
    const std::string path = dir + "/cut" + std::to_string(cut) + ".glb";
    ASSERT_TRUE(test::writeBytes(path, std::vector<uint8_t>(glb.begin(), glb.begin() + ptrdiff_t(end))));
    const int code = test::runTool(tool + " " + path, out);
    EXPECT_EQ(code, 1) << out;
    EXPECT_EQ(test::countLines(out, "  range "), cut) << out;
    if (cut > 0) {
      const std::string lastShown = "-> level " + std::to_string(cut - 1) + ": " + std::to_string(levels[cut - 1].vertexCount) + " vertices";
      EXPECT_NE(out.find(lastShown), std::string::npos) << out;
    }
    EXPECT_EQ(test::countLines(out, "stream_levels: "), 1u) << out;
    EXPECT_NE(out.find("level " + std::to_string(cut)), std::string::npos) << out;
  }
}

}  // namespace
}  // namespace pwmesh
