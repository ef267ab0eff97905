// KHR_draco_mesh_compression input: a Draco primitive is decoded with libdraco
// (attributes by the extension's unique ids, values as the accessors describe
// them) and re-encoded; the output no longer mentions the extension nor keeps
// the Draco bytes, the rest of the document survives with its indices
// remapped, and broken Draco data is a one-line error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gltf_test_assets.h"
#include "node_tools.h"
#include "pwmesh/draco_baseline.h"
#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

using test::Json;
using test::TestAsset;

constexpr const char* kDraco = "KHR_draco_mesh_compression";

std::string q(const std::string& s) { return test::shellQuote(s); }

// BoxTextured's primitive with a COLOR_0 of normalized bytes added, so that
// both Draco floats and Draco normalized integers are in play.
Primitive sourcePrimitive() {
  Result<Scene> scene = readScene(test::samplePath("BoxTextured.glb"));
  EXPECT_TRUE(scene) << scene.status().message();
  if (!scene || scene->primitives.empty()) return {};
  Primitive p = scene->primitives[0];
  VertexAttribute color;
  color.name = "COLOR_0";
  color.components = 4;
  color.sourceType = ComponentType::UInt8;
  color.normalized = true;
  for (uint32_t v = 0; v < p.vertexCount(); ++v)
    for (int c = 0; c < 4; ++c) color.values.push_back(float((v * 37 + uint32_t(c) * 91) % 256) / 255.0f);
  p.attributes.push_back(color);
  return p;
}

const char* typeOf(int components) {
  static const char* kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  return kTypes[components];
}

struct DracoAsset {
  TestAsset asset;
  std::vector<uint8_t> draco;  // the Draco bytes of the triangle primitive
  uint32_t points = 0, triangles = 0;
};

// Appends a KHR_draco primitive for `p` to `out`: its Draco bytes in a
// bufferView of their own, accessors without a bufferView. Draco ids: POSITION
// 0, then the attributes in order (draco_baseline::encodePrimitive's numbering).
void addDracoPrimitive(DracoAsset& out, const Primitive& p, int mode = 4) {
  draco_baseline::DracoOptions options;
  options.positionsOnly = false;
  options.quantPosition = 14;
  Result<std::vector<uint8_t>> bytes = draco_baseline::encodePrimitive(p, options);
  ASSERT_TRUE(bytes) << bytes.status().message();
  Result<draco_baseline::DracoDecoded> decoded = draco_baseline::decodeMesh(bytes->data(), bytes->size());
  ASSERT_TRUE(decoded) << decoded.status().message();
  const uint32_t points = uint32_t(decoded->positions.size() / 3);
  const int view = out.asset.addView(out.asset.addBytes(*bytes), bytes->size());

  Json attributes = Json::object(), ids = Json::object();
  attributes["POSITION"] = out.asset.addAccessor({{"componentType", 5126}, {"count", points}, {"type", "VEC3"}});
  ids["POSITION"] = 0;
  for (size_t a = 0; a < p.attributes.size(); ++a) {
    const VertexAttribute& attribute = p.attributes[a];
    Json accessor = {{"componentType", uint32_t(attribute.sourceType)}, {"count", points}, {"type", typeOf(attribute.components)}};
    if (attribute.normalized) accessor["normalized"] = true;
    attributes[attribute.name] = out.asset.addAccessor(accessor);
    ids[attribute.name] = a + 1;
  }
  const int indices = out.asset.addAccessor({{"componentType", 5125}, {"count", decoded->indices.size()}, {"type", "SCALAR"}});
  out.asset.addPrimitive({{"attributes", attributes},
                          {"indices", indices},
                          {"mode", mode},
                          {"extensions", {{kDraco, {{"bufferView", view}, {"attributes", ids}}}}}});
  if (mode == 4) {
    out.draco = *bytes;
    out.points = points;
    out.triangles = uint32_t(decoded->indices.size() / 3);
  }
}

DracoAsset dracoAsset(const Primitive& p) {
  DracoAsset out;
  addDracoPrimitive(out, p);
  out.asset.requireExtension(kDraco);
  return out;
}

