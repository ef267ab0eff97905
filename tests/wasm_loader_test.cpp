// The WebAssembly loader and its three.js plugin (loader/js/), run in Node by
// tests/js/wasm_loader_check.mjs, against the native loader:
//   * every level decodes to the same bytes (positions, indices, attributes);
//   * bad input comes back as statuses, and the last good level stays;
//   * GLTFLoader hands over the scene at the decoded base level, then the
//     plugin refines it to the last level (or to maxError), fetching a
//     --split-levels file's level buffers only as they are due;
//   * the decoder in a worker (pwmesh_worker.mjs) gives the same levels, the
//     same statuses, and the plugin on it the same scene and uploads.
// scripts/setup.sh installs emscripten and node, so their absence fails.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "node_tools.h"
#include "pwmesh/loader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string wasmModule() { return std::string(PWMESH_BINARY_DIR) + "/wasm/pwmesh_loader.wasm"; }

// FNV-1a 32 over bytes, as the check script hashes its typed arrays.
uint32_t fnv(const void* data, size_t bytes) {
  uint32_t h = 0x811c9dc5u;
  for (size_t i = 0; i < bytes; ++i) h = (h ^ static_cast<const uint8_t*>(data)[i]) * 0x01000193u;
  return h;
}

// Converts a sample with the pwmesh tool; returns the .glb's path.
std::string convertSample(const std::string& sample, const std::string& name, const std::string& flags) {
  const std::string dir = test::tempPath("wasm_loader/" + name);
  fs::create_directories(dir);
  const std::string out = dir + "/" + name + ".glb";
  const test::CommandResult r =
      test::runCommand(test::pwmeshTool() + " convert " + test::shellQuote(test::samplePath(sample)) + " " + test::shellQuote(out) + " --quiet " + flags);
  EXPECT_EQ(r.exitCode, 0) << r.output;
  return out;
}

::testing::AssertionResult prerequisites() {
  if (!fs::exists(wasmModule()))
    return ::testing::AssertionFailure() << wasmModule() << " was not built: em++ is missing (run scripts/setup.sh)";
  return test::nodeToolsInstalled();
}

json runCheck(const std::string& glb, const std::string& name, const std::string& maxError = "") {
  const std::string work = test::tempPath("wasm_loader/" + name + "-js");
  const test::CommandResult r = test::runCommand("node " + test::shellQuote(test::sourceDir() + "/tests/js/wasm_loader_check.mjs") + " " +
                                                 test::shellQuote(wasmModule()) + " " + test::shellQuote(glb) + " " + test::shellQuote(work) +
                                                 (maxError.empty() ? "" : " " + maxError));
  EXPECT_EQ(r.exitCode, 0) << r.output;
  // The JSON is the last line; three.js may print warnings of its own before it.
  std::string last = r.output;
  while (!last.empty() && last.back() == '\n') last.pop_back();
  last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
  const json out = json::parse(last, nullptr, false);
  EXPECT_FALSE(out.is_discarded()) << r.output;
  return out.is_discarded() ? json::object() : out;
}

struct NativeLevel {
  uint32_t vertexCount = 0, triangleCount = 0, positions = 0, indices = 0;
  json attributes = json::object();
};

std::vector<NativeLevel> nativeLevels(const std::string& glb) {
  std::vector<NativeLevel> levels;
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(glb);
  EXPECT_TRUE(asset) << asset.status().message();
  if (!asset) return levels;
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  EXPECT_TRUE(mesh) << mesh.status().message();
  if (!mesh) return levels;
  for (uint32_t k = 0; k < mesh->levelCount(); ++k) {
    const Status s = mesh->decodeTo(k);
    EXPECT_TRUE(s.isOk()) << s.message();
    const MeshView v = mesh->view();
    NativeLevel l;
    l.vertexCount = v.vertexCount;
    l.triangleCount = v.triangleCount;
    l.positions = fnv(v.positions, 12 * size_t(v.vertexCount));
    l.indices = fnv(v.indices, 12 * size_t(v.triangleCount));
    for (size_t a = 0; a < v.attributeCount; ++a)
      l.attributes[std::string(v.attributes[a].name)] = fnv(v.attributes[a].data, 4 * size_t(v.attributes[a].components) * v.vertexCount);
    levels.push_back(l);
  }
  return levels;
}

