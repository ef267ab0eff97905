// ProgressiveAsset: finding progressive primitives and resolving level byte
// ranges in .glb, split-level .gltf and data: URI assets; bad JSON fails cleanly.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "loader_test_assets.h"
#include "pwmesh/loader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using test::AssetLayout;

struct Fixture {
  EncodedStream sphere = test::encodeTestMesh(test::makeSphere(12, 16));
  EncodedStream torus = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
  // Mesh 0: the sphere. Mesh 1: a plain primitive, then the torus.
  std::vector<test::AssetPrimitive> primitives() const { return {{0, &sphere}, {1, nullptr}, {1, &torus}}; }
};

// The level bytes an asset resolves must be exactly the encoder's level ranges.
void expectLevelsMatch(const ProgressiveAsset& asset, size_t index, const EncodedStream& s, bool bytesAtHand) {
  const PrimitiveInfo& p = asset.primitives()[index];
  ASSERT_EQ(p.levels.size(), s.levels.size());
  size_t offset = 0;
  for (uint32_t k = 0; k < p.levels.size(); ++k) {
    EXPECT_EQ(p.levels[k].byteLength, s.levels[k].bytes);
    EXPECT_EQ(p.levels[k].triangleCount, s.levels[k].triangles);
    EXPECT_FLOAT_EQ(p.levels[k].error, float(test::testLevelError(k, s.levels.size())));
    const ByteSpan bytes = asset.levelBytes(index, k);
    if (bytesAtHand) {
      ASSERT_EQ(bytes.size, s.levels[k].bytes);
      EXPECT_EQ(std::memcmp(bytes.data, s.bytes.data() + offset, bytes.size), 0) << "level " << k;
    } else {
      EXPECT_EQ(bytes.data, nullptr);
    }
    offset += s.levels[k].bytes;
  }
}

TEST(LoaderAsset, EnumeratesProgressivePrimitivesOfAGlb) {
  Fixture f;
  ASSERT_FALSE(f.sphere.bytes.empty());
  ASSERT_FALSE(f.torus.bytes.empty());
  const std::vector<uint8_t> glb = test::makeTestAsset(f.primitives()).glb();
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 2u);
  EXPECT_EQ(asset->primitives()[0].mesh, 0u);
  EXPECT_EQ(asset->primitives()[0].primitive, 0u);
  EXPECT_EQ(asset->primitives()[1].mesh, 1u);
  EXPECT_EQ(asset->primitives()[1].primitive, 1u);
  expectLevelsMatch(*asset, 0, f.sphere, true);
  expectLevelsMatch(*asset, 1, f.torus, true);
  // Level byte offsets are file offsets: the bytes there are the level.
  const LevelInfo& l = asset->primitives()[1].levels[1];
  EXPECT_TRUE(l.uri.empty());
  ASSERT_LE(l.byteOffset + l.byteLength, glb.size());
  EXPECT_EQ(std::memcmp(glb.data() + l.byteOffset, asset->levelBytes(1, 1).data, l.byteLength), 0);
  // vertexCount is glTF vertices: wedges, more than positions on the torus's seams.
  EXPECT_GT(asset->primitives()[1].levels.back().vertexCount, f.torus.levels.back().vertices);
  // The attribute map lists POSITION and every stream attribute.
  EXPECT_EQ(asset->primitives()[1].attributes.size(), 1 + f.torus.attributes.size());
}

TEST(LoaderAsset, APrefixWithTheJsonIsEnoughToListLevels) {
  Fixture f;
  const std::vector<uint8_t> glb = test::makeTestAsset(f.primitives()).glb();
  Result<uint64_t> prefix = glbPrefixSize(glb.data(), 20);
  ASSERT_TRUE(prefix.isOk());
  ASSERT_LT(*prefix, glb.size());
  EXPECT_FALSE(ProgressiveAsset::fromBytes(glb.data(), size_t(*prefix) - 1).isOk());
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), size_t(*prefix));
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 2u);
  expectLevelsMatch(*asset, 0, f.sphere, false);
  // Same ranges as from the whole file.
  Result<ProgressiveAsset> whole = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(whole.isOk());
  EXPECT_EQ(asset->primitives()[1].levels[2].byteOffset, whole->primitives()[1].levels[2].byteOffset);
}

