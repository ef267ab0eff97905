#include "stream_file.h"

#include <cstdio>
#include <memory>

namespace pwmesh::cli {
namespace {
struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};
}  // namespace

Result<std::vector<uint8_t>> readStreamFile(const std::string& path) {
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) return Status(StatusCode::IoError, path + ": cannot open");
  if (std::fseek(f.get(), 0, SEEK_END) != 0) return Status(StatusCode::IoError, path + ": cannot seek");
  const long size = std::ftell(f.get());
  if (size < 0) return Status(StatusCode::IoError, path + ": cannot tell its size");
  if (uint64_t(size) > kMaxStreamFileBytes) return Status(StatusCode::LimitExceeded, path + ": file is larger than 2 GiB");
  std::rewind(f.get());
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (!bytes.empty() && std::fread(bytes.data(), 1, bytes.size(), f.get()) != bytes.size())
    return Status(StatusCode::IoError, path + ": read failed");
  return bytes;
}

Status writeStreamFile(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
  if (!f) return Status(StatusCode::IoError, path + ": cannot open for writing");
  if (std::fwrite(bytes.data(), 1, bytes.size(), f.get()) != bytes.size() || std::fflush(f.get()) != 0)
    return Status(StatusCode::IoError, path + ": write failed");
  return Status::ok();
}

}  // namespace pwmesh::cli
