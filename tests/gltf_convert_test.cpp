// pwmesh convert: every triangle primitive becomes an EXT_mesh_progressive_wavelet
// stream; the GLB validates, every level decodes from its bufferView, the last
// level is the input on the quantization grid, and the rest of the asset survives.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "glb_test_helpers.h"
#include "gltf_test_assets.h"
#include "node_tools.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/converted_check.h"
#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/scene_reader.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using nlohmann::json;

const char* modeName(FallbackMode m) { return m == FallbackMode::Base ? "base" : m == FallbackMode::Full ? "full" : "none"; }

// The stream of one progressive primitive, gathered from its level bufferViews,
// decoded level by level. Also checks the views are contiguous at the end of BIN.
struct DecodedPrimitive {
  std::vector<codec::MeshState> levels;
  codec::StreamHeader header;
};

DecodedPrimitive decodeFromViews(const GltfSource& out, const json& ext, uint64_t* lastEnd) {
  DecodedPrimitive d;
  codec::StreamDecoder decoder;
  const json& views = out.document["bufferViews"];
  size_t k = 0;
  for (const json& level : ext["levels"]) {
    const json& view = views[level["bufferView"].get<size_t>()];
    const uint64_t offset = view.value("byteOffset", uint64_t(0)), length = view["byteLength"].get<uint64_t>();
    EXPECT_EQ(length, level["byteLength"].get<uint64_t>());
    if (*lastEnd != UINT64_MAX) {
      EXPECT_EQ(offset, *lastEnd) << "level bufferViews must be contiguous";
    }
    *lastEnd = offset + length;
    const std::vector<uint8_t>& bin = out.buffers.at(view.value("buffer", size_t(0)));
    EXPECT_LE(offset + length, bin.size());
    const Status s = k == 0 ? decoder.decodeBase(bin.data() + offset, length) : decoder.decodeNext(bin.data() + offset, length);
    EXPECT_TRUE(s.isOk()) << "level " << k << ": " << s.message();
    if (!s.isOk()) break;
    EXPECT_EQ(decoder.mesh().wedgeCount(), level["vertexCount"].get<uint32_t>());
    EXPECT_EQ(decoder.mesh().triangleCount(), level["triangleCount"].get<uint32_t>());
    d.levels.push_back(decoder.mesh());
    ++k;
  }
  d.header = decoder.header();
  EXPECT_EQ(ext["levels"].back()["error"].get<double>(), 0.0);
  return d;
}

Result<ConvertResult> convertFile(const std::string& path, FallbackMode mode) {
  Result<Scene> scene = readScene(path);
  if (!scene) return scene.status();
  ConvertOptions options;
  options.fallback = mode;
  return convertScene(*scene, options);
}

class ConvertAsset : public ::testing::TestWithParam<FallbackMode> {};