void expectSameLevels(const json& js, const std::vector<NativeLevel>& native) {
  ASSERT_TRUE(js.contains("levels"));
  ASSERT_EQ(js["levels"].size(), native.size());
  ASSERT_GE(native.size(), 2u);
  for (size_t k = 0; k < native.size(); ++k) {
    const json& l = js["levels"][k];
    EXPECT_EQ(l["status"], "ok") << "level " << k;
    EXPECT_EQ(l["vertexCount"], native[k].vertexCount) << "level " << k;
    EXPECT_EQ(l["triangleCount"], native[k].triangleCount) << "level " << k;
    EXPECT_EQ(l["positions"], native[k].positions) << "level " << k << ": positions differ from the native loader's";
    EXPECT_EQ(l["indices"], native[k].indices) << "level " << k << ": indices differ";
    EXPECT_EQ(l["attributes"], native[k].attributes) << "level " << k << ": attributes differ";
  }
}

TEST(WasmLoader, DecodesEveryLevelToTheNativeLoadersBytes) {
  ASSERT_TRUE(prerequisites());
  // Fox: skinned (JOINTS_0, WEIGHTS_0) and textured. Spot, lifted: levels move old vertices.
  for (const auto& [sample, name, flags] : {std::tuple{"Fox.glb", "fox", ""}, std::tuple{"spot.obj", "spot_lifted", "--lifting"}}) {
    SCOPED_TRACE(name);
    const std::string glb = convertSample(sample, name, flags);
    const json js = runCheck(glb, name);
    expectSameLevels(js, nativeLevels(glb));
    EXPECT_GT(js.value("warmDecodeMs", -1.0), 0.0);
  }
}

// The same quantized integers and dequantization parameters as the native
// loader's OutputFormat::Quantized, for positions and every attribute.
TEST(WasmLoader, QuantizedOutputIsTheNativeLoaders) {
  ASSERT_TRUE(prerequisites());
  const std::string glb = convertSample("Fox.glb", "fox_quantized", "");
  const json js = runCheck(glb, "fox_quantized")["quantized"];
  LoaderOptions options;
  options.outputFormat = OutputFormat::Quantized;
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(glb, options);
  ASSERT_TRUE(asset) << asset.status().message();
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh);
  ASSERT_TRUE(mesh->decodeTo(mesh->levelCount() - 1).isOk());
  const MeshView v = mesh->view();
  auto describe = [&](const QuantizedData& q) {
    json offset = json::array(), scale = json::array();
    for (int c = 0; c < 4; ++c) {
      offset.push_back(q.offset[c]);
      scale.push_back(q.scale[c]);
    }
    return json{{"hash", fnv(q.data, q.vertexBytes() * v.vertexCount)}, {"componentType", q.componentType}, {"components", q.components},
                {"stride", q.stride}, {"encoding", q.encoding == QuantizedEncoding::Octahedral ? "octahedral" : "linear"},
                {"bits", q.bits}, {"offset", offset}, {"scale", scale}};
  };
  EXPECT_EQ(js["status"], "ok");
  EXPECT_EQ(js["floatsNull"], true) << "quantized output has no floats";
  EXPECT_EQ(js["positions"], describe(v.quantizedPositions));
  ASSERT_EQ(js["attributes"].size(), v.attributeCount);
  for (size_t a = 0; a < v.attributeCount; ++a)
    EXPECT_EQ(js["attributes"][std::string(v.attributes[a].name)], describe(v.attributes[a].quantized)) << v.attributes[a].name;
}

TEST(WasmLoader, ReturnsBadInputAsStatusesAndKeepsTheLastGoodLevel) {
  ASSERT_TRUE(prerequisites());
  const std::string glb = convertSample("spot.obj", "spot_hostile", "");
  const json h = runCheck(glb, "spot_hostile")["hostile"];
  EXPECT_EQ(h["garbageJson"], "parse error") << h;
  EXPECT_EQ(h["level0"], "ok") << h;
  EXPECT_EQ(h["truncated"], "truncated") << h;
  EXPECT_NE(h["corrupted"], "ok") << h;
  EXPECT_EQ(h["levelsAfterBadBytes"], 1) << "bad bytes must not advance the mesh";
  EXPECT_EQ(h["baseKept"], true) << "bad bytes must leave the base level as it was";
  EXPECT_EQ(h["goodAfterBad"], "ok") << "the right bytes still decode after bad ones";
  EXPECT_EQ(h["destroyedUse"], "pwmesh: the mesh was destroyed");
  const json& mutations = h["mutations"];
  EXPECT_EQ(mutations["threw"], 0) << mutations;
  EXPECT_EQ(mutations["advancedOnFailure"], 0) << mutations;
  EXPECT_GT(mutations["statuses"].size(), 1u) << "mutated bytes should fail in more than one way: " << mutations;
  EXPECT_EQ(h["overLimit"], "limit exceeded") << "a decoder capped below the last level's vertices must refuse it";
}