bool contains(const std::vector<uint8_t>& haystack, const std::vector<uint8_t>& needle) {
  return std::search(haystack.begin(), haystack.end(), needle.begin(), needle.end()) != haystack.end();
}

Json glbJson(const std::vector<uint8_t>& glb) {
  Result<GlbChunks> chunks = parseGlb(glb.data(), glb.size());
  EXPECT_TRUE(chunks) << chunks.status().message();
  return chunks ? Json::parse(chunks->json) : Json();
}

void expectBounds(const std::vector<float>& got, const std::vector<float>& want, int components, float tolerance,
                  const std::string& what) {
  for (int c = 0; c < components; ++c) {
    float gotMin = INFINITY, gotMax = -INFINITY, wantMin = INFINITY, wantMax = -INFINITY;
    for (size_t i = size_t(c); i < got.size(); i += size_t(components)) gotMin = std::min(gotMin, got[i]), gotMax = std::max(gotMax, got[i]);
    for (size_t i = size_t(c); i < want.size(); i += size_t(components)) wantMin = std::min(wantMin, want[i]), wantMax = std::max(wantMax, want[i]);
    EXPECT_NEAR(gotMin, wantMin, tolerance) << what << " component " << c;
    EXPECT_NEAR(gotMax, wantMax, tolerance) << what << " component " << c;
  }
}

TEST(DracoInput, DecodesAsTheAccessorsDescribe) {
  const Primitive source = sourcePrimitive();
  ASSERT_FALSE(source.positions.empty());
  DracoAsset d = dracoAsset(source);
  ASSERT_GT(d.points, 0u);
  Result<Scene> scene = readGltf(d.asset.writeGlb("draco_in_decode"));
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->primitives.size(), 1u);
  const Primitive& p = scene->primitives[0];
  EXPECT_EQ(p.vertexCount(), d.points);
  EXPECT_EQ(p.triangleCount(), source.triangleCount());
  EXPECT_EQ(p.triangleCount(), d.triangles);
  ASSERT_EQ(p.attributes.size(), source.attributes.size());
  expectBounds(p.positions, source.positions, 3, 1e-3f, "POSITION");
  for (const VertexAttribute& want : source.attributes) {
    const VertexAttribute* got = p.findAttribute(want.name);
    ASSERT_NE(got, nullptr) << want.name;
    EXPECT_EQ(got->sourceType, want.sourceType) << want.name;
    EXPECT_EQ(got->normalized, want.normalized) << want.name;
    EXPECT_EQ(got->components, want.components) << want.name;
    EXPECT_EQ(got->values.size(), size_t(d.points) * size_t(want.components)) << want.name;
  }
  // The normalized bytes come back exactly, as k / 255.
  const VertexAttribute* color = p.findAttribute("COLOR_0");
  ASSERT_NE(color, nullptr);
  for (float x : color->values) EXPECT_FLOAT_EQ(x * 255.0f, std::round(x * 255.0f));
  expectBounds(color->values, source.findAttribute("COLOR_0")->values, 4, 1e-6f, "COLOR_0");

  // An accessor that calls the same Draco bytes FLOAT gets their normalized values.
  TestAsset floats = d.asset;
  floats.doc["accessors"][floats.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"].get<size_t>()] =
      Json{{"componentType", 5126}, {"count", d.points}, {"type", "VEC4"}};
  Result<Scene> asFloat = readGltf(floats.writeGlb("draco_in_color_float"));
  ASSERT_TRUE(asFloat) << asFloat.status().message();
  const VertexAttribute* floatColor = asFloat->primitives[0].findAttribute("COLOR_0");
  ASSERT_NE(floatColor, nullptr);
  EXPECT_EQ(floatColor->sourceType, ComponentType::Float);
  EXPECT_EQ(floatColor->values, color->values);
}

