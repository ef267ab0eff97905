// `pwmesh distance` end to end: files in, one JSON object or one error line out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

struct RunResult {
  int exitCode = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

RunResult runTool(const std::string& args) {
  // ctest runs the tests of this file in parallel: each gets its own files.
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out = test::tempPath("distance_" + name + ".out"), err = test::tempPath("distance_" + name + ".err");
  const std::string command = "'" + test::pwmeshTool() + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// The unit square at height z as an OBJ file of two triangles.
std::string writeSquareObj(const std::string& name, double z) {
  const std::string path = test::tempPath(name);
  std::ofstream f(path);
  f << "v 0 0 " << z << "\nv 1 0 " << z << "\nv 1 1 " << z << "\nv 0 1 " << z << "\nf 1 2 3\nf 1 3 4\n";
  return path;
}

TEST(DistanceCommand, JsonForTwoParallelSquares) {
  const std::string a = writeSquareObj("distance_a.obj", 0), b = writeSquareObj("distance_b.obj", 0.25);
  if (!readScene(a).isOk()) GTEST_SKIP() << "the OBJ reader is not available in this build";
  RunResult r = runTool("distance '" + a + "' '" + b + "' --json --samples 1000");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // Exactly one JSON object on one line.
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1);
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["hausdorff"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(j["rms"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(j["diag"].get<double>(), std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(j["rmsDiag"].get<double>(), 0.25 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(j["hausdorffDiag"].get<double>(), 0.25 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(j["aToB"]["samples"].get<uint64_t>(), 1000u + 4);
  EXPECT_EQ(j["bToA"]["samples"].get<uint64_t>(), 1000u + 4);
  EXPECT_EQ(j["samples"].get<uint64_t>(), 2u * (1000 + 4));
  EXPECT_NEAR(j["bToA"]["max"].get<double>(), 0.25, 1e-9);

  // The text form says the same.
  RunResult text = runTool("distance '" + a + "' '" + b + "' --samples 1000");
  ASSERT_EQ(text.exitCode, 0) << text.err;
  EXPECT_NE(text.out.find("hausdorff 0.25"), std::string::npos) << text.out;
}

TEST(DistanceCommand, UnreadableFileIsOneLineNamingIt) {
  const std::string a = writeSquareObj("distance_ok.obj", 0);
  const std::string missing = test::tempPath("no_such_mesh.obj");
  std::remove(missing.c_str());
  RunResult r = runTool("distance '" + a + "' '" + missing + "' --json");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find(readScene(a).isOk() ? missing : a), std::string::npos) << r.err;
}

TEST(DistanceCommand, RejectsZeroSamples) {
  RunResult r = runTool("distance a.obj b.obj --samples 0");
  EXPECT_EQ(r.exitCode, 2);
}

}  // namespace
}  // namespace pwmesh
