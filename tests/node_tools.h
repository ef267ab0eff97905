// Running the Node tools in tools/node from the tests. scripts/setup.sh
// installs node and tools/node/node_modules, so their absence is a test
// failure, never a skip.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "test_paths.h"

namespace pwmesh::test {

struct CommandResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr
};

inline std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline CommandResult runCommand(const std::string& command) {
  CommandResult result;
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline ::testing::AssertionResult nodeToolsInstalled() {
  if (runCommand("command -v node").exitCode != 0)
    return ::testing::AssertionFailure() << "node is not installed; run scripts/setup.sh";
  const auto validator = std::filesystem::path(sourceDir()) / "tools/node/node_modules/gltf-validator/package.json";
  if (!std::filesystem::exists(validator))
    return ::testing::AssertionFailure() << "tools/node/node_modules is missing; run scripts/setup.sh";
  return ::testing::AssertionSuccess();
}

// node scripts/validate_gltf.mjs FILE: exit 0 iff the Khronos validator reports 0 errors.
inline CommandResult validateGltf(const std::string& file) {
  return runCommand("node " + shellQuote(sourceDir() + "/scripts/validate_gltf.mjs") + " " + shellQuote(file));
}

}  // namespace pwmesh::test
