#include <cmath>
#include <cstring>
#include <string>

#include "pwmesh/codec/format.h"

namespace pwmesh::codec {
namespace {

void putU32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void putF32(std::vector<uint8_t>& out, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  putU32(out, v);
}
uint32_t getU32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
float getF32(const uint8_t* p) {
  uint32_t v = getU32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}
Status corrupt(const std::string& what) { return Status(StatusCode::Corrupt, "stream header: " + what); }

}  // namespace

std::vector<int32_t> attributeMaxima(const StreamHeader& header) {
  std::vector<int32_t> out;
  for (const AttributeDescriptor& a : header.attributes) {
    const int32_t gridMax = a.kind == AttributeKind::Integer ? -1 : static_cast<int32_t>((1u << a.bits) - 1u);
    for (int c = 0; c < a.codedComponents(); ++c)
      out.push_back(a.kind == AttributeKind::Octahedral && c == 2 ? 1 : gridMax);  // tangent w sign is 0 or 1
  }
  return out;
}

size_t StreamHeader::byteSize() const {
  size_t n = kHeaderFixedBytes + kLevelEntryBytes * levels.size() + 1;
  for (const AttributeDescriptor& a : attributes) {
    n += 1 + a.name.size() + 1 + 1 + 1 + 1 + 2;
    if (a.kind == AttributeKind::Quantized) n += 4 * (size_t(a.components) + 1);
  }
  return n;
}

std::vector<uint8_t> writeStreamHeader(const StreamHeader& h) {
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  out.push_back(h.versionMajor);
  out.push_back(h.versionMinor);
  out.push_back(static_cast<uint8_t>(h.grid.bits));
  out.push_back(h.flags);
  for (float o : h.grid.origin) putF32(out, o);
  putF32(out, h.grid.range);
  putU32(out, static_cast<uint32_t>(h.levels.size()));
  for (const LevelEntry& e : h.levels) {
    putU32(out, e.vertexCount);
    putU32(out, e.wedgeCount);
    putU32(out, e.triangleCount);
    putU32(out, e.byteLength);
  }
  out.push_back(static_cast<uint8_t>(h.attributes.size()));
  for (const AttributeDescriptor& a : h.attributes) {
    out.push_back(static_cast<uint8_t>(a.name.size()));
    out.insert(out.end(), a.name.begin(), a.name.end());
    out.push_back(static_cast<uint8_t>(a.kind));
    out.push_back(a.components);
    out.push_back(a.bits);
    out.push_back(a.normalized ? 1 : 0);
    out.push_back(static_cast<uint8_t>(a.componentType & 0xFF));
    out.push_back(static_cast<uint8_t>(a.componentType >> 8));
    if (a.kind == AttributeKind::Quantized) {
      for (int c = 0; c < a.components; ++c) putF32(out, a.minimum[c]);
      putF32(out, a.range);
    }
  }
  return out;
}

Result<StreamHeader> readStreamHeader(const uint8_t* data, size_t size, const DecodeLimits& limits) {
  if (size < kHeaderFixedBytes) return Status(StatusCode::Truncated, "stream header: only " + std::to_string(size) + " bytes");
  if (std::memcmp(data, kMagic, 4) != 0) return corrupt("bad magic (not a pwmesh stream)");
  StreamHeader h;
  h.versionMajor = data[4];
  h.versionMinor = data[5];
  if (h.versionMajor != kVersionMajor)
    return Status(StatusCode::UnsupportedVersion, "stream version " + std::to_string(h.versionMajor) + "." +
                                                      std::to_string(h.versionMinor) + " is not supported (this decoder reads " +
                                                      std::to_string(kVersionMajor) + ".x)");
  h.grid.bits = data[6];
  h.flags = data[7];
  if (h.grid.bits < kMinQuantBits || h.grid.bits > kMaxQuantBits)
    return corrupt("quantization bits " + std::to_string(h.grid.bits) + " outside 4..20");
  for (int a = 0; a < 3; ++a) h.grid.origin[a] = getF32(data + 8 + 4 * a);
  h.grid.range = getF32(data + 20);
  if (!std::isfinite(h.grid.origin[0]) || !std::isfinite(h.grid.origin[1]) || !std::isfinite(h.grid.origin[2]) ||
      !std::isfinite(h.grid.range) || !(h.grid.range > 0))
    return corrupt("grid origin or range is not a finite positive number");
  const uint32_t levelCount = getU32(data + 24);
  if (levelCount == 0 || levelCount > kMaxLevels) return corrupt("level count " + std::to_string(levelCount) + " outside 1..64");
  if (size < kHeaderFixedBytes + kLevelEntryBytes * levelCount)
    return Status(StatusCode::Truncated, "stream header: level table needs " +
                                             std::to_string(kHeaderFixedBytes + kLevelEntryBytes * levelCount) + " bytes");
  h.levels.resize(levelCount);
  const uint8_t* p = data + kHeaderFixedBytes;
  for (uint32_t i = 0; i < levelCount; ++i, p += kLevelEntryBytes) {
    LevelEntry& e = h.levels[i];
    e.vertexCount = getU32(p);
    e.wedgeCount = getU32(p + 4);
    e.triangleCount = getU32(p + 8);
    e.byteLength = getU32(p + 12);
    if (e.vertexCount > limits.maxVertices || e.wedgeCount > limits.maxVertices || e.triangleCount > limits.maxTriangles)
      return Status(StatusCode::LimitExceeded, "level " + std::to_string(i) + " declares " + std::to_string(e.vertexCount) +
                                                   " vertices and " + std::to_string(e.triangleCount) + " triangles, over the decoder's limits");
    if (e.wedgeCount < e.vertexCount) return corrupt("level " + std::to_string(i) + " has fewer wedges than vertices");
    if (i == 0) continue;
    // A refinement adds n vertices, each replacing one or two triangles by two or
    // three (n..2n more triangles) and bringing one or two wedges.
    const LevelEntry& prev = h.levels[i - 1];
    const uint64_t added = uint64_t(e.vertexCount) - prev.vertexCount;
    if (e.vertexCount <= prev.vertexCount || added > 3ull * prev.triangleCount ||
        e.triangleCount < prev.triangleCount + added || e.triangleCount > prev.triangleCount + 2 * added ||
        e.wedgeCount < prev.wedgeCount + added || e.wedgeCount > prev.wedgeCount + 2 * added)
      return corrupt("level " + std::to_string(i) + " counts are inconsistent with level " + std::to_string(i - 1));
  }
  // Attribute descriptors.
  const uint8_t* end = data + size;
  auto need = [&](size_t n) { return size_t(end - p) >= n; };
  if (!need(1)) return Status(StatusCode::Truncated, "stream header: attribute table is cut off");
  const uint32_t attributeCount = *p++;
  if (attributeCount > kMaxAttributes) return corrupt("more than 32 attributes");
  for (uint32_t i = 0; i < attributeCount; ++i) {
    AttributeDescriptor a;
    if (!need(1)) return Status(StatusCode::Truncated, "stream header: attribute table is cut off");
    const size_t nameLength = *p++;
    if (nameLength == 0 || nameLength > kMaxAttributeNameBytes) return corrupt("attribute name length out of range");
    if (!need(nameLength + 6)) return Status(StatusCode::Truncated, "stream header: attribute table is cut off");
    a.name.assign(reinterpret_cast<const char*>(p), nameLength);
    p += nameLength;
    const uint8_t kind = *p++;
    a.components = *p++;
    a.bits = *p++;
    a.normalized = *p++ != 0;
    a.componentType = static_cast<uint16_t>(p[0] | (p[1] << 8));
    p += 2;
    if (kind > 2) return corrupt("unknown attribute kind " + std::to_string(kind));
    a.kind = static_cast<AttributeKind>(kind);
    if (a.components < 1 || a.components > 4) return corrupt("attribute " + a.name + " has " + std::to_string(a.components) + " components");
    if (a.kind == AttributeKind::Octahedral && a.components < 3) return corrupt("octahedral attribute " + a.name + " needs 3 or 4 components");
    if (a.kind != AttributeKind::Integer && (a.bits < 2 || a.bits > 24)) return corrupt("attribute " + a.name + " has " + std::to_string(a.bits) + " bits");
    if (a.kind == AttributeKind::Quantized) {
      if (!need(4 * (size_t(a.components) + 1))) return Status(StatusCode::Truncated, "stream header: attribute table is cut off");
      for (int c = 0; c < a.components; ++c, p += 4) a.minimum[c] = getF32(p);
      a.range = getF32(p);
      p += 4;
      bool finite = std::isfinite(a.range) && a.range > 0;
      for (int c = 0; c < a.components; ++c) finite = finite && std::isfinite(a.minimum[c]);
      if (!finite) return corrupt("attribute " + a.name + " has a non-finite quantization range");
    }
    h.attributes.push_back(std::move(a));
  }
  if (h.attributes.empty()) {
    for (const LevelEntry& e : h.levels)
      if (e.wedgeCount != e.vertexCount) return corrupt("wedges without attributes");
  }
  if (h.levels[0].byteLength < h.byteSize()) return corrupt("level 0 is shorter than the header");
  return h;
}

}  // namespace pwmesh::codec