TEST(WasmLoader, ThreePluginShowsTheBaseThenRefinesToTheLastLevel) {
  ASSERT_TRUE(prerequisites());
  // Fox: skinned and textured; also without a fallback (accessors without data).
  // Spot, lifted: its levels move old vertices too.
  const json fox = {"position", "skinIndex", "skinWeight", "uv"};
  for (const auto& [sample, name, flags, attributes] :
       {std::tuple{"Fox.glb", "fox_three", "", fox}, std::tuple{"Fox.glb", "fox_none_three", "--fallback none", fox},
        std::tuple{"spot.obj", "spot_lifted_three", "--lifting", json({"position", "uv"})}}) {
    SCOPED_TRACE(name);
    const std::string glb = convertSample(sample, name, flags);
    const std::vector<NativeLevel> native = nativeLevels(glb);
    ASSERT_GE(native.size(), 2u);
    const json run = runCheck(glb, name), three = run["three"];
    // With the decoder in a worker, the plugin builds the same geometry and leaves the same uploads.
    EXPECT_EQ(run["threeWorker"], three);
    // One level per frame (the check's frameBudgetMs 0); with a budget no level
    // outlasts, every level in the first frame, to the same geometry.
    EXPECT_EQ(three["frames"], native.size() - 1);
    EXPECT_EQ(run["threeBudget"]["frames"], 1) << run["threeBudget"];
    EXPECT_EQ(run["threeBudget"]["final"], three["final"]);
    EXPECT_EQ(run["threeBudget"]["reported"], three["reported"]);
    // When GLTFLoader resolves, the geometry holds the decoded level 0 and nothing more.
    EXPECT_EQ(three["reportedAtBase"], 1) << three;
    EXPECT_EQ(three["base"]["level"], 0);
    EXPECT_EQ(three["base"]["decodedLevels"], 1);
    EXPECT_EQ(three["base"]["triangleCount"], native[0].triangleCount);
    EXPECT_EQ(three["base"]["positions"], native[0].positions);
    EXPECT_EQ(three["base"]["indices"], native[0].indices);
    // Then every level, in order, to the native loader's last level.
    json expected = json::array();
    for (size_t k = 0; k < native.size(); ++k) expected.push_back(k);
    EXPECT_EQ(three["reported"], expected);
    EXPECT_EQ(three["final"]["decodedLevels"], native.size());
    EXPECT_EQ(three["final"]["triangleCount"], native.back().triangleCount);
    EXPECT_EQ(three["final"]["positions"], native.back().positions);
    EXPECT_EQ(three["final"]["indices"], native.back().indices);
    EXPECT_EQ(three["final"]["attributes"], attributes);
    EXPECT_GT(three["final"]["sphereRadius"].get<double>(), 0.0);
    EXPECT_EQ(three["warnings"].size(), 0u) << three["warnings"];
    // What each level left for the renderer: one index range, and positions
    // for its new vertices (and, lifted, one range over the moved ones). Without
    // lifting every vertex is uploaded exactly once over the whole stream.
    ASSERT_EQ(three["uploads"].size(), native.size()) << three["uploads"];
    size_t positionElements = 0;
    for (const json& u : three["uploads"]) {
      EXPECT_EQ(u["index"]["ranges"], 1) << u;
      EXPECT_LE(u["position"]["ranges"].get<int>(), 2) << u;
      positionElements += u["position"]["elements"].get<size_t>();
    }
    if (std::string(flags).find("--lifting") == std::string::npos) EXPECT_EQ(positionElements, 3 * size_t(native.back().vertexCount));
    else EXPECT_GT(positionElements, 3 * size_t(native.back().vertexCount)) << "a lifted stream moves old vertices too";
  }
}