TEST(LoaderAsset, SplitLevelGltfReadsOneFilePerLevel) {
  Fixture f;
  const std::string dir = test::tempPath("loader_asset_split");
  std::filesystem::create_directories(dir);
  const test::TestAsset a = test::makeTestAsset(f.primitives(), AssetLayout::GltfSplitLevels, "split");
  const std::string path = test::writeTestAsset(a, AssetLayout::GltfSplitLevels, dir, "split");
  ASSERT_FALSE(path.empty());
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(path);
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 2u);
  expectLevelsMatch(*asset, 0, f.sphere, true);
  expectLevelsMatch(*asset, 1, f.torus, true);
  const LevelInfo& l = asset->primitives()[0].levels[1];
  EXPECT_EQ(l.uri, "split.mesh0.level1.bin");
  EXPECT_EQ(l.byteOffset, 0u);

  // From bytes, external files are the caller's to fetch: listed, not at hand.
  const std::string text = a.json.dump();
  Result<ProgressiveAsset> parsed = ProgressiveAsset::fromBytes(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  ASSERT_TRUE(parsed.isOk()) << parsed.status().message();
  expectLevelsMatch(*parsed, 0, f.sphere, false);

  // A missing level file is not an error when opening: that level is just not at hand.
  std::filesystem::remove(dir + "/split.mesh0.level2.bin");
  Result<ProgressiveAsset> partial = ProgressiveAsset::openFile(path);
  ASSERT_TRUE(partial.isOk()) << partial.status().message();
  EXPECT_NE(partial->levelBytes(0, 1).data, nullptr);
  EXPECT_EQ(partial->levelBytes(0, 2).data, nullptr);
}

TEST(LoaderAsset, DataUriBuffersAreDecoded) {
  Fixture f;
  const test::TestAsset a = test::makeTestAsset(f.primitives(), AssetLayout::GltfDataUri);
  const std::string text = a.json.dump();
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  expectLevelsMatch(*asset, 0, f.sphere, true);
  EXPECT_EQ(asset->primitives()[0].levels[0].uri, "data:");
}

TEST(LoaderAsset, UnknownVersionIsListedButNotDecoded) {
  Fixture f;
  const uint32_t unknown = kExtensionVersion + 1;
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &f.sphere, unknown}}).glb();
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 1u);
  EXPECT_EQ(asset->primitives()[0].version, unknown);
  EXPECT_FALSE(asset->primitives()[0].supported());
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_FALSE(mesh.isOk());
  EXPECT_EQ(mesh.status().code(), StatusCode::UnsupportedVersion);
  EXPECT_NE(mesh.status().message().find("fallback"), std::string::npos);
}

// The loader reads the document in streaming passes (loader/src/gltf_json_scan.h):
// member order, brackets inside strings, unknown members and a repeated
// bufferViews key (the last one counts, as in a parsed tree) must not change
// what it finds.
TEST(LoaderAsset, MemberOrderAndUnreadValuesDoNotMatter) {
  Fixture f;
  const test::TestAsset good = test::makeTestAsset(f.primitives());
  nlohmann::json views = good.json["bufferViews"];
  for (nlohmann::json& v : views) {
    v["name"] = "]}[{\"";
    v["extras"] = {{"buffer", nlohmann::json::array({1, 2})}, {"byteLength", {{"x", "]"}}}};
  }
  // Reverse member order: meshes before bufferViews and buffers; a decoy bufferViews first.
  std::string text = "{\"bufferViews\":[{\"buffer\":7,\"byteLength\":1}]";
  std::vector<std::string> members;
  for (auto it = good.json.begin(); it != good.json.end(); ++it)
    members.push_back("\"" + it.key() + "\":" + (it.key() == "bufferViews" ? views.dump() : it.value().dump()));
  for (auto m = members.rbegin(); m != members.rend(); ++m) text += "," + *m;
  text += ",\"extras\":{\"meshes\":[{\"primitives\":[]}],\"bufferViews\":[]}}";
  ASSERT_TRUE(nlohmann::json::accept(text));
  const std::vector<uint8_t> glb = good.glbWithJsonText(text);
  Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(asset.isOk()) << asset.status().message();
  ASSERT_EQ(asset->primitives().size(), 2u);
  expectLevelsMatch(*asset, 0, f.sphere, true);
  expectLevelsMatch(*asset, 1, f.torus, true);
  // With the decoy last instead, the levels' bufferViews are gone.
  const std::string decoyLast = text.substr(0, text.size() - 1) + ",\"bufferViews\":[{\"buffer\":7,\"byteLength\":1}]}";
  const std::vector<uint8_t> bad = good.glbWithJsonText(decoyLast);
  Result<ProgressiveAsset> badAsset = ProgressiveAsset::fromBytes(bad.data(), bad.size());
  ASSERT_FALSE(badAsset.isOk());
  EXPECT_NE(badAsset.status().message().find("does not exist"), std::string::npos) << badAsset.status().message();
}

