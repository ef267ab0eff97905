// Reading and writing .pwm stream files for the bare-mesh commands.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh::cli {

// Files larger than this are refused rather than read into memory.
constexpr uint64_t kMaxStreamFileBytes = 1ull << 31;

Result<std::vector<uint8_t>> readStreamFile(const std::string& path);
Status writeStreamFile(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace pwmesh::cli
