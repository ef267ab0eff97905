#include "pwmesh/png_writer.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "deflate.h"

namespace pwmesh {
namespace {

constexpr uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
constexpr int kBytesPerPixel = 3;

std::array<uint32_t, 256> makeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

void appendBigEndian(std::vector<uint8_t>& out, uint32_t v) {
  out.insert(out.end(), {uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)});
}

void appendChunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& payload) {
  appendBigEndian(out, uint32_t(payload.size()));
  const size_t typeAt = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), payload.begin(), payload.end());
  // The CRC covers the type and the payload, not the length.
  appendBigEndian(out, crc32(out.data() + typeAt, 4 + payload.size()));
}

uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return uint8_t(a);
  return pb <= pc ? uint8_t(b) : uint8_t(c);
}

// One row filtered with PNG filter `type` (0 None, 1 Sub, 2 Up, 3 Average, 4 Paeth).
void filterRow(int type, const uint8_t* row, const uint8_t* above, size_t length, uint8_t* out) {
  for (size_t i = 0; i < length; ++i) {
    const int a = i >= kBytesPerPixel ? row[i - kBytesPerPixel] : 0;
    const int b = above ? above[i] : 0;
    const int c = above && i >= kBytesPerPixel ? above[i - kBytesPerPixel] : 0;
    int predicted = 0;
    switch (type) {
      case 1: predicted = a; break;
      case 2: predicted = b; break;
      case 3: predicted = (a + b) / 2; break;
      case 4: predicted = paeth(a, b, c); break;
      default: break;
    }
    out[i] = uint8_t(row[i] - predicted);
  }
}

// The filtered scanlines: each row gets the filter whose output has the smallest
// sum of absolute (signed) values, the usual heuristic for photographic rows.
std::vector<uint8_t> filteredScanlines(const RgbImage& image, bool chooseFilters) {
  const size_t rowBytes = size_t(image.width()) * kBytesPerPixel;
  std::vector<uint8_t> out;
  out.reserve((rowBytes + 1) * size_t(image.height()));
  std::vector<uint8_t> candidate(rowBytes), best(rowBytes);
  const uint8_t* pixels = image.bytes().data();
  for (int y = 0; y < image.height(); ++y) {
    const uint8_t* row = pixels + size_t(y) * rowBytes;
    const uint8_t* above = y > 0 ? row - rowBytes : nullptr;
    int bestType = 0;
    if (!chooseFilters) {
      best.assign(row, row + rowBytes);
    } else {
      uint64_t bestCost = UINT64_MAX;
      for (int type = 0; type <= 4; ++type) {
        filterRow(type, row, above, rowBytes, candidate.data());
        uint64_t cost = 0;
        for (uint8_t v : candidate) cost += uint64_t(std::abs(int(int8_t(v))));
        if (cost < bestCost) {
          bestCost = cost;
          bestType = type;
          best.swap(candidate);
        }
      }
    }
    out.push_back(uint8_t(bestType));
    out.insert(out.end(), best.begin(), best.end());
  }
  return out;
}

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};

}  // namespace

uint32_t crc32(const uint8_t* data, size_t size, uint32_t previous) {
  static const std::array<uint32_t, 256> kTable = makeCrcTable();
  uint32_t c = previous ^ 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = kTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<uint8_t> encodePng(const RgbImage& image, PngCompression compression) {
  std::vector<uint8_t> png(kSignature, kSignature + 8);
  std::vector<uint8_t> header;
  appendBigEndian(header, uint32_t(image.width()));
  appendBigEndian(header, uint32_t(image.height()));
  // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
  header.insert(header.end(), {8, 2, 0, 0, 0});
  appendChunk(png, "IHDR", header);
  const bool compact = compression == PngCompression::Compact;
  const std::vector<uint8_t> scanlines = filteredScanlines(image, compact);
  appendChunk(png, "IDAT", zlibCompress(scanlines.data(), scanlines.size(), compact ? DeflateMode::FixedHuffman : DeflateMode::Stored));
  appendChunk(png, "IEND", {});
  return png;
}

Status writePngFile(const std::string& path, const RgbImage& image, PngCompression compression) {
  if (image.width() <= 0 || image.height() <= 0) return Status(StatusCode::InvalidArgument, path + ": the picture is empty");
  const std::vector<uint8_t> png = encodePng(image, compression);
  std::unique_ptr<FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
  if (!f) return Status(StatusCode::IoError, path + ": cannot open for writing");
  if (std::fwrite(png.data(), 1, png.size(), f.get()) != png.size() || std::fflush(f.get()) != 0)
    return Status(StatusCode::IoError, path + ": write failed");
  return Status::ok();
}

}  // namespace pwmesh
