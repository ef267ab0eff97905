// Loading a whole input file into memory. The readers parse from memory so
// that every count in a header can be checked against the real file size
// before anything is allocated for it.
#pragma once

#include <string>

#include "pwmesh/status.h"

namespace pwmesh {

// Reads the whole file. Errors name the file: "<path>: cannot open: ...".
Result<std::string> loadFileBytes(const std::string& path);

// Reads at most maxBytes from the start of the file (for sniffing magic).
Result<std::string> loadFilePrefix(const std::string& path, size_t maxBytes);

}  // namespace pwmesh