TEST_P(ConvertAsset, ValidatesDecodesAndIsLossless) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  const FallbackMode mode = GetParam();
  for (const test::ConversionAsset& asset : test::conversionAssets()) {
    SCOPED_TRACE(asset.name + " fallback " + modeName(mode));
    Result<Scene> input = readScene(asset.path);
    ASSERT_TRUE(input) << input.status().message();
    Result<ConvertResult> converted = convertFile(asset.path, mode);
    ASSERT_TRUE(converted) << converted.status().message();
    EXPECT_EQ(converted->primitives.size(), input->primitives.size());
    const std::string outPath = test::tempPath("convert_" + test::safeName(asset.name) + "_" + modeName(mode) + ".glb");
    ASSERT_TRUE(writeFileBytes(outPath, converted->glb).isOk());

    const test::CommandResult validation = test::validateGltf(outPath);
    EXPECT_EQ(validation.exitCode, 0) << validation.output;

    // Read the GLB directly, as a loader would (readGltf reads it too: see convert_outputs_test).
    const GltfSource out = test::glbSource(converted->glb);
    const json& doc = out.document;
    if (converted->primitives.empty()) {  // nothing to encode (MorphStressTest): the document only passes through
      EXPECT_FALSE(converted->passedThrough.empty());
      continue;
    }
    // The schema check needs at least one extension object, so it runs only when something was encoded.
    const std::string schemaScript = test::sourceDir() + "/scripts/validate_extension_schema.mjs";
    if (std::filesystem::exists(schemaScript)) {
      const test::CommandResult schema =
          test::runCommand("node " + test::shellQuote(schemaScript) + " " + test::shellQuote(outPath));
      EXPECT_EQ(schema.exitCode, 0) << schema.output;
    }
    const auto used = doc.value("extensionsUsed", json::array());
    EXPECT_NE(std::find(used.begin(), used.end(), kProgressiveExtension), used.end());
    const auto required = doc.value("extensionsRequired", json::array());
    EXPECT_EQ(std::find(required.begin(), required.end(), kProgressiveExtension) != required.end(), mode == FallbackMode::None);

    uint64_t lastEnd = UINT64_MAX;
    size_t progressive = 0;
    for (const Primitive& source : input->primitives) {
      const int mesh = input->gltf ? source.mesh : 0;
      const int prim = input->gltf ? source.primitive : static_cast<int>(&source - input->primitives.data());
      const json& primitive = doc["meshes"][size_t(mesh)]["primitives"][size_t(prim)];
      ASSERT_TRUE(primitive.contains("extensions") && primitive["extensions"].contains(kProgressiveExtension));
      const json& ext = primitive["extensions"][kProgressiveExtension];
      EXPECT_EQ(ext["version"], codec::kVersionMajor);
      ++progressive;
      const DecodedPrimitive decoded = decodeFromViews(out, ext, &lastEnd);
      ASSERT_FALSE(decoded.levels.empty());
      ASSERT_EQ(decoded.levels.size(), ext["levels"].size());
      // Every decoded attribute is named, POSITION included, by an accessor of the primitive.
      EXPECT_EQ(ext["attributes"]["POSITION"], primitive["attributes"]["POSITION"]);
      for (const codec::AttributeDescriptor& a : decoded.header.attributes)
        EXPECT_EQ(ext["attributes"][a.name], primitive["attributes"][a.name]) << a.name;

      const codec::MeshState& last = decoded.levels.back();
      Status onGrid;
      const WedgeGridMesh expected = originalOnGrid(source, decoded.header, &onGrid);
      EXPECT_TRUE(onGrid.isOk()) << onGrid.message();
      if (decoded.header.attributes.empty()) {
        const Status same = checkSameOnGrid({expected.positions, expected.triangles}, {last.positions, last.triangles});
        EXPECT_TRUE(same.isOk()) << same.message();
      } else {
        const Status same = checkSameWithAttributes(
            expected, {last.positions, last.cornerWedges, last.wedgeVertex, last.wedgeValues, last.attributeStride});
        EXPECT_TRUE(same.isOk()) << same.message();
      }
      // A closed source stays closed at every level (no cracks along seams).
      std::vector<uint32_t> welded;
      {
        std::map<std::vector<int32_t>, uint32_t> byGrid;
        for (uint32_t v : expected.triangles) {
          std::vector<int32_t> key(expected.positions.begin() + 3 * v, expected.positions.begin() + 3 * v + 3);
          welded.push_back(byGrid.emplace(key, uint32_t(byGrid.size())).first->second);
        }
      }
      if (test::openEdges(welded) == 0) {
        for (size_t k = 0; k < decoded.levels.size(); ++k)
          EXPECT_EQ(test::openEdges(decoded.levels[k].triangles), 0u) << "crack at level " << k;
      }

      // The fallback: the base level, the full mesh, or no data.
      const uint64_t positionAccessor = primitive["attributes"]["POSITION"].get<uint64_t>();
      const json& accessor = doc["accessors"][positionAccessor];
      const size_t fallbackLevel = mode == FallbackMode::Base ? 0 : decoded.levels.size() - 1;
      EXPECT_EQ(accessor["count"].get<uint32_t>(), decoded.levels[fallbackLevel].wedgeCount());
      EXPECT_EQ(accessor.contains("bufferView"), mode != FallbackMode::None);
    }
    EXPECT_EQ(lastEnd, out.buffers.empty() ? UINT64_MAX : out.buffers[0].size()) << "levels must end the BIN chunk";
    EXPECT_EQ(progressive, converted->primitives.size());
  }
}

INSTANTIATE_TEST_SUITE_P(Fallbacks, ConvertAsset, ::testing::Values(FallbackMode::Base, FallbackMode::Full, FallbackMode::None),
                         [](const ::testing::TestParamInfo<FallbackMode>& p) { return std::string(modeName(p.param)); });

std::vector<double> accessorValues(const GltfSource& source, size_t index) {
  Result<AccessorValues> values = decodeAccessor(source, index);
  EXPECT_TRUE(values) << values.status().message();
  return values ? values->values : std::vector<double>{};
}