// BoxTextured's seams leave nothing to simplify: one level, the base is the whole mesh.
TEST(WasmLoader, ThreePluginTakesAPrimitiveOfOneLevel) {
  ASSERT_TRUE(prerequisites());
  const std::string glb = convertSample("BoxTextured.glb", "box_three", "");
  const std::vector<NativeLevel> native = nativeLevels(glb);
  ASSERT_EQ(native.size(), 1u);
  const json three = runCheck(glb, "box_three")["three"];
  EXPECT_EQ(three["reported"], json({0})) << three;
  EXPECT_EQ(three["final"]["decodedLevels"], 1) << three;
  EXPECT_EQ(three["final"]["positions"], native[0].positions);
  EXPECT_EQ(three["final"]["indices"], native[0].indices);
  EXPECT_EQ(three["final"]["attributes"], json({"normal", "position", "uv"}));
  EXPECT_EQ(three["warnings"].size(), 0u) << three["warnings"];
}

TEST(WasmLoader, ThreePluginFetchesSplitLevelsOnlyWhenDue) {
  ASSERT_TRUE(prerequisites());
  const std::string glb = convertSample("spot.obj", "spot_split", "--split-levels");
  const json run = runCheck(glb, "spot_split"), three = run["three"];
  EXPECT_EQ(run["threeWorker"], three);
  ASSERT_TRUE(three.contains("reported")) << three;
  const size_t levels = three["reported"].size();
  ASSERT_GE(levels, 2u);
  // One file per level: the scene arrives with level 0's alone.
  EXPECT_EQ(three["base"]["fetched"], 1) << three;
  EXPECT_EQ(three["final"]["fetched"], levels) << three;
  EXPECT_EQ(three["final"]["level"], levels - 1);
  EXPECT_EQ(three["warnings"].size(), 0u) << three["warnings"];
}

TEST(WasmLoader, ThreePluginStopsAtMaxError) {
  ASSERT_TRUE(prerequisites());
  const std::string glb = convertSample("spot.obj", "spot_max_error", "");
  Result<ProgressiveAsset> asset = ProgressiveAsset::openFile(glb);
  ASSERT_TRUE(asset) << asset.status().message();
  Result<ProgressiveMesh> mesh = asset->createMesh(0);
  ASSERT_TRUE(mesh);
  // A middle level's error: the plugin must stop where the native loader's levelForError does.
  const float maxError = mesh->level(mesh->levelCount() / 2).error;
  const uint32_t expected = mesh->levelForError(maxError);
  ASSERT_GT(expected, 0u);
  ASSERT_LT(expected + 1, mesh->levelCount());
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", maxError);
  const json run = runCheck(glb, "spot_max_error", text), three = run["three"];
  EXPECT_EQ(run["threeWorker"], three);
  EXPECT_EQ(three["final"]["level"], expected) << three;
  EXPECT_EQ(three["reported"].size(), expected + 1) << three;
  EXPECT_EQ(three["final"]["decodedLevels"], expected + 1) << three;
}

// The decoder in a worker, fed level by level: bad bytes come back as
// statuses with the last good level kept, and each level's update (the slices a
// renderer uploads) hashes the same as the decoder's on the main thread; so do
// a whole .glb's decodeTo slices. Calls on a terminated or dead worker reject.
// A pool of two workers takes two meshes, one each.
TEST(WasmLoader, WorkerDecoderGivesTheSameLevelsAndStatuses) {
  ASSERT_TRUE(prerequisites());
  for (const auto& [sample, name, flags] : {std::tuple{"Fox.glb", "fox_worker", ""}, std::tuple{"spot.obj", "spot_lifted_worker", "--lifting"}}) {
    SCOPED_TRACE(name);
    const std::string glb = convertSample(sample, name, flags);
    const std::vector<NativeLevel> native = nativeLevels(glb);
    ASSERT_GE(native.size(), 2u);
    const json w = runCheck(glb, name)["worker"];
    EXPECT_EQ(w["garbageJson"], "parse error") << w;
    EXPECT_EQ(w["levelCount"], native.size()) << w;
    EXPECT_EQ(w["levelsMatch"], true) << "the worker's level table differs: " << w;
    EXPECT_EQ(w["level0"], "ok") << w;
    EXPECT_NE(w["corrupted"], "ok") << w;
    EXPECT_TRUE(w["updateAfterBadBytes"].is_null()) << w;
    EXPECT_EQ(w["levelsAfterBadBytes"], 1) << "bad bytes must not advance the mesh";
    EXPECT_EQ(w["corruptCopyKept"], true) << "decodeNext must copy the caller's bytes, not take them";
    EXPECT_EQ(w["levelsWithTheSameUpdate"], native.size() - 1) << w;
    EXPECT_EQ(w["decodedLevels"], native.size()) << w;
    EXPECT_EQ(w["destroyedUse"], "pwmesh: the mesh was destroyed");
    EXPECT_EQ(w["assetPrimitivesMatch"], true) << w;
    EXPECT_EQ(w["decodeTo"], "ok") << w;
    EXPECT_EQ(w["decodeToMatches"], true) << "decodeTo in the worker must give this thread's slices";
    EXPECT_EQ(w["decodedLevelsAfterDecodeTo"], native.size()) << w;
    EXPECT_NE(w["garbageAsset"], "ok") << w;
    EXPECT_EQ(w["garbageAsset"], w["garbageAssetHere"]) << w;
    EXPECT_EQ(w["afterTerminate"], "pwmesh worker: terminated") << w;
    EXPECT_EQ(w["deadWorker"], "pwmesh worker: it exited (code 3)") << w;
    EXPECT_EQ(w["poolWorkers"], json({0, 1})) << "two meshes opened at once go to the pool's two workers";
    EXPECT_EQ(w["poolLastLevelsMatch"], json({true, true})) << w;
  }
}

