#include "pwmesh/version.h"

namespace pwmesh {

const char* version() noexcept { return "0.1.0"; }

}  // namespace pwmesh
