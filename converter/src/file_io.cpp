#include "pwmesh/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

namespace pwmesh {
namespace {

// Inputs beyond this size are refused rather than read: no mesh pwmesh is
// meant for comes close, and it keeps a mistaken path from filling memory.
constexpr uintmax_t kMaxInputBytes = uintmax_t(4) << 30;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

std::string errnoText() { return std::strerror(errno); }

// Opens a regular file of at most maxBytes and tells its size.
Result<FilePtr> openForReading(const std::string& path, uintmax_t maxBytes, uintmax_t& size) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return errorStatus(StatusCode::IoError, path + ": cannot open: file not found");
  if (!std::filesystem::is_regular_file(status)) return errorStatus(StatusCode::IoError, path + ": cannot open: not a regular file");
  size = std::filesystem::file_size(path, ec);
  if (ec) return errorStatus(StatusCode::IoError, path + ": cannot read its size: " + ec.message());
  if (size > maxBytes)
    return errorStatus(StatusCode::LimitExceeded,
                       path + ": file is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(maxBytes));
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) return errorStatus(StatusCode::IoError, path + ": cannot open: " + errnoText());
  return file;
}

// Reads the first `count` bytes of an open file into `out`.
Status readInto(std::FILE* file, const std::string& path, char* out, size_t count) {
  const size_t got = count ? std::fread(out, 1, count, file) : 0;
  if (got != count)
    return errorStatus(StatusCode::IoError, path + ": read failed after " + std::to_string(got) + " bytes (file shrank or I/O error)");
  return Status::ok();
}

Result<std::string> readUpTo(const std::string& path, size_t maxBytes) {
  uintmax_t size = 0;
  Result<FilePtr> file = openForReading(path, kMaxInputBytes, size);
  if (!file) return file.status();
  std::string bytes(static_cast<size_t>(size < maxBytes ? size : maxBytes), '\0');
  PWMESH_RETURN_IF_ERROR(readInto(file->get(), path, bytes.data(), bytes.size()));
  return bytes;
}

}  // namespace

Result<std::vector<uint8_t>> readFileBytes(const std::string& path, size_t maxBytes) {
  uintmax_t size = 0;
  Result<FilePtr> file = openForReading(path, maxBytes, size);
  if (!file) return file.status();
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  PWMESH_RETURN_IF_ERROR(readInto(file->get(), path, reinterpret_cast<char*>(bytes.data()), bytes.size()));
  return bytes;
}

Result<std::string> loadFileBytes(const std::string& path) { return readUpTo(path, SIZE_MAX); }

Result<std::string> loadFilePrefix(const std::string& path, size_t maxBytes) { return readUpTo(path, maxBytes); }

Status writeFileBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) return errorStatus(StatusCode::IoError, path + ": cannot open for writing: " + errnoText());
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
    return errorStatus(StatusCode::IoError, path + ": write failed: " + errnoText());
  std::FILE* raw = file.release();
  if (std::fclose(raw) != 0) return errorStatus(StatusCode::IoError, path + ": write failed: " + errnoText());
  return Status::ok();
}

}  // namespace pwmesh
