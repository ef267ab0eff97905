// The Draco baseline: libdraco behind a small interface, so that compare and the
// tests measure pwmesh against Draco at the same quantization.
#pragma once

#include <string>

namespace pwmesh::draco_baseline {

// The libdraco version this build links, e.g. "1.5.5".
std::string version();

}  // namespace pwmesh::draco_baseline