// A Draco primitive's accessors have no bufferView, but they are filled from
// the Draco data, not with zeros: however large their count, the zero-fill cap
// is not theirs. Another primitive reading such an accessor as zeros still is.
TEST(DracoInput, HugeDracoAccessorsAreNotZeroFilled) {
  DracoAsset d = dracoAsset(sourcePrimitive());
  ASSERT_GT(d.points, 0u);
  Json& primitive = d.asset.doc["meshes"][0]["primitives"][0];
  const size_t position = primitive["attributes"]["POSITION"].get<size_t>();
  d.asset.doc["accessors"][position]["count"] = 6000000;  // 18 M values, past the 2^24 cap
  d.asset.doc["accessors"][primitive["indices"].get<size_t>()]["count"] = 36000000;
  Result<Scene> scene = readGltf(d.asset.writeGlb("draco_in_huge_accessors"));
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->primitives.size(), 1u);
  EXPECT_EQ(scene->primitives[0].vertexCount(), d.points) << "Draco's point count wins over the accessor's";
  const auto said = std::find_if(scene->warnings.begin(), scene->warnings.end(),
                                 [](const std::string& w) { return w.find("says 6000000 elements") != std::string::npos; });
  EXPECT_NE(said, scene->warnings.end());

  TestAsset shared = d.asset;
  shared.addPrimitive({{"attributes", {{"POSITION", position}}}});
  const std::string path = shared.writeGlb("draco_in_huge_shared");
  Result<Scene> refused = readGltf(path);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().code(), StatusCode::LimitExceeded);
  const std::string& message = refused.status().message();
  EXPECT_NE(message.find("mesh 0 primitive 1"), std::string::npos) << message;
  EXPECT_NE(message.find("accessor " + std::to_string(position) + " has no bufferView"), std::string::npos) << message;
  EXPECT_NE(message.find(std::to_string(kMaxZeroFilledAccessorValues)), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(DracoInput, ConvertsAndLosesTheExtensionAndTheDracoBytes) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  DracoAsset d = dracoAsset(sourcePrimitive());
  ASSERT_FALSE(d.draco.empty());
  const std::string input = d.asset.writeGlb("draco_in_convert");
  for (const char* fallback : {"base", "none"}) {
    SCOPED_TRACE(fallback);
    const std::string out = test::tempPath(std::string("draco_in_convert_") + fallback + ".glb");
    const test::CommandResult converted =
        test::runCommand(test::pwmeshTool() + " convert --quiet --fallback " + fallback + " " + q(input) + " " + q(out));
    ASSERT_EQ(converted.exitCode, 0) << converted.output;
    Result<std::vector<uint8_t>> glb = readFileBytes(out, size_t(1) << 30);
    ASSERT_TRUE(glb) << glb.status().message();
    const Json doc = glbJson(*glb);
    EXPECT_EQ(doc.dump().find(kDraco), std::string::npos) << doc.dump();
    EXPECT_FALSE(contains(*glb, d.draco)) << "the Draco bytes are still in the output";
    const test::CommandResult validation = test::validateGltf(out);
    EXPECT_EQ(validation.exitCode, 0) << validation.output;
    const test::CommandResult verified = test::runCommand(test::pwmeshTool() + " verify " + q(input) + " " + q(out));
    EXPECT_EQ(verified.exitCode, 0) << verified.output;
    Result<Scene> written = readGltf(out);
    ASSERT_TRUE(written) << written.status().message();
    const Json& ext = written->gltf->document["meshes"][0]["primitives"][0]["extensions"][kProgressiveExtension];
    EXPECT_EQ(ext["levels"].back()["triangleCount"].get<uint32_t>(), d.triangles);
  }
}

