#include "pwmesh/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

namespace pwmesh {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

std::string errnoText() { return std::strerror(errno); }

}  // namespace

Result<std::vector<uint8_t>> readFileBytes(const std::string& path, size_t maxBytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    return errorStatus(StatusCode::IoError, path + ": cannot open: file not found");
  if (!std::filesystem::is_regular_file(status))
    return errorStatus(StatusCode::IoError, path + ": cannot open: not a regular file");
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return errorStatus(StatusCode::IoError, path + ": cannot read its size: " + ec.message());
  if (size > maxBytes)
    return errorStatus(StatusCode::LimitExceeded, path + ": file is " + std::to_string(size) +
                                                      " bytes, more than the limit of " +
                                                      std::to_string(maxBytes));
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) return errorStatus(StatusCode::IoError, path + ": cannot open: " + errnoText());
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (!bytes.empty() && std::fread(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
    return errorStatus(StatusCode::IoError, path + ": read failed (file shrank or I/O error)");
  return bytes;
}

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
