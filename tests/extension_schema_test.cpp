// The extension's JSON schema and validity rules, checked by
// scripts/validate_extension_schema.mjs (ajv, draft 2020-12, from tools/node):
// the spec's example must pass, hand-made invalid extension objects must not.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "node_tools.h"
#include "pwmesh/codec/format.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kExtension = "EXT_mesh_progressive_wavelet";

std::string examplePath() {
  return test::sourceDir() + "/extension-spec/EXT_mesh_progressive_wavelet/examples/example.gltf.json";
}

using ScriptRun = test::CommandResult;

// Runs the validator on `files`; `options` go first (e.g. "--rules").
ScriptRun validate(const std::vector<std::string>& files, const std::string& options = "") {
  std::string command = "node " + test::shellQuote(test::sourceDir() + "/scripts/validate_extension_schema.mjs") + " " + options;
  for (const std::string& f : files) command += " " + test::shellQuote(f);
  return test::runCommand(command);
}

// The validator's lines about one file (each starts with "FILE:").
std::string linesAbout(const std::string& output, const std::string& path) {
  std::stringstream in(output);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(path + ":", 0) == 0) out += line + "\n";
  return out;
}

json readExample() {
  std::ifstream in(examplePath());
  return json::parse(in);
}

std::string writeJson(const std::string& name, const json& doc) {
  const std::string path = test::tempPath(name);
  std::ofstream(path) << doc.dump(2);
  return path;
}

json& extensionOf(json& doc) { return doc["meshes"][0]["primitives"][0]["extensions"][kExtension]; }