TEST(Convert, FoxKeepsItsSkinAndAnimations) {
  const std::string path = test::samplePath("Fox.glb");
  Result<Scene> input = readGltf(path);
  ASSERT_TRUE(input) << input.status().message();
  Result<ConvertResult> converted = convertFile(path, FallbackMode::Base);
  ASSERT_TRUE(converted) << converted.status().message();
  Result<Scene> output = test::readBackGlb(converted->glb, "convert_fox_skin.glb");
  ASSERT_TRUE(output) << output.status().message();
  const json& a = input->gltf->document;
  const json& b = output->gltf->document;
  EXPECT_EQ(a["nodes"], b["nodes"]);
  ASSERT_EQ(a["skins"].size(), b["skins"].size());
  ASSERT_EQ(a["animations"].size(), b["animations"].size());
  EXPECT_GT(b["animations"].size(), 0u);
  for (size_t s = 0; s < a["skins"].size(); ++s) {
    EXPECT_EQ(a["skins"][s]["joints"], b["skins"][s]["joints"]);
    EXPECT_EQ(accessorValues(*input->gltf, a["skins"][s]["inverseBindMatrices"]),
              accessorValues(*output->gltf, b["skins"][s]["inverseBindMatrices"]));
  }
  for (size_t i = 0; i < a["animations"].size(); ++i) {
    EXPECT_EQ(a["animations"][i]["channels"], b["animations"][i]["channels"]);
    for (size_t s = 0; s < a["animations"][i]["samplers"].size(); ++s)
      for (const char* key : {"input", "output"})
        EXPECT_EQ(accessorValues(*input->gltf, a["animations"][i]["samplers"][s][key]),
                  accessorValues(*output->gltf, b["animations"][i]["samplers"][s][key]));
  }
  // The skinned primitive still carries its joints and weights.
  const json& attributes = b["meshes"][0]["primitives"][0]["attributes"];
  EXPECT_TRUE(attributes.contains("JOINTS_0"));
  EXPECT_TRUE(attributes.contains("WEIGHTS_0"));
  EXPECT_EQ(b["accessors"][attributes["JOINTS_0"].get<size_t>()]["componentType"],
            a["accessors"][a["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"].get<size_t>()]["componentType"]);
  // The output is much smaller than the input: the raw vertex data was dropped.
  EXPECT_LT(converted->glb.size(), std::filesystem::file_size(path));
}

TEST(Convert, MorphTargetsPassThroughIntact) {
  const std::string path = test::sharedModel("MorphStressTest/MorphStressTest.gltf");
  if (path.empty()) GTEST_SKIP() << "MorphStressTest not in the shared models";
  Result<Scene> input = readGltf(path);
  ASSERT_TRUE(input) << input.status().message();
  ASSERT_FALSE(input->gltf->passedThrough.empty());
  Result<ConvertResult> converted = convertFile(path, FallbackMode::Base);
  ASSERT_TRUE(converted) << converted.status().message();
  EXPECT_FALSE(converted->warnings.empty());
  Result<Scene> output = test::readBackGlb(converted->glb, "convert_morph.glb");
  ASSERT_TRUE(output) << output.status().message();
  for (const GltfPassThroughPrimitive& p : input->gltf->passedThrough) {
    const json& before = input->gltf->document["meshes"][size_t(p.mesh)]["primitives"][size_t(p.primitive)];
    const json& after = output->gltf->document["meshes"][size_t(p.mesh)]["primitives"][size_t(p.primitive)];
    EXPECT_FALSE(after.contains("extensions") && after["extensions"].contains(kProgressiveExtension));
    EXPECT_EQ(before.value("targets", json::array()).size(), after.value("targets", json::array()).size());
    for (auto& [name, index] : before["attributes"].items())
      EXPECT_EQ(accessorValues(*input->gltf, index), accessorValues(*output->gltf, after["attributes"][name])) << name;
    for (size_t t = 0; t < before.value("targets", json::array()).size(); ++t)
      for (auto& [name, index] : before["targets"][t].items())
        EXPECT_EQ(accessorValues(*input->gltf, index), accessorValues(*output->gltf, after["targets"][t][name])) << name;
    if (before.contains("indices")) {
      EXPECT_EQ(accessorValues(*input->gltf, before["indices"]), accessorValues(*output->gltf, after["indices"]));
    }
  }
}

TEST(Convert, IsDeterministic) {
  for (const char* name : {"Fox.glb", "spot.obj"}) {
    Result<ConvertResult> a = convertFile(test::samplePath(name), FallbackMode::Base);
    Result<ConvertResult> b = convertFile(test::samplePath(name), FallbackMode::Base);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->glb, b->glb) << name;
  }
}

