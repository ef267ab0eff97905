#pragma once

namespace pwmesh {

// The pwmesh release this converter was built from.
const char* version() noexcept;

}  // namespace pwmesh