// A repeated top-level meshes key (glTF forbids them) reads as a parsed tree
// reads it: the last value alone counts, with its primitives and its errors.
TEST(LoaderAsset, RepeatedMeshesKeyTheLastCounts) {
  Fixture f;
  const test::TestAsset good = test::makeTestAsset(f.primitives());
  const std::string text = good.json.dump();
  const std::string meshes = "\"meshes\":" + good.json["meshes"].dump();
  auto open = [&](const std::string& json) {
    EXPECT_TRUE(nlohmann::json::accept(json)) << json.substr(0, 200);
    const std::vector<uint8_t> glb = good.glbWithJsonText(json);
    return ProgressiveAsset::fromBytes(glb.data(), glb.size());
  };
  // An earlier meshes value that is broken, then the real one: it opens.
  for (const char* decoy : {"5", "[{\"primitives\":3}]", "[{\"name\":\"none\"}]"}) {
    SCOPED_TRACE(decoy);
    Result<ProgressiveAsset> asset = open("{\"meshes\":" + std::string(decoy) + "," + text.substr(1));
    ASSERT_TRUE(asset.isOk()) << asset.status().message();
    ASSERT_EQ(asset->primitives().size(), 2u);
    expectLevelsMatch(*asset, 0, f.sphere, true);
  }
  // The real meshes, then one without progressive primitives: nothing progressive is left.
  Result<ProgressiveAsset> none = open(text.substr(0, text.size() - 1) + ",\"meshes\":[{\"primitives\":[{\"attributes\":{}}]}]}");
  ASSERT_TRUE(none.isOk()) << none.status().message();
  EXPECT_EQ(none->primitives().size(), 0u);
  // The real meshes, then a broken value: the error is the broken one's.
  Result<ProgressiveAsset> broken = open(text.substr(0, text.size() - 1) + ",\"meshes\":5}");
  ASSERT_FALSE(broken.isOk());
  EXPECT_NE(broken.status().message().find("meshes: is not an array"), std::string::npos) << broken.status().message();
  // The same meshes twice are the same two primitives, not four.
  Result<ProgressiveAsset> twice = open(text.substr(0, text.size() - 1) + "," + meshes + "}");
  ASSERT_TRUE(twice.isOk()) << twice.status().message();
  EXPECT_EQ(twice->primitives().size(), 2u);
}

