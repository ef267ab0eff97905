// The header of a PLY file: its format and the elements and properties it
// declares. Parsed separately from the body so that the sizes it promises can
// be checked against the file before any of them is allocated.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

int plyTypeSize(PlyType type);
bool plyTypeIsInteger(PlyType type);
const char* plyTypeName(PlyType type);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  // of the value, or of a list's items
  bool isList = false;
  PlyType countType = PlyType::UInt8;  // lists only
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  int findProperty(std::string_view name) const;  // -1 if absent
  // The fewest bytes one entry can take: every list empty, and in ASCII every
  // value one character plus one separator.
  uint64_t minimumEntryBytes(PlyFormat format) const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t dataOffset = 0;  // first byte after the end_header line
  size_t dataLine = 0;    // line number of that byte (ASCII files)
};

// Parses the header; errors say which header line is wrong (no file name).
Result<PlyHeader> parsePlyHeader(std::string_view file);

}  // namespace pwmesh
