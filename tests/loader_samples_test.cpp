// The samples in samples/, run on assets the test writes (until the converter
// writes real ones): they must decode every level and report what they did.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "loader_test_assets.h"
#include "pwmesh/loader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;

std::string sampleTool(const std::string& name) { return std::string(PWMESH_BINARY_DIR) + "/samples/" + name; }


struct SampleFiles {
  EncodedStream sphere = test::encodeTestMesh(test::makeSphere(12, 16));
  EncodedStream torus = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
  std::string dir = test::tempPath("loader_samples");
  std::string glb, gltf;
  SampleFiles() {
    fs::create_directories(dir);
    const std::vector<test::AssetPrimitive> primitives = {{0, &sphere}, {1, &torus}};
    glb = test::writeTestAsset(test::makeTestAsset(primitives), test::AssetLayout::Glb, dir, "model");
    gltf = test::writeTestAsset(test::makeTestAsset(primitives, test::AssetLayout::GltfSplitLevels, "split"),
                                test::AssetLayout::GltfSplitLevels, dir, "split");
  }
  size_t levels() const { return sphere.levels.size() + torus.levels.size(); }
};

#define REQUIRE_SAMPLE(name)                                                  \
  if (!fs::exists(sampleTool(name))) GTEST_SKIP() << "samples not built (PWMESH_BUILD_SAMPLES=OFF)"

TEST(LoaderSamples, DecodeLevelsPrintsEveryLevel) {
  REQUIRE_SAMPLE("decode_levels");
  SampleFiles f;
  std::string out;
  ASSERT_EQ(test::runTool(sampleTool("decode_levels") + " " + f.glb, out), 0) << out;
  EXPECT_EQ(test::countLines(out, "mesh "), 2u) << out;
  EXPECT_EQ(test::countLines(out, "  level "), f.levels()) << out;
  const std::string last = std::to_string(f.torus.levels.back().triangles) + " triangles";
  EXPECT_NE(out.find(last), std::string::npos) << out;
  // A missing file: one line naming it, exit 1.
  ASSERT_EQ(test::runTool(sampleTool("decode_levels") + " " + f.dir + "/missing.glb", out), 1);
  EXPECT_NE(out.find("missing.glb"), std::string::npos);
  EXPECT_EQ(test::countLines(out, "decode_levels: "), 1u);
}

TEST(LoaderSamples, DecodeLevelsQuantizedPrintsTheIntegerLayout) {
  REQUIRE_SAMPLE("decode_levels");
  SampleFiles f;
  std::string floats, out;
  ASSERT_EQ(test::runTool(sampleTool("decode_levels") + " " + f.glb, floats), 0) << floats;
  ASSERT_EQ(test::runTool(sampleTool("decode_levels") + " --quantized " + f.glb, out), 0) << out;
  EXPECT_EQ(test::countLines(out, "  level "), f.levels()) << out;
  // The same levels; then, per primitive, POSITION and each attribute of the torus.
  EXPECT_EQ(test::countLines(out, "  level "), test::countLines(floats, "  level "));
  EXPECT_EQ(test::countLines(out, "    POSITION: 3 x UNSIGNED_SHORT, byteStride 8"), 2u) << out;
  EXPECT_EQ(test::countLines(out, "    NORMAL: 2 x UNSIGNED_SHORT, byteStride 4, octahedral, 10 bits"), 1u) << out;
  EXPECT_EQ(test::countLines(out, "    COLOR_0: 4 x UNSIGNED_BYTE, byteStride 4, value = offset + scale * q"), 1u) << out;
  EXPECT_EQ(test::countLines(out, "    "), 2u + f.torus.attributes.size()) << out;
}

TEST(LoaderSamples, StreamLevelsReadsRangesOrOneFilePerLevel) {
  REQUIRE_SAMPLE("stream_levels");
  SampleFiles f;
  std::string ranges, split;
  ASSERT_EQ(test::runTool(sampleTool("stream_levels") + " " + f.glb, ranges), 0) << ranges;
  EXPECT_EQ(test::countLines(ranges, "  range "), f.levels()) << ranges;
  ASSERT_EQ(test::runTool(sampleTool("stream_levels") + " --split-levels " + f.gltf, split), 0) << split;
  EXPECT_EQ(test::countLines(split, "  range "), f.levels()) << split;
  // The same levels either way; only the byte offsets differ.
  EXPECT_EQ(test::linesFromArrow(ranges), test::linesFromArrow(split));
  std::string out;
  EXPECT_EQ(test::runTool(sampleTool("stream_levels") + " --split-levels " + f.glb, out), 1) << "a .glb has no level files";
}

