#include "pwmesh/status.h"

namespace pwmesh {

const char* statusCodeName(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::Ok: return "ok";
    case StatusCode::InvalidArgument: return "invalid argument";
    case StatusCode::IoError: return "i/o error";
    case StatusCode::ParseError: return "parse error";
    case StatusCode::Unsupported: return "unsupported";
    case StatusCode::Truncated: return "truncated";
    case StatusCode::Corrupt: return "corrupt";
    case StatusCode::UnsupportedVersion: return "unsupported version";
    case StatusCode::LimitExceeded: return "limit exceeded";
    case StatusCode::Internal: return "internal error";
  }
  return "unknown";
}

Status outOfMemory(const std::string& context) noexcept {
  try {
    if (!context.empty()) return Status(StatusCode::LimitExceeded, context + ": out of memory");
  } catch (...) {
  }
  return Status(StatusCode::LimitExceeded, "out of memory");  // within std::string's inline buffer
}

}  // namespace pwmesh
