// Writing RGB pictures as PNG files with our own encoder: 8-bit truecolour,
// no interlacing, one IDAT chunk, the CRC-32s and the zlib stream computed here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/rgb_image.h"
#include "pwmesh/status.h"

namespace pwmesh {

enum class PngCompression {
  Stored,   // uncompressed deflate blocks: large, but trivially checkable
  Compact,  // per-row filters plus fixed-Huffman LZ77: several times smaller
};

// The CRC-32 of PNG chunks (ISO 3309, as in zlib): pass the previous value to continue a running CRC.
uint32_t crc32(const uint8_t* data, size_t size, uint32_t previous = 0);

std::vector<uint8_t> encodePng(const RgbImage& image, PngCompression compression = PngCompression::Compact);
Status writePngFile(const std::string& path, const RgbImage& image, PngCompression compression = PngCompression::Compact);

}  // namespace pwmesh