TEST(LoaderSamples, ExportLodsWritesAnObjPerLevel) {
  REQUIRE_SAMPLE("export_lods");
  SampleFiles f;
  const std::string outDir = f.dir + "/lods";
  fs::remove_all(outDir);
  fs::create_directories(outDir);
  std::string out;
  ASSERT_EQ(test::runTool(sampleTool("export_lods") + " " + f.glb + " " + outDir, out), 0) << out;
  size_t objs = 0;
  for (const auto& e : fs::directory_iterator(outDir)) objs += e.path().extension() == ".obj";
  EXPECT_EQ(objs, f.levels());
  std::ifstream last(outDir + "/model_m1_p0_level" + std::to_string(f.torus.levels.size() - 1) + ".obj");
  std::stringstream text;
  text << last.rdbuf();
  EXPECT_EQ(test::countLines(text.str(), "f "), f.torus.levels.back().triangles);
  EXPECT_EQ(test::countLines(text.str(), "vn "), test::countLines(text.str(), "v "));
  EXPECT_GT(test::countLines(text.str(), "vt "), 0u);
}

// End to end: the converter's own output (a skinned, textured Fox) through the
// loader API and the samples.
TEST(LoaderSamples, ConvertedGlbDecodesThroughTheLoader) {
  REQUIRE_SAMPLE("decode_levels");
  if (!fs::exists(test::pwmeshTool())) GTEST_SKIP() << "pwmesh tool not built";
  const std::string glb = test::tempPath("loader_samples_fox.glb");
  std::string out;
  ASSERT_EQ(test::runTool(test::pwmeshTool() + " convert --quiet " + test::samplePath("Fox.glb") + " " + glb, out), 0) << out;
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(glb);
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 1u);
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh.isOk()) << mesh.status().message();
  const uint32_t last = mesh->levelCount() - 1;
  Status st = mesh->decodeTo(last);
  ASSERT_TRUE(st.isOk()) << st.message();
  const MeshView v = mesh->view();
  EXPECT_EQ(v.vertexCount, mesh->level(last).vertexCount);
  EXPECT_EQ(v.triangleCount, mesh->level(last).triangleCount);
  EXPECT_EQ(mesh->level(last).error, 0.0f);
  const AttributeView* weights = v.findAttribute("WEIGHTS_0");
  ASSERT_NE(weights, nullptr);
  for (uint32_t i = 0; i < v.vertexCount; ++i) {
    float sum = 0;
    for (uint32_t c = 0; c < weights->components; ++c) sum += weights->data[i * weights->components + c];
    ASSERT_NEAR(sum, 1.0f, 1e-5f);
  }
  ASSERT_NE(v.findAttribute("JOINTS_0"), nullptr);
  ASSERT_NE(v.findAttribute("TEXCOORD_0"), nullptr);
  ASSERT_EQ(test::runTool(sampleTool("decode_levels") + " " + glb, out), 0) << out;
  EXPECT_EQ(test::countLines(out, "  level "), size_t(last) + 1) << out;
  ASSERT_EQ(test::runTool(sampleTool("stream_levels") + " " + glb, out), 0) << out;
  EXPECT_EQ(test::countLines(out, "  range "), size_t(last) + 1) << out;
}

// The converter's --split-levels output: stream_levels reads one file per
// level and reaches the same meshes as from the single .glb.
TEST(LoaderSamples, StreamLevelsReadsTheConvertersLevelFiles) {
  REQUIRE_SAMPLE("stream_levels");
  if (!fs::exists(test::pwmeshTool())) GTEST_SKIP() << "pwmesh tool not built";
  const std::string dir = test::tempPath("loader_samples_split");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string out, single, split;
  for (const char* flags : {"", " --split-levels"}) {
    const std::string glb = dir + (*flags ? "/split.glb" : "/single.glb");
    ASSERT_EQ(test::runTool(test::pwmeshTool() + " convert --quiet" + flags + " " + test::samplePath("Fox.glb") + " " + glb, out), 0) << out;
  }
  ASSERT_EQ(test::runTool(sampleTool("stream_levels") + " " + dir + "/single.glb", single), 0) << single;
  ASSERT_EQ(test::runTool(sampleTool("stream_levels") + " --split-levels " + dir + "/split.glb", split), 0) << split;
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(dir + "/split.glb");
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  const size_t levels = asset->primitives().at(0).levels.size();
  EXPECT_GT(levels, 1u);
  EXPECT_EQ(test::countLines(split, "  range 0+"), levels) << "every level starts at byte 0 of its own file:\n" << split;
  EXPECT_EQ(test::linesFromArrow(single), test::linesFromArrow(split));
  // Without its level files, the sample says which one is missing.
  fs::remove(dir + "/split_m0_p0_level1.bin");
  EXPECT_EQ(test::runTool(sampleTool("stream_levels") + " --split-levels " + dir + "/split.glb", out), 1) << out;
  EXPECT_NE(out.find("split_m0_p0_level1.bin"), std::string::npos) << out;
}

}  // namespace
}  // namespace pwmesh
