// Whole-file reads and writes with errors as values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh {

// Reads a whole regular file. Files larger than maxBytes are refused before
// anything is allocated (LimitExceeded). Errors name the path.
Result<std::vector<uint8_t>> readFileBytes(const std::string& path, size_t maxBytes);

// Writes bytes to path, replacing the file. Errors name the path.
Status writeFileBytes(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace pwmesh