// Each edit of the JSON breaks one rule; opening must fail with a message, not crash.
TEST(LoaderAsset, MalformedJsonFailsCleanly) {
  Fixture f;
  const test::TestAsset good = test::makeTestAsset({{0, &f.sphere}});
  const std::string ext = std::string("/meshes/0/primitives/0/extensions/") + kExtensionName;
  struct Edit {
    const char* what;
    std::function<void(nlohmann::json&)> apply;
    StatusCode code;
  };
  const std::vector<Edit> edits = {
      {"bufferView out of range", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels/1/bufferView")] = 99; }, StatusCode::ParseError},
      {"byteLength differs", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels/0/byteLength")] = 5; }, StatusCode::ParseError},
      {"view past its buffer", [&](nlohmann::json& j) { j["bufferViews"][1]["byteOffset"] = 1u << 30; }, StatusCode::ParseError},
      {"negative count", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels/0/vertexCount")] = -1; }, StatusCode::ParseError},
      {"no levels", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext)].erase("levels"); }, StatusCode::ParseError},
      {"levels not an array", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels")] = 3; }, StatusCode::ParseError},
      {"error is a string", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels/0/error")] = "x"; }, StatusCode::ParseError},
      {"huge vertexCount", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels/0/vertexCount")] = 4000000000u; }, StatusCode::LimitExceeded},
      {"meshes not an array", [&](nlohmann::json& j) { j["meshes"] = "x"; }, StatusCode::ParseError},
      {"extension not an object", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext)] = 1; }, StatusCode::ParseError},
      {"65 levels", [&](nlohmann::json& j) {
         nlohmann::json& levels = j[nlohmann::json::json_pointer(ext + "/levels")];
         while (levels.size() < 65) levels.push_back(levels[0]);
       }, StatusCode::ParseError},
      {"34 attributes", [&](nlohmann::json& j) {
         for (int a = 0; a < 33; ++a) j[nlohmann::json::json_pointer(ext + "/attributes")]["_X" + std::to_string(a)] = 0;
       }, StatusCode::ParseError},
      {"a mesh without primitives", [&](nlohmann::json& j) { j["meshes"][0].erase("primitives"); }, StatusCode::ParseError},
      {"primitives not an array", [&](nlohmann::json& j) { j["meshes"][0]["primitives"] = nlohmann::json::object(); }, StatusCode::ParseError},
      {"a level's bufferView not an object", [&](nlohmann::json& j) { j["bufferViews"][1] = 7; }, StatusCode::ParseError},
      {"a level's buffer not an object", [&](nlohmann::json& j) { j["buffers"][0] = nlohmann::json::array(); }, StatusCode::ParseError},
      {"vertexCount an object", [&](nlohmann::json& j) { j[nlohmann::json::json_pointer(ext + "/levels/0/vertexCount")] = {{"a", 1}}; }, StatusCode::ParseError},
      {"document an array", [&](nlohmann::json& j) { j = nlohmann::json::array({1}); }, StatusCode::ParseError},
  };
  for (const Edit& e : edits) {
    SCOPED_TRACE(e.what);
    test::TestAsset bad = good;
    e.apply(bad.json);
    const std::vector<uint8_t> glb = bad.glb();
    Result<ProgressiveAsset> asset = ProgressiveAsset::fromBytes(glb.data(), glb.size());
    ASSERT_FALSE(asset.isOk());
    EXPECT_EQ(asset.status().code(), e.code) << asset.status().message();
    EXPECT_FALSE(asset.status().message().empty());
  }
  // Broken containers.
  const std::vector<uint8_t> glb = good.glb();
  for (size_t cut : {size_t(0), size_t(10), size_t(19), size_t(40)}) {
    EXPECT_FALSE(ProgressiveAsset::fromBytes(glb.data(), cut).isOk()) << cut;
  }
  std::vector<uint8_t> badJson = glb;
  badJson[20] = '!';
  Result<ProgressiveAsset> r = ProgressiveAsset::fromBytes(badJson.data(), badJson.size());
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  // A file that does not exist names itself.
  Result<ProgressiveAsset> missing = ProgressiveAsset::openFile("/nonexistent/x.glb");
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.status().code(), StatusCode::IoError);
  EXPECT_NE(missing.status().message().find("/nonexistent/x.glb"), std::string::npos);
}

TEST(LoaderAsset, ExtensionJsonAloneGivesTheSameLevels) {
  Fixture f;
  const test::TestAsset a = test::makeTestAsset({{0, &f.sphere}});
  const std::string ext = a.json["meshes"][0]["primitives"][0]["extensions"][kExtensionName].dump();
  Result<ProgressiveMesh> mesh = ProgressiveMesh::fromExtensionJson(ext);
  ASSERT_TRUE(mesh.isOk()) << mesh.status().message();
  ASSERT_EQ(mesh->levelCount(), f.sphere.levels.size());
  uint64_t offset = 0;
  for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
    EXPECT_EQ(mesh->level(k).byteOffset, offset);  // stream offsets without a file
    EXPECT_EQ(mesh->level(k).bufferView, k + 1);   // view 0 is the filler
    offset += mesh->level(k).byteLength;
  }
  EXPECT_FALSE(ProgressiveMesh::fromExtensionJson("{").isOk());
  // A known version without levels is malformed; an unknown one is reported as such.
  const std::string known = std::to_string(kExtensionVersion), unknown = std::to_string(kExtensionVersion + 1);
  EXPECT_FALSE(ProgressiveMesh::fromExtensionJson("{\"version\":" + known + "}").isOk());
  Result<ProgressiveMesh> later = ProgressiveMesh::fromExtensionJson("{\"version\":" + unknown + "}");
  ASSERT_FALSE(later.isOk());
  EXPECT_EQ(later.status().code(), StatusCode::UnsupportedVersion);
}

}  // namespace
}  // namespace pwmesh
