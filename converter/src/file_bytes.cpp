#include "file_bytes.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>
#include <filesystem>

namespace pwmesh {
namespace {

// Inputs beyond this size are refused rather than read: no mesh pwmesh is
// meant for comes close, and it keeps a mistaken path from filling memory.
constexpr uintmax_t kMaxInputBytes = uintmax_t(4) << 30;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

Result<FilePtr> openForReading(const std::string& path, uintmax_t& size) {
  std::error_code ec;
  std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    return errorStatus(StatusCode::IoError, path + ": cannot open: no such file");
  if (std::filesystem::is_directory(st))
    return errorStatus(StatusCode::IoError, path + ": cannot open: it is a directory");
  size = std::filesystem::file_size(path, ec);
  if (ec) return errorStatus(StatusCode::IoError, path + ": cannot open: " + ec.message());
  if (size > kMaxInputBytes)
    return errorStatus(StatusCode::LimitExceeded,
                       path + ": file is " + std::to_string(size) + " bytes, more than the 4 GiB pwmesh reads");
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) return errorStatus(StatusCode::IoError, path + ": cannot open: " + std::strerror(errno));
  return f;
}

Result<std::string> readUpTo(const std::string& path, size_t maxBytes) {
  uintmax_t size = 0;
  Result<FilePtr> f = openForReading(path, size);
  if (!f) return f.status();
  std::string bytes(static_cast<size_t>(size < maxBytes ? size : maxBytes), '\0');
  size_t got = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f->get());
  if (got != bytes.size())
    return errorStatus(StatusCode::IoError, path + ": read error after " + std::to_string(got) + " bytes");
  return bytes;
}

}  // namespace

Result<std::string> loadFileBytes(const std::string& path) { return readUpTo(path, SIZE_MAX); }

Result<std::string> loadFilePrefix(const std::string& path, size_t maxBytes) { return readUpTo(path, maxBytes); }

}  // namespace pwmesh