// bench/wasm_decode_bench.mjs, as scripts/wasm_report.sh runs it, on a sample:
// it must decode with both codecs and print a row (the figures are not checked).
TEST(WasmLoader, DecodeBenchmarkRunsAgainstDraco) {
  ASSERT_TRUE(prerequisites());
  const std::string glb = convertSample("spot.obj", "spot_bench", "");
  const std::string base = fs::path(glb).replace_extension().string();
  std::string commands = test::pwmeshTool() + " encode " + test::shellQuote(test::samplePath("spot.obj")) + " " + test::shellQuote(base + ".pwm") +
                         " && " + test::pwmeshTool() + " decode " + test::shellQuote(base + ".pwm") + " " + test::shellQuote(base + ".ply");
  for (const char* cl : {"7", "10"})
    commands += " && draco_encoder -i " + test::shellQuote(base + ".ply") + " -o " + test::shellQuote(base + "_cl" + cl + ".drc") + " -qp 12 -cl " + cl;
  const test::CommandResult prepared = test::runCommand(commands);
  ASSERT_EQ(prepared.exitCode, 0) << prepared.output;
  const test::CommandResult r = test::runCommand("node " + test::shellQuote(test::sourceDir() + "/bench/wasm_decode_bench.mjs") + " " +
                                                 test::shellQuote(wasmModule()) + " --runs 1 " +
                                                 test::shellQuote("spot=" + glb + "," + base + "_cl7.drc," + base + "_cl10.drc"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("| spot | 5856 |"), std::string::npos) << r.output;
}

// samples/js/stream_levels.mjs prints what samples/stream_levels.cpp prints,
// line for line: the same ranges, counts and deltas, through the WebAssembly loader.
TEST(WasmLoader, StreamLevelsSampleMatchesTheCppSample) {
  ASSERT_TRUE(prerequisites());
  const std::string cpp = std::string(PWMESH_BINARY_DIR) + "/samples/stream_levels";
  ASSERT_TRUE(fs::exists(cpp)) << cpp << " was not built";
  const std::string js = "node " + test::shellQuote(test::sourceDir() + "/samples/js/stream_levels.mjs") + " " + test::shellQuote(wasmModule());
  const std::string whole = convertSample("Fox.glb", "fox_stream", ""), split = convertSample("spot.obj", "spot_stream", "--split-levels");
  for (const std::string& arguments : {test::shellQuote(whole), "--split-levels " + test::shellQuote(split)}) {
    SCOPED_TRACE(arguments);
    const test::CommandResult a = test::runCommand(js + " " + arguments), b = test::runCommand(cpp + " " + arguments);
    ASSERT_EQ(a.exitCode, 0) << a.output;
    ASSERT_EQ(b.exitCode, 0) << b.output;
    EXPECT_EQ(a.output, b.output);
    EXPECT_NE(a.output.find("-> level 1:"), std::string::npos) << a.output;
  }
  // A .glb has no level files: one line, exit 1, from both.
  const test::CommandResult a = test::runCommand(js + " --split-levels " + test::shellQuote(whole)),
                            b = test::runCommand(cpp + " --split-levels " + test::shellQuote(whole));
  EXPECT_EQ(a.exitCode, 1) << a.output;
  EXPECT_EQ(b.exitCode, 1) << b.output;
  EXPECT_NE(a.output.find("stream_levels: level 0 is not in a file of its own"), std::string::npos) << a.output;
}

}  // namespace
}  // namespace pwmesh