// draco_transcoder (Debian's `draco` package, in scripts/setup.sh) writes the
// Draco files a user would have; the converter must take them like any glTF.
TEST(DracoInput, TranscodedAssetsConvertValidateAndVerify) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  ASSERT_EQ(test::runCommand("command -v draco_transcoder").exitCode, 0) << "draco_transcoder is missing; run scripts/setup.sh";
  std::vector<std::pair<std::string, std::string>> assets = {{"BoxTextured", test::samplePath("BoxTextured.glb")}};
  if (const std::string duck = test::sharedModel("Duck.glb"); !duck.empty()) assets.push_back({"Duck", duck});
  for (const auto& [name, path] : assets) {
    SCOPED_TRACE(name);
    const std::string draco = test::tempPath("draco_in_" + name + "_draco.glb");
    const std::string out = test::tempPath("draco_in_" + name + "_out.glb");
    const test::CommandResult transcoded =
        test::runCommand("draco_transcoder -qp 14 -qt 12 -qn 10 -i " + q(path) + " -o " + q(draco));
    ASSERT_EQ(transcoded.exitCode, 0) << transcoded.output;
    Result<Scene> plain = readScene(path);
    Result<Scene> compressed = readScene(draco);
    ASSERT_TRUE(plain) << plain.status().message();
    ASSERT_TRUE(compressed) << compressed.status().message();
    ASSERT_EQ(compressed->primitives.size(), plain->primitives.size());
    EXPECT_EQ(compressed->gltf->document["extensionsRequired"], Json::array({kDraco}));

    const test::CommandResult converted = test::runCommand(test::pwmeshTool() + " convert --json " + q(draco) + " " + q(out));
    ASSERT_EQ(converted.exitCode, 0) << converted.output;
    const Json report = Json::parse(converted.output);
    ASSERT_EQ(report["primitives"].size(), plain->primitives.size());
    for (size_t i = 0; i < plain->primitives.size(); ++i) {
      EXPECT_EQ(report["primitives"][i]["triangles"].get<uint32_t>(), plain->primitives[i].triangleCount());
      EXPECT_EQ(report["primitives"][i]["levels"].back()["vertices"].get<uint32_t>(), compressed->primitives[i].vertexCount());
    }
    std::printf("[ figures  ] %s: Draco input %zu bytes -> %zu bytes\n", name.c_str(), report["inputBytes"].get<size_t>(),
                report["outputBytes"].get<size_t>());
    Result<std::vector<uint8_t>> glb = readFileBytes(out, size_t(1) << 30);
    ASSERT_TRUE(glb);
    EXPECT_EQ(glbJson(*glb).dump().find(kDraco), std::string::npos);
    const test::CommandResult validation = test::validateGltf(out);
    EXPECT_EQ(validation.exitCode, 0) << validation.output;
    const test::CommandResult verified = test::runCommand(test::pwmeshTool() + " verify " + q(draco) + " " + q(out));
    EXPECT_EQ(verified.exitCode, 0) << verified.output;
  }
}

// A Draco primitive the converter does not take (here POINTS) keeps its
// extension and its Draco bytes, re-pointed; the image behind it survives.
TEST(DracoInput, PassedThroughDracoPrimitiveKeepsItsBytesAndIndicesStayRight) {
  const Primitive source = sourcePrimitive();
  DracoAsset d;
  Primitive positionsOnly = source;  // other Draco bytes than the triangle primitive's
  positionsOnly.attributes.clear();
  addDracoPrimitive(d, positionsOnly, /*mode=*/0);
  const std::vector<uint8_t> pointBytes(d.asset.bin.begin(), d.asset.bin.end());
  addDracoPrimitive(d, source, /*mode=*/4);
  d.asset.requireExtension(kDraco);
  const std::vector<uint8_t> png = test::fakePng(7);
  d.asset.doc["images"] = Json::array({{{"bufferView", d.asset.addView(d.asset.addBytes(png), png.size())}, {"mimeType", "image/png"}}});

  Result<Scene> scene = readGltf(d.asset.writeGlb("draco_in_mixed"));
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->primitives.size(), 1u);
  ASSERT_EQ(scene->gltf->passedThrough.size(), 1u);
  Result<ConvertResult> converted = convertScene(*scene);
  ASSERT_TRUE(converted) << converted.status().message();
  const std::string out = test::tempPath("draco_in_mixed_out.glb");
  ASSERT_TRUE(writeFileBytes(out, converted->glb).isOk());
  Result<Scene> written = readGltf(out);
  ASSERT_TRUE(written) << written.status().message();
  const GltfSource& o = *written->gltf;
  EXPECT_NE(std::find(o.document["extensionsRequired"].begin(), o.document["extensionsRequired"].end(), kDraco),
            o.document["extensionsRequired"].end());
  const Json& points = o.document["meshes"][0]["primitives"][0];
  ASSERT_TRUE(points["extensions"].contains(kDraco));
  const Json& view = o.document["bufferViews"][points["extensions"][kDraco]["bufferView"].get<size_t>()];
  const size_t offset = view.value("byteOffset", size_t(0)), length = view["byteLength"].get<size_t>();
  ASSERT_EQ(length, pointBytes.size());
  EXPECT_TRUE(std::equal(pointBytes.begin(), pointBytes.end(), o.buffers[0].begin() + std::ptrdiff_t(offset)));
  EXPECT_FALSE(o.document["meshes"][0]["primitives"][1].contains("extensions") &&
               o.document["meshes"][0]["primitives"][1]["extensions"].contains(kDraco));
  EXPECT_FALSE(contains(o.buffers[0], d.draco)) << "the re-encoded primitive's Draco bytes are still there";
  ASSERT_EQ(o.images.size(), 1u);
  EXPECT_EQ(o.images[0].bytes, png);
  const test::CommandResult verified = test::runCommand(test::pwmeshTool() + " verify " + q(scene->sourcePath) + " " + q(out));
  EXPECT_EQ(verified.exitCode, 0) << verified.output;
}