// Two primitives whose indices each use half of one shared POSITION accessor
// (as exporters that keep a mesh's vertices in one buffer write them). Each
// stream holds its own vertices only, exactly as if its half were alone.
TEST(Convert, PrimitivesSharingAVertexAccessorEncodeOnlyTheirOwnVertices) {
  const test::TestMesh a = test::makeTorus(24, 12);
  test::TestMesh both = a;
  test::TestMesh b = test::makeTorus(20, 10, 0.8f, 0.3f);
  for (size_t i = 0; i < b.positions.size(); i += 3) b.positions[i] += 3.0f;
  both.append(b);
  const std::vector<uint32_t> indicesA(both.indices.begin(), both.indices.begin() + long(a.indices.size()));
  const std::vector<uint32_t> indicesB(both.indices.begin() + long(a.indices.size()), both.indices.end());
  auto positionAccessor = [](test::TestAsset& asset, const std::vector<float>& positions) {
    nlohmann::json accessor = {{"bufferView", asset.addViewOf(positions)}, {"componentType", 5126},
                               {"count", positions.size() / 3}, {"type", "VEC3"}};
    std::vector<float> lo(3, 1e30f), hi(3, -1e30f);
    for (size_t i = 0; i < positions.size(); ++i) lo[i % 3] = std::min(lo[i % 3], positions[i]), hi[i % 3] = std::max(hi[i % 3], positions[i]);
    accessor["min"] = lo;
    accessor["max"] = hi;
    return asset.addAccessor(accessor);
  };
  test::TestAsset shared;
  const int position = positionAccessor(shared, both.positions);
  shared.addPrimitive({{"attributes", {{"POSITION", position}}}, {"indices", shared.addAccessorOf(indicesA, 5125, "SCALAR", 1)}});
  shared.addPrimitive({{"attributes", {{"POSITION", position}}}, {"indices", shared.addAccessorOf(indicesB, 5125, "SCALAR", 1)}});
  shared.doc["nodes"] = {{{"mesh", 0}}};
  shared.doc["scenes"] = {{{"nodes", {0}}}};
  test::TestAsset alone;
  alone.addPrimitive({{"attributes", {{"POSITION", positionAccessor(alone, a.positions)}}},
                      {"indices", alone.addAccessorOf(a.indices, 5125, "SCALAR", 1)}});
  alone.doc["nodes"] = {{{"mesh", 0}}};
  alone.doc["scenes"] = {{{"nodes", {0}}}};

  const std::string sharedPath = shared.writeGlb("shared_accessor");
  Result<ConvertResult> converted = convertFile(sharedPath, FallbackMode::Base);
  Result<ConvertResult> single = convertFile(alone.writeGlb("shared_accessor_alone"), FallbackMode::Base);
  ASSERT_TRUE(converted && single);
  ASSERT_EQ(converted->primitives.size(), 2u);
  const ConvertedPrimitive& first = converted->primitives[0];
  EXPECT_EQ(first.sourceVertices, both.vertexCount());
  EXPECT_EQ(first.unreferencedVertices, b.vertexCount());
  EXPECT_EQ(first.levels.back().positions, a.vertexCount());
  EXPECT_EQ(converted->primitives[1].unreferencedVertices, a.vertexCount());
  EXPECT_EQ(converted->primitives[1].levels.back().positions, b.vertexCount());
  EXPECT_EQ(first.bytes, single->primitives[0].bytes);
  ASSERT_EQ(first.levels.size(), single->primitives[0].levels.size());
  EXPECT_EQ(first.levels[0].positions, single->primitives[0].levels[0].positions);
  size_t said = 0;
  for (const std::string& w : converted->warnings) said += w.find("are not encoded: no triangle uses them") != std::string::npos;
  EXPECT_EQ(said, 2u);
  EXPECT_EQ(single->warnings.size(), 0u);

  // The converted file still matches its source, primitive by primitive.
  Result<Scene> original = readScene(sharedPath);
  ASSERT_TRUE(original);
  Result<Scene> written = test::readBackGlb(converted->glb, "shared_accessor_out.glb");
  ASSERT_TRUE(written) << written.status().message();
  Result<ConvertedCheck> checked = checkConverted(*original, *written);
  ASSERT_TRUE(checked) << checked.status().message();
  EXPECT_EQ(checked->progressive.size(), 2u);
}

