#include "test_paths.h"

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace pwmesh::test {

std::string sourceDir() { return PWMESH_SOURCE_DIR; }
std::string dataPath(const std::string& name) { return sourceDir() + "/tests/data/" + name; }
std::string samplePath(const std::string& name) { return sourceDir() + "/samples/" + name; }

std::string tempPath(const std::string& name) {
  // One folder per process: ctest runs the tests of one executable in
  // parallel processes, which must not write each other's files.
  fs::path dir = fs::path(PWMESH_BINARY_DIR) / "test-output" / std::to_string(getpid());
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string sharedModelsDir() {
  if (const char* env = std::getenv("PWMESH_SHARED_MODELS")) {
    if (fs::is_directory(env)) return env;
  }
  fs::path p = fs::path(sourceDir()).parent_path() / "shared" / "models";
  if (fs::is_directory(p)) return p.string();
  return {};
}

std::string sharedModel(const std::string& name) {
  std::string dir = sharedModelsDir();
  if (dir.empty()) return {};
  fs::path p = fs::path(dir) / name;
  return fs::exists(p) ? p.string() : std::string();
}

std::string pwmeshTool() { return std::string(PWMESH_BINARY_DIR) + "/converter/pwmesh"; }

}  // namespace pwmesh::test