void expectCleanError(const TestAsset& asset, const std::string& name, const std::string& expected) {
  const std::string path = asset.writeGlb(name);
  Result<Scene> scene = readGltf(path);
  ASSERT_FALSE(scene) << name << " was read";
  const std::string& message = scene.status().message();
  EXPECT_EQ(message.rfind(path + ": mesh 0 primitive 0: " + kDraco, 0), 0u) << message;
  EXPECT_NE(message.find(expected), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(DracoInput, BrokenDracoDataIsAClearError) {
  const DracoAsset d = dracoAsset(sourcePrimitive());
  ASSERT_FALSE(d.draco.empty());
  const size_t at = d.asset.doc["bufferViews"][0].value("byteOffset", size_t(0));
  const size_t length = d.draco.size();

  TestAsset zeros = d.asset;
  std::fill(zeros.bin.begin() + std::ptrdiff_t(at), zeros.bin.begin() + std::ptrdiff_t(at + length), uint8_t(0));
  expectCleanError(zeros, "draco_in_zeros", "not a Draco bitstream");

  TestAsset truncated = d.asset;
  truncated.doc["bufferViews"][0]["byteLength"] = length / 2;
  expectCleanError(truncated, "draco_in_truncated", "Draco cannot decode it");

  TestAsset missingId = d.asset;
  missingId.doc["meshes"][0]["primitives"][0]["extensions"][kDraco]["attributes"]["NORMAL"] = 42;
  expectCleanError(missingId, "draco_in_missing_id", "no attribute with id 42 (NORMAL)");

  TestAsset wrongType = d.asset;
  wrongType.doc["accessors"][wrongType.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].get<size_t>()]["type"] = "VEC4";
  expectCleanError(wrongType, "draco_in_wrong_type", "NORMAL: the Draco attribute has 3 components but the accessor is VEC4");

  TestAsset narrow = d.asset;  // COLOR_0 codes are bytes; a signed byte accessor cannot hold 128..255
  narrow.doc["accessors"][narrow.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"].get<size_t>()]["componentType"] = 5120;
  expectCleanError(narrow, "draco_in_narrow", "outside the accessor's componentType");

  // Damage anywhere in the bitstream: an error or some mesh, never a crash
  // (the ASan build runs this too).
  for (size_t k = 0; k < 24; ++k) {
    TestAsset flipped = d.asset;
    const size_t byte = at + (k * 7919) % length;
    flipped.bin[byte] = uint8_t(flipped.bin[byte] ^ (0x5A + k));
    const std::string path = flipped.writeGlb("draco_in_flipped");
    Result<Scene> scene = readGltf(path);
    if (!scene) {
      EXPECT_EQ(scene.status().message().rfind(path + ": ", 0), 0u) << scene.status().message();
      EXPECT_EQ(scene.status().message().find('\n'), std::string::npos);
    } else {
      for (const Primitive& p : scene->primitives)
        for (uint32_t i : p.indices) ASSERT_LT(i, p.vertexCount());
    }
  }
}

}  // namespace
}  // namespace pwmesh
