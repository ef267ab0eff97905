// Runs the built `pwmesh info` and checks its output and exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pwmesh/mesh_stats.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

struct ToolRun {
  int exitCode = -1;
  std::string out, err;
};

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string readWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ToolRun runPwmesh(const std::string& args) {
  // ctest runs each test in its own process, several at once: the pid keeps
  // their scratch files apart.
  static int calls = 0;
  const std::string errPath =
      test::tempPath("info_command_stderr_" + std::to_string(getpid()) + "_" + std::to_string(calls++) + ".txt");
  const std::string command = shellQuote(test::pwmeshTool()) + " " + args + " 2>" + shellQuote(errPath);
  ToolRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) run.out.append(buf, n);
  int status = pclose(pipe);
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = readWhole(errPath);
  return run;
}

ToolRun info(const std::string& path, bool json) { return runPwmesh("info " + shellQuote(path) + (json ? " --json" : "")); }

TEST(InfoCommand, JsonDescribesTheObjWithUvsAndNormals) {
  const std::string path = test::dataPath("quad_uv_normal.obj");
  ToolRun run = info(path, true);
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out);  // throws (fails) unless it is exactly one JSON value
  EXPECT_EQ(j["file"], path);
  EXPECT_EQ(j["format"], "obj");
  ASSERT_EQ(j["primitives"].size(), 1u);
  const nlohmann::json& p = j["primitives"][0];
  EXPECT_EQ(p["mesh"], 0);
  EXPECT_EQ(p["primitive"], 0);
  EXPECT_EQ(p["vertices"], 7);
  EXPECT_EQ(p["triangles"], 3);
  std::vector<std::string> names;
  for (const auto& a : p["attributes"]) {
    names.push_back(a["name"]);
    EXPECT_EQ(a["componentType"], 5126);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"POSITION", "NORMAL", "TEXCOORD_0"}));
  EXPECT_EQ(p["attributes"][2]["components"], 2);
  EXPECT_EQ(p["bbox"]["min"], (std::vector<float>{0, 0, 0}));
  EXPECT_EQ(p["bbox"]["max"], (std::vector<float>{2, 1, 0}));
  // The quad and the triangle share positions but no vertex: 2 pieces by
  // index, 4 + 3 boundary edges; welded, one piece with 5 boundary edges.
  EXPECT_EQ(p["components"], 2);
  EXPECT_EQ(p["boundaryEdges"], 7);
  EXPECT_EQ(p["duplicatePositions"], 2);
  EXPECT_EQ(p["welded"]["components"], 1);
  EXPECT_EQ(p["welded"]["boundaryEdges"], 5);
  for (const char* key : {"nonManifoldEdges", "nonManifoldVertices", "degenerateTriangles", "isolatedVertices"})
    EXPECT_EQ(p[key], 0) << key;
  EXPECT_GE(j["warnings"].size(), 3u);  // mtllib, usemtl, s
}

TEST(InfoCommand, JsonAgreesWithTheLibrary) {
  const std::string path = test::dataPath("pyramid.coff");
  ToolRun run = info(path, true);
  ASSERT_EQ(run.exitCode, 0) << run.err;
  nlohmann::json p = nlohmann::json::parse(run.out)["primitives"][0];
  Result<Scene> scene = readScene(path);
  ASSERT_TRUE(scene.isOk());
  MeshStats s = computeMeshStats(scene->primitives[0]);
  EXPECT_EQ(p["vertices"], s.vertices);
  EXPECT_EQ(p["triangles"], s.triangles);
  EXPECT_EQ(p["edges"], s.topology.edges);
  EXPECT_EQ(p["boundaryEdges"], s.topology.boundaryEdges);
  EXPECT_EQ(p["components"], s.topology.components);
  EXPECT_EQ(p["attributes"][1]["name"], "COLOR_0");
  EXPECT_EQ(p["attributes"][1]["componentType"], 5121);
  EXPECT_EQ(p["attributes"][1]["normalized"], true);
}