TEST(Convert, CoarserLevelsHaveLargerErrors) {
  Result<ConvertResult> converted = convertFile(test::samplePath("spot.obj"), FallbackMode::Base);
  ASSERT_TRUE(converted) << converted.status().message();
  ASSERT_EQ(converted->primitives.size(), 1u);
  const auto& levels = converted->primitives[0].levels;
  ASSERT_GE(levels.size(), 2u);
  EXPECT_GT(levels.front().error, 0.0);
  EXPECT_EQ(levels.back().error, 0.0);
  EXPECT_GE(levels.front().error, levels[levels.size() - 2].error);
}

TEST(ConvertCommand, JsonReportAndBadInput) {
  const std::string out = test::tempPath("convert_cli_fox.glb");
  const test::CommandResult r = test::runCommand(test::pwmeshTool() + " convert " + test::shellQuote(test::samplePath("Fox.glb")) +
                                                 " " + test::shellQuote(out) + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json j = json::parse(r.output);
  EXPECT_EQ(j["outputBytes"].get<uint64_t>(), std::filesystem::file_size(out));
  EXPECT_EQ(j["inputBytes"].get<uint64_t>(), std::filesystem::file_size(test::samplePath("Fox.glb")));
  ASSERT_EQ(j["primitives"].size(), 1u);
  const json& p = j["primitives"][0];
  for (const char* key : {"mesh", "primitive", "vertices", "triangles", "levels", "bytes", "bpv"}) EXPECT_TRUE(p.contains(key)) << key;
  EXPECT_GT(p["levels"].size(), 1u);
  EXPECT_TRUE(j["passedThrough"].is_array());
  EXPECT_TRUE(j["warnings"].is_array());

  const test::CommandResult bad =
      test::runCommand(test::pwmeshTool() + " convert /nonexistent/x.glb " + test::shellQuote(test::tempPath("x.glb")));
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.output.find("x.glb"), std::string::npos) << bad.output;
  const test::CommandResult badMode = test::runCommand(test::pwmeshTool() + " convert " +
                                                       test::shellQuote(test::samplePath("Fox.glb")) + " " +
                                                       test::shellQuote(test::tempPath("y.glb")) + " --fallback maybe");
  EXPECT_EQ(badMode.exitCode, 2) << badMode.output;
}

TEST(ConvertCommand, InfoShowsLevelsAndDecodeWritesOneLevel) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  const std::string out = test::tempPath("convert_cli_duck.glb");
  const std::string input = test::samplePath("BoxTextured.glb");
  const test::CommandResult r =
      test::runCommand(test::pwmeshTool() + " convert " + test::shellQuote(input) + " " + test::shellQuote(out) + " --json");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  const json report = json::parse(r.output);
  const test::CommandResult info = test::runCommand(test::pwmeshTool() + " info " + test::shellQuote(out) + " --json");
  ASSERT_EQ(info.exitCode, 0) << info.output;
  const json j = json::parse(info.output);
  ASSERT_EQ(j["primitives"].size(), 1u);
  const json& progressive = j["primitives"][0]["progressive"];
  ASSERT_EQ(progressive["levels"].size(), report["primitives"][0]["levels"].size());
  EXPECT_EQ(progressive["bytes"], report["primitives"][0]["bytes"]);

  for (size_t level : {size_t(0), progressive["levels"].size() - 1}) {
    const std::string lod = test::tempPath("convert_cli_lod" + std::to_string(level) + ".glb");
    const test::CommandResult d = test::runCommand(test::pwmeshTool() + " decode " + test::shellQuote(out) + " " +
                                                   test::shellQuote(lod) + " --level " + std::to_string(level));
    ASSERT_EQ(d.exitCode, 0) << d.output;
    const test::CommandResult validation = test::validateGltf(lod);
    EXPECT_EQ(validation.exitCode, 0) << validation.output;
    Result<Scene> plain = readGltf(lod);
    ASSERT_TRUE(plain) << plain.status().message();
    EXPECT_FALSE(plain->gltf->document.contains("extensionsUsed"));
    ASSERT_EQ(plain->primitives.size(), 1u);
    EXPECT_EQ(plain->primitives[0].vertexCount(), progressive["levels"][level]["vertices"].get<uint32_t>());
    EXPECT_EQ(plain->primitives[0].triangleCount(), progressive["levels"][level]["triangles"].get<uint32_t>());
    EXPECT_EQ(plain->gltf->document["images"].size(), 1u);
  }
}

}  // namespace
}  // namespace pwmesh
