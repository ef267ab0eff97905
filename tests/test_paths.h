// Where tests find their inputs. Shared models are optional: tests that need
// them call GTEST_SKIP() when they are absent, which ctest reports as skipped.
#pragma once
#include <string>

namespace pwmesh::test {

std::string sourceDir();              // the repository root
std::string dataPath(const std::string& name);    // tests/data/<name>
std::string samplePath(const std::string& name);  // samples/<name>
std::string tempPath(const std::string& name);    // a scratch file under the build tree
// ../shared/models next to the repository, or $PWMESH_SHARED_MODELS; empty if absent.
std::string sharedModelsDir();
std::string sharedModel(const std::string& name); // empty if absent
// The pwmesh executable in the build tree.
std::string pwmeshTool();

}  // namespace pwmesh::test