TEST(InfoCommand, TextOutputNamesCountsAndAttributes) {
  ToolRun run = info(test::dataPath("quad_uv_normal.obj"), false);
  ASSERT_EQ(run.exitCode, 0) << run.err;
  for (const char* expected : {"mesh 0, primitive 0: 7 vertices, 3 triangles", "TEXCOORD_0 (2 x float)", "NORMAL (3 x float)",
                               "bbox: min (0, 0, 0), max (2, 1, 0)", "2 components", "7 boundary edges", "2 duplicate positions",
                               "warnings:"})
    EXPECT_NE(run.out.find(expected), std::string::npos) << expected << "\n" << run.out;
}

TEST(InfoCommand, BadFilesGiveOneLineNamingTheFileAndExitCode1) {
  const char* files[] = {"no_such_file.obj", "empty.obj",        "unknown_type.stl", "garbage.bin",    "garbage.obj",
                         "huge_count.ply",   "truncated.ply",    "out_of_range.off", "truncated.off",  "ndim.off",
                         "homogeneous.off",  "nan_vertex.obj",   "out_of_range.obj"};
  std::map<std::string, std::string> errors;
  bool json = false;  // alternate: both modes share the error path, and each run costs a process
  for (const char* name : files) {
    const std::string path = test::dataPath(name);
    json = !json;
    ToolRun run = info(path, json);
    EXPECT_EQ(run.exitCode, 1) << name;
    EXPECT_TRUE(run.out.empty()) << name << ": " << run.out;
    EXPECT_EQ(run.err.rfind("pwmesh: " + path + ": ", 0), 0u) << run.err;
    ASSERT_FALSE(run.err.empty());
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "not one line: " << run.err;
    errors[name] = run.err;
  }
  EXPECT_NE(errors["unknown_type.stl"].find("unknown file type"), std::string::npos);
  EXPECT_NE(errors["out_of_range.off"].find("face 0 uses vertex 3, but only 3 vertices exist"), std::string::npos);
}

TEST(InfoCommand, MissingArgumentIsAUsageError) {
  ToolRun run = runPwmesh("info");
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_FALSE(run.err.empty());
}

// Every OBJ, PLY and OFF model in the manifest: the counts `info --json`
// reports are the manifest's. An OBJ whose faces use vt or vn has one vertex
// per (v, vt, vn) triple, so there the manifest's count (its v lines) is the
// number of distinct positions, welded.vertices.
TEST(InfoCommand, SharedModelsMatchTheManifestCounts) {
  const std::string manifest = test::sharedModel("manifest.tsv");
  if (manifest.empty()) GTEST_SKIP() << "shared models not available";
  std::ifstream in(manifest);
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream fields(line);
    for (std::string c; std::getline(fields, c, '\t');) cols.push_back(c);
    if (cols.size() < 4) continue;
    const std::string format = cols[1].substr(0, 3);
    if (format != "OBJ" && format != "PLY" && format != "OFF") continue;
    const std::string path = test::sharedModel(cols[0]);
    if (path.empty()) continue;
    SCOPED_TRACE(cols[0]);
    ToolRun run = info(path, true);
    ASSERT_EQ(run.exitCode, 0) << run.err;
    nlohmann::json j = nlohmann::json::parse(run.out);
    ASSERT_EQ(j["primitives"].size(), 1u);
    const nlohmann::json& p = j["primitives"][0];
    const bool splitByAttributes = format == "OBJ" && p["attributes"].size() > 1;
    const uint64_t vertices = splitByAttributes ? p["welded"]["vertices"].get<uint64_t>() : p["vertices"].get<uint64_t>();
    EXPECT_EQ(vertices, std::stoull(cols[2]));
    EXPECT_EQ(p["triangles"].get<uint64_t>(), std::stoull(cols[3]));
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace pwmesh
