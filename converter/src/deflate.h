// A zlib stream (RFC 1950) around DEFLATE data (RFC 1951), written by our own
// code so that writing a PNG needs no library. Two block kinds: stored (no
// compression, the simplest valid stream) and fixed-Huffman with greedy LZ77
// matching, which is enough for pictures with large flat areas.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh {

enum class DeflateMode {
  Stored,        // stored blocks only: the bytes as they are, in blocks of up to 65535
  FixedHuffman,  // LZ77 matches coded with the fixed Huffman tables of RFC 1951 3.2.6
};

// The Adler-32 checksum that ends a zlib stream.
uint32_t adler32(const uint8_t* data, size_t size);

// A complete zlib stream: header, DEFLATE blocks, Adler-32 of `data`.
std::vector<uint8_t> zlibCompress(const uint8_t* data, size_t size, DeflateMode mode);

}  // namespace pwmesh
