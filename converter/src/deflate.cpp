#include "deflate.h"

#include <algorithm>

namespace pwmesh {
namespace {

constexpr size_t kWindowSize = 32768;  // the largest distance DEFLATE can express
constexpr int kMinMatch = 3;
constexpr int kMaxMatch = 258;
constexpr int kHashBits = 15;
constexpr int kMaxChain = 48;          // candidates tried per position: speed against ratio
constexpr size_t kMaxStoredBlock = 65535;

// Base values and extra bits of the length codes 257..285 and distance codes 0..29 (RFC 1951 3.2.5).
constexpr uint16_t kLengthBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                      31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr uint8_t kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr uint16_t kDistanceBase[30] = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
                                        193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr uint8_t kDistanceExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

// DEFLATE packs bits from the least significant end of each byte.
class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>& out) : out_(out) {}

  void write(uint32_t value, int count) {
    for (int i = 0; i < count; ++i) {
      if (((value >> i) & 1u) != 0) current_ |= uint8_t(1u << used_);
      if (++used_ == 8) flushByte();
    }
  }
  // Huffman codes are defined most significant bit first.
  void writeCode(uint32_t code, int length) {
    for (int i = length - 1; i >= 0; --i) write((code >> i) & 1u, 1);
  }
  void alignToByte() {
    if (used_ > 0) flushByte();
  }

 private:
  void flushByte() {
    out_.push_back(current_);
    current_ = 0;
    used_ = 0;
  }
  std::vector<uint8_t>& out_;
  uint8_t current_ = 0;
  int used_ = 0;
};

// The fixed literal/length code of RFC 1951 3.2.6.
void writeFixedLiteral(BitWriter& bits, int symbol) {
  if (symbol < 144) bits.writeCode(uint32_t(0x30 + symbol), 8);
  else if (symbol < 256) bits.writeCode(uint32_t(0x190 + symbol - 144), 9);
  else if (symbol < 280) bits.writeCode(uint32_t(symbol - 256), 7);
  else bits.writeCode(uint32_t(0xC0 + symbol - 280), 8);
}

void writeMatch(BitWriter& bits, int length, int distance) {
  int code = 28;
  while (kLengthBase[code] > length) --code;
  writeFixedLiteral(bits, 257 + code);
  bits.write(uint32_t(length - kLengthBase[code]), kLengthExtra[code]);
  int dcode = 29;
  while (kDistanceBase[dcode] > distance) --dcode;
  bits.writeCode(uint32_t(dcode), 5);
  bits.write(uint32_t(distance - kDistanceBase[dcode]), kDistanceExtra[dcode]);
}

uint32_t hash3(const uint8_t* p) {
  const uint32_t v = uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16);
  return (v * 2654435761u) >> (32 - kHashBits);
}

void writeStoredBlocks(BitWriter& bits, std::vector<uint8_t>& out, const uint8_t* data, size_t size) {
  size_t pos = 0;
  do {
    const size_t n = std::min(kMaxStoredBlock, size - pos);
    const bool last = pos + n == size;
    bits.write(last ? 1u : 0u, 1);
    bits.write(0, 2);  // BTYPE 00: stored
    bits.alignToByte();
    const uint16_t len = uint16_t(n), nlen = uint16_t(~len);
    out.insert(out.end(), {uint8_t(len & 0xFF), uint8_t(len >> 8), uint8_t(nlen & 0xFF), uint8_t(nlen >> 8)});
    out.insert(out.end(), data + pos, data + pos + n);
    pos += n;
  } while (pos < size);
}

// One fixed-Huffman block holding everything: greedy matching over hash chains.
void writeFixedBlock(BitWriter& bits, const uint8_t* data, size_t size) {
  bits.write(1, 1);  // BFINAL
  bits.write(1, 2);  // BTYPE 01: fixed Huffman
  std::vector<int64_t> head(size_t(1) << kHashBits, -1);
  std::vector<int64_t> prev(kWindowSize, -1);
  auto insert = [&](size_t p) {
    if (p + kMinMatch > size) return;
    const uint32_t h = hash3(data + p);
    prev[p % kWindowSize] = head[h];
    head[h] = int64_t(p);
  };
  size_t pos = 0;
  while (pos < size) {
    int bestLength = 0;
    size_t bestDistance = 0;
    if (pos + kMinMatch <= size) {
      const size_t maxLength = std::min<size_t>(kMaxMatch, size - pos);
      int64_t candidate = head[hash3(data + pos)];
      for (int chain = 0; chain < kMaxChain && candidate >= 0; ++chain) {
        const size_t c = size_t(candidate);
        if (pos - c > kWindowSize - 1) break;  // keep distances within what DEFLATE allows
        size_t length = 0;
        while (length < maxLength && data[c + length] == data[pos + length]) ++length;
        if (int(length) > bestLength) {
          bestLength = int(length);
          bestDistance = pos - c;
          if (length == maxLength) break;
        }
        const int64_t next = prev[c % kWindowSize];
        if (next >= candidate) break;  // the slot was reused by a newer position
        candidate = next;
      }
    }
    if (bestLength >= kMinMatch) {
      writeMatch(bits, bestLength, int(bestDistance));
      for (int i = 0; i < bestLength; ++i) insert(pos + size_t(i));
      pos += size_t(bestLength);
    } else {
      writeFixedLiteral(bits, data[pos]);
      insert(pos);
      ++pos;
    }
  }
  writeFixedLiteral(bits, 256);  // end of block
}

}  // namespace

uint32_t adler32(const uint8_t* data, size_t size) {
  constexpr uint32_t kModulus = 65521;
  uint32_t a = 1, b = 0;
  for (size_t i = 0; i < size; ++i) {
    a = (a + data[i]) % kModulus;
    b = (b + a) % kModulus;
  }
  return (b << 16) | a;
}

std::vector<uint8_t> zlibCompress(const uint8_t* data, size_t size, DeflateMode mode) {
  std::vector<uint8_t> out;
  // CMF 0x78: DEFLATE with a 32K window; FLG 0x01 makes (CMF*256 + FLG) a multiple of 31.
  out.push_back(0x78);
  out.push_back(0x01);
  BitWriter bits(out);
  if (mode == DeflateMode::Stored) writeStoredBlocks(bits, out, data, size);
  else writeFixedBlock(bits, data, size);
  bits.alignToByte();
  const uint32_t check = adler32(data, size);
  out.insert(out.end(), {uint8_t(check >> 24), uint8_t(check >> 16), uint8_t(check >> 8), uint8_t(check)});
  return out;
}

}  // namespace pwmesh