// A GLB with `doc` as its JSON chunk and `bin` (zero-padded to the buffer's
// length) as its BIN chunk.
std::string writeGlb(const std::string& name, json doc, std::vector<uint8_t> bin = {}) {
  const uint32_t binLength = doc["buffers"][0]["byteLength"].get<uint32_t>();
  doc["buffers"][0].erase("uri");
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  bin.resize(binLength, 0);
  bin.resize((binLength + 3u) & ~3u, 0);
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  u32(0x46546C67u);  // "glTF"
  u32(2);
  u32(static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  u32(static_cast<uint32_t>(bin.size()));
  u32(0x004E4942u);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  const std::string path = test::tempPath(name);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  return path;
}

// The stream header the example's levels describe, written by the loader's own
// header writer, so the script's reading of Appendix A.3 is checked against it.
codec::StreamHeader exampleHeader(const json& ext) {
  codec::StreamHeader h;
  for (const json& level : ext["levels"]) {
    codec::LevelEntry e;
    e.vertexCount = e.wedgeCount = level["vertexCount"].get<uint32_t>();
    e.triangleCount = level["triangleCount"].get<uint32_t>();
    e.byteLength = level["byteLength"].get<uint32_t>();
    h.levels.push_back(e);
  }
  codec::AttributeDescriptor normal;
  normal.name = "NORMAL";
  normal.kind = codec::AttributeKind::Octahedral;
  normal.components = 3;
  normal.bits = 10;
  h.attributes.push_back(normal);
  return h;
}

// The example's buffer with `header` at level 0's byte offset. The base
// payload is sized so that level 0 has the byteLength the header promises.
std::vector<uint8_t> bufferWithHeader(const json& doc, codec::StreamHeader header) {
  const uint32_t offset = doc["bufferViews"][3]["byteOffset"].get<uint32_t>();
  const uint32_t level0 = header.levels[0].byteLength;
  (void)codec::writeStreamHeader(header, 0);  // measures the header
  std::vector<uint8_t> bytes = codec::writeStreamHeader(header, level0 - header.headerBytes);
  EXPECT_EQ(header.levels[0].byteLength, level0);
  std::vector<uint8_t> bin(offset, 0);
  bin.insert(bin.end(), bytes.begin(), bytes.end());
  return bin;
}

class ExtensionSchema : public ::testing::Test {
 protected:
  void SetUp() override {
    // Not a skip: without these the spec is untested. scripts/setup.sh installs them.
    ASSERT_TRUE(test::nodeToolsInstalled());
    ASSERT_TRUE(fs::exists(test::sourceDir() + "/tools/node/node_modules/ajv/package.json"))
        << "ajv is missing from tools/node/node_modules: run scripts/setup.sh (npm ci in tools/node)";
    ASSERT_TRUE(fs::exists(examplePath()));
  }
};

TEST_F(ExtensionSchema, ExampleIsValid) {
  const ScriptRun run = validate({examplePath()});
  EXPECT_EQ(run.exitCode, 0) << run.output;
  EXPECT_NE(run.output.find("1 EXT_mesh_progressive_wavelet object(s) valid"), std::string::npos) << run.output;
}

TEST_F(ExtensionSchema, ExampleFollowsTheValidityRules) {
  const ScriptRun run = validate({examplePath()}, "--rules");
  EXPECT_EQ(run.exitCode, 0) << run.output;
}

TEST_F(ExtensionSchema, ExampleInsideAGlbIsValid) {
  const std::string glb = writeGlb("example.glb", readExample());
  const ScriptRun run = validate({glb});
  EXPECT_EQ(run.exitCode, 0) << run.output;
  // With --rules the BIN chunk is read: zeros are not a stream header.
  const ScriptRun rules = validate({glb}, "--rules");
  EXPECT_EQ(rules.exitCode, 1) << rules.output;
  EXPECT_NE(rules.output.find("PWMW"), std::string::npos) << rules.output;
}

TEST_F(ExtensionSchema, StreamHeaderMustAgreeWithTheJson) {
  const json doc = readExample();
  const codec::StreamHeader header = exampleHeader(doc["meshes"][0]["primitives"][0]["extensions"][kExtension]);
  const ScriptRun good = validate({writeGlb("with_header.glb", doc, bufferWithHeader(doc, header))}, "--rules");
  EXPECT_EQ(good.exitCode, 0) << good.output;

  struct Case {
    const char* name;
    void (*breakIt)(codec::StreamHeader& h);
    std::string expected;
  };
  const Case cases[] = {
      {"header_length", [](codec::StreamHeader& h) { h.levels[1].byteLength += 1; },
       "levels[1].byteLength is 120, the stream header says 121"},
      {"header_name", [](codec::StreamHeader& h) { h.attributes[0].name = "TEXCOORD_0"; }, "attribute table"},
      {"header_levels", [](codec::StreamHeader& h) { h.levels.pop_back(); }, "3 levels in the JSON, 2 in the stream header"},
      {"header_type",
       [](codec::StreamHeader& h) {
         h.attributes[0].componentType = 5123;
         h.attributes[0].normalized = true;
       },
       "does not match the stream's descriptor"},
      {"header_version", [](codec::StreamHeader& h) { h.versionMajor = codec::kVersionMajor + 1; },
       "the stream is version " + std::to_string(codec::kVersionMajor + 1)},
  };
  std::vector<std::string> paths;
  for (const Case& c : cases) {
    codec::StreamHeader broken = header;
    c.breakIt(broken);
    paths.push_back(writeGlb(std::string(c.name) + ".glb", doc, bufferWithHeader(doc, broken)));
  }
  const ScriptRun bad = validate(paths, "--rules");
  EXPECT_EQ(bad.exitCode, 1) << bad.output;
  for (size_t i = 0; i < paths.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    EXPECT_NE(linesAbout(bad.output, paths[i]).find(cases[i].expected), std::string::npos) << bad.output;
  }
}

// DISABLED: fails on the merged tree; see the issue note.
TEST_F(ExtensionSchema, InvalidExtensionObjectsAreRejected) {
  struct Case {
    const char* name;
    void (*breakIt)(json& ext);
    const char* expected;  // a fragment of the validator's message
  };
  const Case cases[] = {
      {"missing levels", [](json& e) { e.erase("levels"); }, "levels"},
      {"empty levels", [](json& e) { e["levels"] = json::array(); }, "levels"},
      {"negative error", [](json& e) { e["levels"][1]["error"] = -0.5; }, "/levels/1/error"},
      {"empty attributes", [](json& e) { e["attributes"] = json::object(); }, "/attributes"},
      {"attributes without POSITION", [](json& e) { e["attributes"].erase("POSITION"); }, "POSITION"},
      {"negative accessor", [](json& e) { e["attributes"]["NORMAL"] = -1; }, "/attributes/NORMAL"},
      {"level without bufferView", [](json& e) { e["levels"][0].erase("bufferView"); }, "bufferView"},
      {"version 0", [](json& e) { e["version"] = 0; }, "/version"},
      {"fractional vertexCount", [](json& e) { e["levels"][2]["vertexCount"] = 1.5; }, "/levels/2/vertexCount"},
      {"not an object", [](json& e) { e = json::array(); }, "must be object"},
  };
  // One run over every file: each must be reported on its own, by name.
  std::vector<std::string> paths;
  for (const Case& c : cases) {
    json doc = readExample();
    c.breakIt(extensionOf(doc));
    paths.push_back(writeJson(std::string("invalid_") + c.name + ".gltf", doc));
  }
  const ScriptRun run = validate(paths);
  EXPECT_EQ(run.exitCode, 1) << run.output;
  for (size_t i = 0; i < paths.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    const std::string lines = linesAbout(run.output, paths[i]);
    EXPECT_NE(lines.find(cases[i].expected), std::string::npos) << run.output;
    EXPECT_EQ(lines.find("object(s) valid"), std::string::npos) << lines;
  }
}

// Documents that pass the schema but break a validity rule of the spec.
TEST_F(ExtensionSchema, RuleViolationsAreRejectedWithRules) {
  struct Case {
    const char* name;
    void (*breakIt)(json& doc);
    const char* expected;
  };
  const Case cases[] = {
      {"levels not contiguous", [](json& d) { d["bufferViews"][4]["byteOffset"] = 560; }, "does not start where"},
      {"byteLength differs from the bufferView",
       [](json& d) { d["meshes"][0]["primitives"][0]["extensions"][kExtension]["levels"][1]["byteLength"] = 121; },
       "differs from bufferView"},
      {"levels not at the end of the buffer", [](json& d) { d["buffers"][0]["byteLength"] = 2000; }, "not at its end"},
      {"fallback after the levels", [](json& d) { d["bufferViews"][2]["byteOffset"] = 1078; d["buffers"][0]["byteLength"] = 1222; },
       "extends past the start"},
      {"not in extensionsUsed", [](json& d) { d.erase("extensionsUsed"); }, "extensionsUsed"},
      {"no fallback but not required",
       [](json& d) {
         for (json& a : d["accessors"]) a.erase("bufferView");
         for (json& a : d["accessors"]) a["count"] = 162;
         d["accessors"][2]["count"] = 960;
       },
       "extensionsRequired"},
      {"mixed fallback", [](json& d) { d["accessors"][1].erase("bufferView"); }, "all or none"},
      {"counts match no level", [](json& d) { d["accessors"][0]["count"] = 13; d["accessors"][1]["count"] = 13; }, "vertexCount of"},
      {"attribute missing from the extension",
       [](json& d) { d["meshes"][0]["primitives"][0]["extensions"][kExtension]["attributes"].erase("NORMAL"); }, "NORMAL"},
      {"wrong accessor", [](json& d) { d["meshes"][0]["primitives"][0]["extensions"][kExtension]["attributes"]["NORMAL"] = 2; },
       "the primitive uses 1"},
      {"triangle strips", [](json& d) { d["meshes"][0]["primitives"][0]["mode"] = 5; }, "mode"},
      {"last error not zero", [](json& d) { d["meshes"][0]["primitives"][0]["extensions"][kExtension]["levels"][2]["error"] = 0.01; },
       "must be 0"},
      {"levels out of order",
       [](json& d) { std::swap(d["meshes"][0]["primitives"][0]["extensions"][kExtension]["levels"][0]["vertexCount"],
                               d["meshes"][0]["primitives"][0]["extensions"][kExtension]["levels"][1]["vertexCount"]); },
       "does not increase"},
  };
  std::vector<std::string> paths;
  for (const Case& c : cases) {
    json doc = readExample();
    c.breakIt(doc);
    paths.push_back(writeJson(std::string("rules_") + c.name + ".gltf", doc));
  }
  const ScriptRun withRules = validate(paths, "--rules");
  EXPECT_EQ(withRules.exitCode, 1) << withRules.output;
  for (size_t i = 0; i < paths.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    const std::string lines = linesAbout(withRules.output, paths[i]);
    EXPECT_NE(lines.find(cases[i].expected), std::string::npos) << withRules.output;
    EXPECT_EQ(lines.find("object(s) valid"), std::string::npos) << lines;
  }
  // The schema alone cannot see layout rules: the same kind of document passes without --rules.
  json doc = readExample();
  doc["buffers"][0]["byteLength"] = 2000;
  const ScriptRun schemaOnly = validate({writeJson("rules_schema_only.gltf", doc)});
  EXPECT_EQ(schemaOnly.exitCode, 0) << schemaOnly.output;
}

TEST_F(ExtensionSchema, OneBufferPerLevelIsAValidLayout) {
  json doc = readExample();
  doc["buffers"][0]["byteLength"] = 408;
  for (int k = 0; k < 3; ++k) {
    json& view = doc["bufferViews"][3 + k];
    doc["buffers"].push_back({{"uri", "example.level" + std::to_string(k) + ".bin"}, {"byteLength", view["byteLength"]}});
    view["buffer"] = 1 + k;
    view["byteOffset"] = 0;
  }
  const ScriptRun run = validate({writeJson("split_levels.gltf", doc)}, "--rules");
  EXPECT_EQ(run.exitCode, 0) << run.output;
}

TEST_F(ExtensionSchema, EveryFileIsChecked) {
  json bad = readExample();
  extensionOf(bad)["levels"][0]["error"] = -1;
  const ScriptRun run = validate({examplePath(), writeJson("second_bad.gltf", bad)});
  EXPECT_EQ(run.exitCode, 1) << run.output;
  EXPECT_NE(run.output.find("second_bad.gltf"), std::string::npos) << run.output;
}

TEST_F(ExtensionSchema, FilesWithoutTheExtensionOrUnreadableFail) {
  json plain = readExample();
  plain["meshes"][0]["primitives"][0].erase("extensions");
  const std::string path = writeJson("plain.gltf", plain);
  EXPECT_EQ(validate({path}).exitCode, 1);
  EXPECT_EQ(validate({path}, "--allow-none").exitCode, 0);

  const std::string notJson = test::tempPath("not_json.gltf");
  std::ofstream(notJson) << "this is not JSON";
  const ScriptRun garbage = validate({notJson});
  EXPECT_EQ(garbage.exitCode, 2) << garbage.output;
  EXPECT_NE(garbage.output.find("not_json.gltf"), std::string::npos) << garbage.output;

  const std::string truncatedGlb = test::tempPath("truncated.glb");
  std::ofstream(truncatedGlb, std::ios::binary) << "glTF\x02";
  EXPECT_EQ(validate({truncatedGlb}).exitCode, 2);
  EXPECT_EQ(validate({test::tempPath("does_not_exist.gltf")}).exitCode, 2);
}

}  // namespace
}  // namespace pwmesh
