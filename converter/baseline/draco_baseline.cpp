#include "pwmesh/draco_baseline.h"

#include <draco/core/draco_version.h>

namespace pwmesh::draco_baseline {

std::string version() { return draco::kDracoVersion; }

}  // namespace pwmesh::draco_baseline
