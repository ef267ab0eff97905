// A small, independent PNG reader for tests of our PNG writer: it checks the
// signature, every chunk's CRC, the IHDR fields the writer promises (8-bit RGB,
// no interlace), the zlib header and Adler-32, inflates stored and
// fixed-Huffman deflate blocks, and undoes the row filters. Written apart from
// the library (its own CRC and Adler code) so that a bug is not shared.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace pwmesh::test {

struct PngChunkInfo {
  std::string type;
  uint32_t length = 0;
};

struct DecodedPng {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // 3 bytes per pixel, rows top to bottom
  std::vector<PngChunkInfo> chunks;
  std::vector<int> blockTypes;  // the BTYPE of each deflate block
  std::string error;            // empty when the file is valid

  uint32_t pixel(int x, int y) const {
    const size_t i = (size_t(y) * size_t(width) + size_t(x)) * 3;
    return (uint32_t(rgb[i]) << 16) | (uint32_t(rgb[i + 1]) << 8) | rgb[i + 2];
  }
};

namespace png_detail {

inline uint32_t bitwiseCrc32(const uint8_t* data, size_t size) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

inline uint32_t bigEndian(const uint8_t* p) { return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3]; }

class BitReader {
 public:
  BitReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool bit(uint32_t& out) {
    if (pos_ >= size_) return false;
    out = (data_[pos_] >> used_) & 1u;
    if (++used_ == 8) {
      used_ = 0;
      ++pos_;
    }
    return true;
  }
  bool bits(int count, uint32_t& out) {  // least significant bit first
    out = 0;
    for (int i = 0; i < count; ++i) {
      uint32_t b;
      if (!bit(b)) return false;
      out |= b << i;
    }
    return true;
  }
  bool codeBits(int count, uint32_t& out) {  // Huffman codes: most significant bit first
    out = 0;
    for (int i = 0; i < count; ++i) {
      uint32_t b;
      if (!bit(b)) return false;
      out = (out << 1) | b;
    }
    return true;
  }
  void alignToByte() {
    if (used_ != 0) {
      used_ = 0;
      ++pos_;
    }
  }
  size_t bytePosition() const { return pos_; }
  void skipBytes(size_t n) { pos_ += n; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  int used_ = 0;
};

// The fixed literal/length code, one bit at a time (RFC 1951 3.2.6).
inline bool fixedLiteral(BitReader& in, int& symbol) {
  uint32_t code;
  if (!in.codeBits(7, code)) return false;
  if (code <= 0x17) return symbol = int(256 + code), true;
  uint32_t b;
  if (!in.bit(b)) return false;
  code = (code << 1) | b;
  if (code >= 0x30 && code <= 0xBF) return symbol = int(code - 0x30), true;
  if (code >= 0xC0 && code <= 0xC7) return symbol = int(280 + code - 0xC0), true;
  if (!in.bit(b)) return false;
  code = (code << 1) | b;
  if (code >= 0x190 && code <= 0x1FF) return symbol = int(144 + code - 0x190), true;
  return false;
}

inline bool inflate(const uint8_t* data, size_t size, std::vector<uint8_t>& out, std::vector<int>& blockTypes, std::string& error) {
  static const int kLengthBase[29] = {3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static const int kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const int kDistBase[30] = {1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static const int kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  BitReader in(data, size);
  for (;;) {
    uint32_t final, type;
    if (!in.bits(1, final) || !in.bits(2, type)) return error = "deflate: truncated block header", false;
    blockTypes.push_back(int(type));
    if (type == 0) {
      in.alignToByte();
      const size_t p = in.bytePosition();
      if (p + 4 > size) return error = "deflate: truncated stored header", false;
      const uint32_t len = data[p] | (uint32_t(data[p + 1]) << 8), nlen = data[p + 2] | (uint32_t(data[p + 3]) << 8);
      if ((len ^ 0xFFFFu) != nlen) return error = "deflate: stored LEN/NLEN mismatch", false;
      if (p + 4 + len > size) return error = "deflate: truncated stored data", false;
      out.insert(out.end(), data + p + 4, data + p + 4 + len);
      in.skipBytes(4 + len);
    } else if (type == 1) {
      for (;;) {
        int symbol;
        if (!fixedLiteral(in, symbol)) return error = "deflate: bad literal/length code", false;
        if (symbol < 256) {
          out.push_back(uint8_t(symbol));
          continue;
        }
        if (symbol == 256) break;
        if (symbol > 285) return error = "deflate: bad length symbol", false;
        uint32_t extra, dcode, dextra;
        if (!in.bits(kLengthExtra[symbol - 257], extra)) return error = "deflate: truncated length", false;
        const int length = kLengthBase[symbol - 257] + int(extra);
        if (!in.codeBits(5, dcode) || dcode > 29) return error = "deflate: bad distance code", false;
        if (!in.bits(kDistExtra[dcode], dextra)) return error = "deflate: truncated distance", false;
        const size_t distance = size_t(kDistBase[dcode]) + dextra;
        if (distance > out.size() || distance > 32768) return error = "deflate: distance beyond the window", false;
        for (int i = 0; i < length; ++i) out.push_back(out[out.size() - distance]);
      }
    } else {
      return error = "deflate: block type " + std::to_string(type) + " is not read by this test reader", false;
    }
    if (final) return true;
  }
}

inline uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return uint8_t(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

}  // namespace png_detail

inline DecodedPng readPng(const std::vector<uint8_t>& file) {
  using namespace png_detail;
  DecodedPng png;
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (file.size() < 8 || !std::equal(kSignature, kSignature + 8, file.begin())) return png.error = "bad signature", png;
  std::vector<uint8_t> zlib;
  size_t p = 8;
  bool sawEnd = false;
  while (p < file.size()) {
    if (p + 12 > file.size()) return png.error = "truncated chunk", png;
    const uint32_t length = bigEndian(&file[p]);
    if (p + 12 + length > file.size()) return png.error = "chunk runs past the end", png;
    const std::string type(file.begin() + long(p) + 4, file.begin() + long(p) + 8);
    const uint8_t* payload = &file[p + 8];
    if (bitwiseCrc32(&file[p + 4], 4 + length) != bigEndian(payload + length)) return png.error = "bad CRC in " + type, png;
    png.chunks.push_back({type, length});
    if (type == "IHDR") {
      if (length != 13) return png.error = "IHDR length", png;
      png.width = int(bigEndian(payload));
      png.height = int(bigEndian(payload + 4));
      if (payload[8] != 8 || payload[9] != 2 || payload[10] != 0 || payload[11] != 0 || payload[12] != 0)
        return png.error = "IHDR is not 8-bit RGB, deflate, no interlace", png;
    } else if (type == "IDAT") {
      zlib.insert(zlib.end(), payload, payload + length);
    } else if (type == "IEND") {
      sawEnd = true;
    }
    p += 12 + length;
  }
  if (png.chunks.empty() || png.chunks.front().type != "IHDR") return png.error = "IHDR is not first", png;
  if (!sawEnd || png.chunks.back().type != "IEND") return png.error = "IEND is not last", png;
  if (zlib.size() < 6) return png.error = "no image data", png;
  if ((zlib[0] & 0x0F) != 8 || ((zlib[0] << 8) | zlib[1]) % 31 != 0 || (zlib[1] & 0x20) != 0) return png.error = "bad zlib header", png;
  std::vector<uint8_t> raw;
  if (!inflate(zlib.data() + 2, zlib.size() - 6, raw, png.blockTypes, png.error)) return png;
  uint32_t a = 1, b = 0;
  for (uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  if (((b << 16) | a) != bigEndian(&zlib[zlib.size() - 4])) return png.error = "bad Adler-32", png;

  const size_t rowBytes = size_t(png.width) * 3;
  if (raw.size() != (rowBytes + 1) * size_t(png.height)) return png.error = "image data has the wrong size", png;
  png.rgb.assign(rowBytes * size_t(png.height), 0);
  for (int y = 0; y < png.height; ++y) {
    const uint8_t filter = raw[size_t(y) * (rowBytes + 1)];
    const uint8_t* in = &raw[size_t(y) * (rowBytes + 1) + 1];
    uint8_t* row = &png.rgb[size_t(y) * rowBytes];
    const uint8_t* above = y > 0 ? row - rowBytes : nullptr;
    if (filter > 4) return png.error = "bad filter type", png;
    for (size_t i = 0; i < rowBytes; ++i) {
      const int left = i >= 3 ? row[i - 3] : 0, up = above ? above[i] : 0, corner = above && i >= 3 ? above[i - 3] : 0;
      const int predicted = filter == 1 ? left : filter == 2 ? up : filter == 3 ? (left + up) / 2 : filter == 4 ? paeth(left, up, corner) : 0;
      row[i] = uint8_t(in[i] + predicted);
    }
  }
  return png;
}

}  // namespace pwmesh::test
