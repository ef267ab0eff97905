// Whole-file reads and writes with errors as values. Every error names the path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh {

// Reads a whole regular file. Files larger than maxBytes are refused before
// anything is allocated (LimitExceeded).
Result<std::vector<uint8_t>> readFileBytes(const std::string& path, size_t maxBytes);

// The mesh readers parse from memory, so that every count in a header can be
// checked against the real file size before anything is allocated for it.
// loadFileBytes reads the whole file (at most 4 GiB); loadFilePrefix reads at
// most maxBytes from its start (to sniff a magic).
Result<std::string> loadFileBytes(const std::string& path);
Result<std::string> loadFilePrefix(const std::string& path, size_t maxBytes);

// Writes bytes to path, replacing the file.
Status writeFileBytes(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace pwmesh
