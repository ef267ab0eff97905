// Errors as values: every fallible pwmesh function returns a Status or a
// Result<T>. Nothing in the library API throws.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace pwmesh {

enum class StatusCode {
  Ok = 0,
  InvalidArgument,   // the caller passed something out of range
  IoError,           // a file could not be opened, read or written
  ParseError,        // an input file is malformed
  Unsupported,       // valid input that pwmesh does not handle
  Truncated,         // the bytes end before the data they promise
  Corrupt,           // the bytes are there but do not decode to anything valid
  UnsupportedVersion,// a bitstream version this build does not know
  LimitExceeded,     // a count or size beyond the configured limits
  Internal,          // a bug in pwmesh
};

const char* statusCodeName(StatusCode code) noexcept;

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return Status(); }

  bool isOk() const noexcept { return code_ == StatusCode::Ok; }
  explicit operator bool() const noexcept { return isOk(); }
  StatusCode code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }

  // Prefixes the message with context, e.g. the file name: "bunny.ply: " + message.
  Status withContext(const std::string& context) const {
    if (isOk()) return *this;
    return Status(code_, context + ": " + message_);
  }

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
};

inline Status errorStatus(StatusCode code, std::string message) { return Status(code, std::move(message)); }

// LimitExceeded, "<context>: out of memory". When even that message cannot be
// allocated, the context is left out: the short message needs no heap.
Status outOfMemory(const std::string& context = std::string()) noexcept;

// A value or the Status that explains why there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}                  // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) { assert(!status_.isOk()); }  // NOLINT

  bool isOk() const noexcept { return value_.has_value(); }
  explicit operator bool() const noexcept { return isOk(); }
  const Status& status() const noexcept { return status_; }

  T& value() & { assert(isOk()); return *value_; }
  const T& value() const& { assert(isOk()); return *value_; }
  T&& value() && { assert(isOk()); return std::move(*value_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace pwmesh

// Early return on failure, for functions that themselves return Status or Result.
#define PWMESH_RETURN_IF_ERROR(expr)            \
  do {                                          \
    ::pwmesh::Status pwmesh_status_ = (expr);   \
    if (!pwmesh_status_.isOk()) return pwmesh_status_; \
  } while (0)
