// What pwmesh convert writes, checked with the tools users open it with:
//   * every fallback mode: glTF-Validator (0 errors, no warning the input did
//     not have), `pwmesh verify`, glTF-Transform and three.js's GLTFLoader;
//   * --fallback none files through `pwmesh info`, `decode` and `verify`;
//   * --split-levels: one .bin per level, valid, verified, decodable at every
//     level by `pwmesh decode` and by the loader library and sample;
//   * seams: at every level, the mesh a viewer draws (glTF vertices welded by
//     position) has no more open edges than the codec's own topology;
//   * the command line: --quiet, the progress bar, exit codes in --help.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "glb_test_helpers.h"
#include "node_tools.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/converted_check.h"
#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/loader.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Asset = test::ConversionAsset;
using test::kSanitized;
using test::safeName;

std::string tool() { return test::pwmeshTool(); }
std::string q(const std::string& s) { return test::shellQuote(s); }

test::CommandResult pwmesh(const std::string& arguments) { return test::runCommand(tool() + " " + arguments); }

// The warning codes glTF-Validator reports ("  warning CODE /pointer: ...").
std::multiset<std::string> validatorWarnings(const std::string& output) {
  std::multiset<std::string> codes;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string severity, code;
    if (words >> severity >> code && severity == "warning") codes.insert(code);
  }
  return codes;
}

// 0 errors, and no warning code the input itself does not have.
void expectValid(const std::string& output, const std::string& input) {
  const test::CommandResult result = test::validateGltf(output);
  EXPECT_EQ(result.exitCode, 0) << result.output;
  static std::map<std::string, std::multiset<std::string>> inputWarnings;
  if (!inputWarnings.count(input))
    inputWarnings[input] = fs::path(input).extension() == ".obj" ? std::multiset<std::string>{}
                                                                 : validatorWarnings(test::validateGltf(input).output);
  const std::multiset<std::string>& before = inputWarnings[input];
  for (const std::string& code : validatorWarnings(result.output))
    EXPECT_TRUE(before.count(code)) << "warning " << code << " is ours:\n" << result.output;
}

// A loader's "error" member: its message, or "" when it had none (null).
std::string errorOf(const json& loader) {
  return loader.contains("error") && loader["error"].is_string() ? loader["error"].get<std::string>() : "";
}

json jsLoaders(const std::string& file) {
  const test::CommandResult r =
      test::runCommand("node " + q(test::sourceDir() + "/scripts/load_in_js_loaders.mjs") + " " + q(file) + " 2>/dev/null");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  const json j = json::parse(r.output, nullptr, false);
  EXPECT_TRUE(j.is_object()) << r.output;
  return j.is_object() ? j : json::object();
}

// Why glTF-Transform refuses the input itself ("" if it reads it, and for OBJ).
std::string inputTransformError(const std::string& input) {
  static std::map<std::string, std::string> errors;
  if (!errors.count(input))
    errors[input] = fs::path(input).extension() == ".obj" ? "" : errorOf(jsLoaders(input)["gltfTransform"]);
  return errors[input];
}

// glTF vertices of the fallback accessors, summed over the primitives: what a
// viewer without the extension reads.
uint64_t fallbackVertices(const std::vector<uint8_t>& glb) {
  Result<GlbChunks> chunks = parseGlb(glb.data(), glb.size());
  if (!chunks) return 0;
  const json doc = json::parse(chunks->json);
  uint64_t total = 0;
  for (const json& mesh : doc["meshes"])
    for (const json& primitive : mesh["primitives"])
      if (primitive["attributes"].contains("POSITION"))
        total += doc["accessors"][primitive["attributes"]["POSITION"].get<size_t>()]["count"].get<uint64_t>();
  return total;
}

class ConvertOutputs : public ::testing::TestWithParam<const char*> {};

TEST_P(ConvertOutputs, ValidVerifiedAndReadByOtherLoaders) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  const std::string mode = GetParam();
  for (const Asset& asset : test::conversionAssets()) {
    SCOPED_TRACE(asset.name + " --fallback " + mode);
    const std::string out = test::tempPath("outputs_" + safeName(asset.name) + "_" + mode + ".glb");
    const test::CommandResult converted = pwmesh("convert --quiet " + q(asset.path) + " " + q(out) + " --fallback " + mode);
    ASSERT_EQ(converted.exitCode, 0) << converted.output;
    expectValid(out, asset.path);
    const test::CommandResult verified = pwmesh("verify " + q(asset.path) + " " + q(out));
    EXPECT_EQ(verified.exitCode, 0) << verified.output;

    Result<std::vector<uint8_t>> glb = readFileBytes(out, 1u << 30);
    ASSERT_TRUE(glb) << glb.status().message();
    const bool progressive = json::parse(parseGlb(glb->data(), glb->size())->json).contains("extensionsUsed");
    const json loaders = jsLoaders(out);
    const json& transform = loaders["gltfTransform"];
    const json& three = loaders["three"];
    // glTF-Transform without its extension packages refuses any required
    // extension; when the input already needs one (SheenCloth:
    // KHR_texture_transform), the output must fail the same way, not worse.
    const std::string inputRefusal = inputTransformError(asset.path);
    if (!inputRefusal.empty()) {
      EXPECT_EQ(errorOf(transform), inputRefusal) << transform;
    }
    if (mode == "none" && progressive) {
      // The extension is required: a loader without it must refuse the file,
      // as glTF-Transform does, naming the extension.
      EXPECT_FALSE(transform.value("ok", true)) << transform;
      if (inputRefusal.empty()) {
        EXPECT_NE(errorOf(transform).find(kProgressiveExtension), std::string::npos) << transform;
      }
      // three.js only warns about an unknown required extension and reads the
      // accessors, which have no bufferView, as zeros: no error, nothing to see.
      EXPECT_TRUE(three.value("ok", false)) << three;
      EXPECT_NE(three["warnings"].dump().find("Unknown extension"), std::string::npos) << three;
      EXPECT_EQ(three.value("vertices", uint64_t(0)), fallbackVertices(*glb)) << three;
    } else {
      // The extension is optional: both read the fallback mesh.
      if (inputRefusal.empty()) {
        EXPECT_TRUE(transform.value("ok", false)) << transform;
        EXPECT_EQ(transform.value("vertices", uint64_t(0)), fallbackVertices(*glb)) << transform;
      }
      EXPECT_TRUE(three.value("ok", false)) << three;
      EXPECT_GE(three.value("meshes", 0), 1) << three;
      EXPECT_TRUE(three.value("nonZeroPositions", false)) << three;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fallbacks, ConvertOutputs, ::testing::Values("base", "full", "none"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

TEST(ConvertOutputs, NoneFallbackThroughInfoDecodeAndVerify) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  const std::string input = test::samplePath("Fox.glb");
  const std::string out = test::tempPath("outputs_none_fox.glb");
  const test::CommandResult converted = pwmesh("convert " + q(input) + " " + q(out) + " --fallback none --json");
  ASSERT_EQ(converted.exitCode, 0) << converted.output;
  const json report = json::parse(converted.output);
  const json& levels = report["primitives"][0]["levels"];

  const test::CommandResult info = pwmesh("info " + q(out) + " --json");
  ASSERT_EQ(info.exitCode, 0) << info.output;
  const json progressive = json::parse(info.output)["primitives"][0]["progressive"];
  EXPECT_EQ(progressive["fallback"], "none");
  ASSERT_EQ(progressive["levels"].size(), levels.size());
  for (size_t k = 0; k < levels.size(); ++k) {
    EXPECT_EQ(progressive["levels"][k]["vertices"], levels[k]["vertices"]);
    EXPECT_EQ(progressive["levels"][k]["bytes"], levels[k]["bytes"]);
  }
  const test::CommandResult text = pwmesh("info " + q(out));
  ASSERT_EQ(text.exitCode, 0) << text.output;
  EXPECT_NE(text.output.find("fallback none"), std::string::npos) << text.output;

  for (size_t k = 0; k < levels.size(); ++k) {
    const std::string lod = test::tempPath("outputs_none_fox_level" + std::to_string(k) + ".glb");
    const test::CommandResult decoded = pwmesh("decode " + q(out) + " " + q(lod) + " --level " + std::to_string(k));
    ASSERT_EQ(decoded.exitCode, 0) << decoded.output;
    Result<Scene> plain = readGltf(lod);
    ASSERT_TRUE(plain) << plain.status().message();
    ASSERT_EQ(plain->primitives.size(), 1u);
    EXPECT_EQ(plain->primitives[0].vertexCount(), levels[k]["vertices"].get<uint32_t>()) << "level " << k;
    EXPECT_EQ(plain->primitives[0].triangleCount(), levels[k]["triangles"].get<uint32_t>()) << "level " << k;
    if (k == 0 || k + 1 == levels.size()) {
      const test::CommandResult validation = test::validateGltf(lod);
      EXPECT_EQ(validation.exitCode, 0) << validation.output;
    }
  }

  const test::CommandResult verified = pwmesh("verify " + q(input) + " " + q(out));
  EXPECT_EQ(verified.exitCode, 0) << verified.output;
  EXPECT_NE(verified.output.find("matches"), std::string::npos) << verified.output;
  // Against another original, verify finds the difference (exit 3).
  const test::CommandResult wrong = pwmesh("verify " + q(test::samplePath("BoxTextured.glb")) + " " + q(out));
  EXPECT_EQ(wrong.exitCode, 3) << wrong.output;
}

TEST(ConvertOutputs, VerifyFindsAChangedDocument) {
  const std::string input = test::samplePath("Fox.glb");
  Result<Scene> original = readScene(input);
  ASSERT_TRUE(original) << original.status().message();
  Result<ConvertResult> converted = convertScene(*original);
  ASSERT_TRUE(converted) << converted.status().message();
  Result<Scene> good = test::readBackGlb(converted->glb, "outputs_verify_fox.glb");
  ASSERT_TRUE(good) << good.status().message();
  Result<ConvertedCheck> ok = checkConverted(*original, *good);
  ASSERT_TRUE(ok) << ok.status().message();
  ASSERT_EQ(ok->progressive.size(), 1u);
  EXPECT_GT(ok->progressive[0].levels, 1u);

  // A node renamed, an animation key moved, a level's declared count wrong: each is found.
  auto damaged = [&](auto&& change) {
    Scene copy = *good;
    auto source = std::make_shared<GltfSource>(*good->gltf);
    change(*source);
    copy.gltf = source;
    return checkConverted(*original, copy);
  };
  Result<ConvertedCheck> renamed = damaged([](GltfSource& s) { s.document["nodes"][0]["name"] = "renamed"; });
  EXPECT_FALSE(renamed);
  Result<ConvertedCheck> level = damaged([](GltfSource& s) {
    s.document["meshes"][0]["primitives"][0]["extensions"][kProgressiveExtension]["levels"][0]["vertexCount"] = 1;
  });
  EXPECT_FALSE(level);
  Result<ConvertedCheck> animation = damaged([](GltfSource& s) {
    const size_t accessor = s.document["animations"][0]["samplers"][0]["output"].get<size_t>();
    s.document["animations"][0]["samplers"][0]["output"] = accessor == 0 ? 1 : accessor - 1;
  });
  EXPECT_FALSE(animation);
}

// ---- --split-levels --------------------------------------------------------------

TEST(ConvertOutputs, SplitLevelsWritesOneValidFilePerLevel) {
  ASSERT_TRUE(test::nodeToolsInstalled());
  for (const Asset& asset : test::conversionAssets()) {
    SCOPED_TRACE(asset.name);
    const std::string dir = test::tempPath("split_" + safeName(asset.name));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string out = dir + "/model.glb";
    const test::CommandResult converted = pwmesh("convert " + q(asset.path) + " " + q(out) + " --split-levels --json");
    ASSERT_EQ(converted.exitCode, 0) << converted.output;
    const json report = json::parse(converted.output);

    // One buffer per level, each a file named for its primitive and level, and nothing else new.
    Result<std::vector<uint8_t>> glb = readFileBytes(out, 1u << 30);
    ASSERT_TRUE(glb);
    const json doc = json::parse(parseGlb(glb->data(), glb->size())->json);
    uint64_t total = glb->size();
    size_t levelFiles = 0;
    for (const json& p : report["primitives"])
      for (size_t k = 0; k < p["levels"].size(); ++k) {
        const std::string name = levelFileName("model", p["mesh"].get<int>(), p["primitive"].get<int>(), k);
        ASSERT_TRUE(fs::exists(dir + "/" + name)) << name;
        EXPECT_EQ(fs::file_size(dir + "/" + name), p["levels"][k]["bytes"].get<uint64_t>()) << name;
        const json& level = doc["meshes"][p["mesh"].get<size_t>()]["primitives"][p["primitive"].get<size_t>()]["extensions"]
                               [kProgressiveExtension]["levels"][k];
        const json& view = doc["bufferViews"][level["bufferView"].get<size_t>()];
        const json& buffer = doc["buffers"][view["buffer"].get<size_t>()];
        EXPECT_EQ(buffer["uri"], name);
        EXPECT_EQ(buffer["byteLength"], view["byteLength"]);
        EXPECT_EQ(view.value("byteOffset", 0), 0);
        total += fs::file_size(dir + "/" + name);
        ++levelFiles;
      }
    size_t filesInDir = 0;
    for (const auto& e : fs::directory_iterator(dir)) filesInDir += e.path().extension() == ".bin";
    EXPECT_EQ(filesInDir, levelFiles);
    EXPECT_EQ(report["outputBytes"].get<uint64_t>(), total);
    EXPECT_EQ(report["levelFiles"].size(), levelFiles);

    expectValid(out, asset.path);
    if (levelFiles > 0) {
      const test::CommandResult schema =
          test::runCommand("node " + q(test::sourceDir() + "/scripts/validate_extension_schema.mjs") + " " + q(out));
      EXPECT_EQ(schema.exitCode, 0) << schema.output;
    }
    const test::CommandResult verified = pwmesh("verify " + q(asset.path) + " " + q(out));
    EXPECT_EQ(verified.exitCode, 0) << verified.output;
    const json loaders = jsLoaders(out);
    if (inputTransformError(asset.path).empty()) {
      EXPECT_TRUE(loaders["gltfTransform"].value("ok", false)) << loaders;
    }
    EXPECT_TRUE(loaders["three"].value("ok", false)) << loaders;

    // Every level decodes with the loader library; pwmesh decode writes the first and the last.
    size_t maxLevels = 0;
    for (const json& p : report["primitives"]) maxLevels = std::max(maxLevels, p["levels"].size());
    for (size_t k : {size_t(0), maxLevels - 1}) {
      if (maxLevels == 0) break;
      const test::CommandResult decoded = pwmesh("decode " + q(out) + " " + q(dir + "/lod.glb") + " --level " + std::to_string(k));
      ASSERT_EQ(decoded.exitCode, 0) << decoded.output;
    }
    Result<ProgressiveAsset> opened = ProgressiveAsset::openFile(out);
    ASSERT_TRUE(opened) << opened.status().message();
    ASSERT_EQ(opened->primitives().size(), report["primitives"].size());
    for (size_t p = 0; p < opened->primitives().size(); ++p) {
      Result<ProgressiveMesh> mesh = opened->createMesh(p);
      ASSERT_TRUE(mesh) << mesh.status().message();
      for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
        EXPECT_FALSE(mesh->level(k).uri.empty());
        const Status st = mesh->decodeTo(k);
        ASSERT_TRUE(st.isOk()) << st.message();
        EXPECT_EQ(mesh->view().vertexCount, mesh->level(k).vertexCount);
      }
    }
  }
}

TEST(ConvertOutputs, SplitLevelsIsDeterministic) {
  std::vector<std::map<std::string, std::vector<uint8_t>>> runs;
  for (int run = 0; run < 2; ++run) {
    const std::string dir = test::tempPath("split_determinism_" + std::to_string(run));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const test::CommandResult r = pwmesh("convert --quiet " + q(test::samplePath("spot.obj")) + " " + q(dir + "/spot.glb") + " --split-levels");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::map<std::string, std::vector<uint8_t>> files;
    for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = *readFileBytes(e.path().string(), 1u << 30);
    runs.push_back(files);
  }
  EXPECT_GT(runs[0].size(), 2u);
  EXPECT_EQ(runs[0], runs[1]);
}

// ---- seams -----------------------------------------------------------------------

// A primitive's triangles with its glTF vertices welded by exact position: a
// seam that cracked would leave open edges here.
std::vector<uint32_t> drawnWelded(const GltfSource& source, const json& primitive) {
  Result<AccessorValues> positions = decodeAccessor(source, primitive["attributes"]["POSITION"].get<size_t>());
  Result<AccessorValues> indices = decodeAccessor(source, primitive["indices"].get<size_t>());
  EXPECT_TRUE(positions && indices);
  if (!positions || !indices) return {};
  std::map<std::array<double, 3>, uint32_t> ids;
  std::vector<uint32_t> out;
  for (double i : indices->values) {
    const size_t v = static_cast<size_t>(i);
    const std::array<double, 3> p = {positions->values[3 * v], positions->values[3 * v + 1], positions->values[3 * v + 2]};
    out.push_back(ids.emplace(p, uint32_t(ids.size())).first->second);
  }
  return out;
}

// Every level as a viewer gets it from `pwmesh decode --level K`.
TEST(ConvertOutputs, SeamsStayClosedAtEveryLevel) {
  std::vector<Asset> models = {{"BoxTextured.glb", test::samplePath("BoxTextured.glb")}, {"spot.obj", test::samplePath("spot.obj")}};
  for (const char* name : {"Duck.glb", "FlightHelmet/FlightHelmet.gltf"}) {
    const std::string path = test::sharedModel(name);
    if (!path.empty() && !(kSanitized && std::string(name).find("Flight") == 0)) models.push_back({name, path});
  }
  for (const Asset& asset : models) {
    SCOPED_TRACE(asset.name);
    Result<Scene> scene = readScene(asset.path);
    ASSERT_TRUE(scene) << scene.status().message();
    Result<ConvertResult> converted = convertScene(*scene);
    ASSERT_TRUE(converted) << converted.status().message();
    Result<Scene> written = test::readBackGlb(converted->glb, "outputs_seams_" + safeName(asset.name) + ".glb");
    ASSERT_TRUE(written) << written.status().message();
    const GltfSource& source = *written->gltf;
    size_t levels = 0, seams = 0;
    for (const ConvertedPrimitive& p : converted->primitives) levels = std::max(levels, p.levels.size());
    for (size_t k = 0; k < levels; ++k) {
      Result<std::vector<uint8_t>> level = exportProgressiveLevel(source, uint32_t(k));
      ASSERT_TRUE(level) << level.status().message();
      const GltfSource plain = test::glbSource(*level);
      for (const ConvertedPrimitive& p : converted->primitives) {
        const ConvertedLevel& declared = p.levels[std::min(k, p.levels.size() - 1)];
        const json& primitive = plain.document["meshes"][size_t(p.mesh)]["primitives"][size_t(p.primitive)];
        const std::vector<uint32_t> welded = drawnWelded(plain, primitive);
        ASSERT_EQ(welded.size(), size_t(declared.triangles) * 3);
        // The source welded by position: closed stays closed; an open one keeps
        // no more open edges than its own boundary has at the last level.
        const Primitive& original = scene->primitives[p.sceneIndex];
        std::map<std::array<float, 3>, uint32_t> ids;
        std::vector<uint32_t> inputWelded;
        for (uint32_t v : original.indices)
          inputWelded.push_back(ids.emplace(std::array<float, 3>{original.positions[3 * v], original.positions[3 * v + 1], original.positions[3 * v + 2]},
                                       uint32_t(ids.size())).first->second);
        if (test::openEdges(inputWelded) == 0) {
          EXPECT_EQ(test::openEdges(welded), 0u) << "mesh " << p.mesh << " primitive " << p.primitive << ": a crack at level " << k;
        } else if (k + 1 >= p.levels.size()) {
          EXPECT_LE(test::openEdges(welded), test::openEdges(inputWelded)) << "mesh " << p.mesh << " primitive " << p.primitive;
        }
        if (declared.vertices > declared.positions) ++seams;
      }
    }
    EXPECT_GT(seams, 0u) << "no level with seams (glTF vertices sharing a position): the check saw none";
  }
}

// ---- the command line ------------------------------------------------------------

// One primitive still moves the bar: progress comes after each level, and
// asking for it changes no byte of the output.
TEST(ConvertOutputs, ProgressMovesWithinOnePrimitive) {
  Result<Scene> scene = readScene(test::samplePath("spot.obj"));
  ASSERT_TRUE(scene) << scene.status().message();
  ASSERT_EQ(scene->primitives.size(), 1u);
  const uint64_t triangles = scene->primitives[0].triangleCount();
  std::vector<uint64_t> done;
  ConvertOptions options;
  options.progress = [&](uint64_t d, uint64_t total) {
    EXPECT_EQ(total, triangles);
    done.push_back(d);
  };
  Result<ConvertResult> withProgress = convertScene(*scene, options);
  ASSERT_TRUE(withProgress) << withProgress.status().message();
  Result<ConvertResult> without = convertScene(*scene);
  ASSERT_TRUE(without) << without.status().message();
  EXPECT_EQ(withProgress->glb, without->glb);
  ASSERT_FALSE(done.empty());
  EXPECT_EQ(done.front(), 0u);
  EXPECT_EQ(done.back(), triangles);
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  std::set<uint64_t> between;
  for (uint64_t d : done)
    if (d > 0 && d < triangles) between.insert(d);
  ASSERT_GT(withProgress->primitives[0].levels.size(), 3u);
  EXPECT_GE(between.size(), withProgress->primitives[0].levels.size() - 2) << "progress did not move per level";
}

TEST(ConvertOutputs, QuietProgressAndExitCodes) {
  const std::string input = test::samplePath("spot.obj");
  const std::string out = test::tempPath("outputs_cli_spot.glb");
  const test::CommandResult quiet = test::runCommand(tool() + " convert --quiet " + q(input) + " " + q(out));
  ASSERT_EQ(quiet.exitCode, 0) << quiet.output;
  EXPECT_EQ(quiet.output, "");
  // Not a terminal: no progress bar, even when it is asked to appear at once.
  const test::CommandResult piped = test::runCommand(tool() + " convert --progress-delay 0 " + q(input) + " " + q(out));
  ASSERT_EQ(piped.exitCode, 0) << piped.output;
  EXPECT_EQ(piped.output.find("converting ["), std::string::npos) << piped.output;
  // On a terminal (script(1) gives one), it appears once the delay has passed; --quiet keeps it off.
  if (test::runCommand("command -v script").exitCode == 0) {
    const std::string command = tool() + " convert --progress-delay 0 " + q(input) + " " + q(out) + " >/dev/null";
    const test::CommandResult tty = test::runCommand("script -qec " + q(command) + " /dev/null");
    EXPECT_EQ(tty.exitCode, 0) << tty.output;
    EXPECT_NE(tty.output.find("converting ["), std::string::npos) << tty.output;
    const test::CommandResult ttyQuiet = test::runCommand("script -qec " + q(command + " --quiet") + " /dev/null");
    EXPECT_EQ(ttyQuiet.output.find("converting ["), std::string::npos) << ttyQuiet.output;
    const test::CommandResult ttyDefault =
        test::runCommand("script -qec " + q(tool() + " convert " + q(test::samplePath("BoxTextured.glb")) + " " + q(out) + " >/dev/null") +
                         " /dev/null");
    EXPECT_EQ(ttyDefault.output.find("converting ["), std::string::npos) << "a short conversion shows no bar: " << ttyDefault.output;
  }
  const test::CommandResult help = pwmesh("--help");
  EXPECT_EQ(help.exitCode, 0);
  const test::CommandResult convertHelp = pwmesh("convert --help");
  EXPECT_EQ(convertHelp.exitCode, 0);
  for (const char* text : {"Exit codes", "0 success", "1 an input could not be read", "2 bad command-line arguments", "3 verify"}) {
    EXPECT_NE(help.output.find(text), std::string::npos) << text << "\n" << help.output;
    EXPECT_NE(convertHelp.output.find(text), std::string::npos) << text << "\n" << convertHelp.output;
  }
  EXPECT_EQ(pwmesh("convert " + q(input)).exitCode, 2);
  EXPECT_EQ(pwmesh("convert /nonexistent.glb " + q(out)).exitCode, 1);
}

}  // namespace
}  // namespace pwmesh
