#include <cmath>
#include <cstring>
#include <string>

#include "pwmesh/codec/format.h"

namespace pwmesh::codec {
namespace {

// What entry i >= 1 of the level table is coded against (spec A.3), from the
// entries before it: a level adds about 3/8 of the vertices it starts from,
// and costs about 7/8 of the previous level's bytes per new vertex (level 0's
// payload per base vertex, for level 1).
struct LevelPrediction {
  uint32_t added = 0;
  uint32_t lastAdded = 0, lastLength = 0;
  LevelPrediction(const std::vector<LevelEntry>& levels, size_t i, uint32_t basePayload) {
    const LevelEntry& p = levels[i - 1];
    added = static_cast<uint32_t>((3 * uint64_t(p.vertexCount) + 4) / 8);
    lastAdded = i == 1 ? p.vertexCount : p.vertexCount - levels[i - 2].vertexCount;
    lastLength = i == 1 ? basePayload : p.byteLength;
  }
  uint64_t bytes(uint32_t addedVertices) const {
    if (lastAdded == 0) return 0;
    const unsigned __int128 n = static_cast<unsigned __int128>(addedVertices) * lastLength * 7;
    return static_cast<uint64_t>(n / (uint64_t(8) * lastAdded));
  }
};

void putU32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void putF32(std::vector<uint8_t>& out, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  putU32(out, v);
}
// Unsigned LEB128: 7 bits a byte, low bits first, high bit set on all but the last.
void putVarint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}
// Signed integers as unsigned varints: 0, -1, 1, -2, ... as 0, 1, 2, 3, ...
uint64_t zigzag(int64_t v) { return v < 0 ? (uint64_t(-(v + 1)) << 1) | 1u : uint64_t(v) << 1; }
int64_t unzigzag(uint64_t z) { return (z & 1u) ? -int64_t(z >> 1) - 1 : int64_t(z >> 1); }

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
Status truncated(const std::string& what) { return Status(StatusCode::Truncated, "stream header: " + what); }

// Reads bytes from [p, end), refusing to pass end.
struct Cursor {
  const uint8_t* p;
  const uint8_t* end;
  bool cutOff = false;  // a varint failed at the end of the bytes, not on its own (malformed)
  bool need(size_t n) const { return size_t(end - p) >= n; }
  // A varint of at most 5 bytes that fits 32 bits.
  bool varint(uint32_t& out) {
    uint64_t v = 0;
    if (!varint64(v, 5) || v > UINT32_MAX) return false;
    out = static_cast<uint32_t>(v);
    return true;
  }
  // A varint of at most `maxBytes` bytes (<= 9, so that it fits 63 bits).
  bool varint64(uint64_t& out, int maxBytes = 9) {
    uint64_t v = 0;
    for (int shift = 0; shift < 7 * maxBytes; shift += 7) {
      if (p >= end) {
        cutOff = true;
        return false;
      }
      const uint8_t b = *p++;
      v |= uint64_t(b & 0x7F) << shift;
      if (!(b & 0x80)) {
        out = v;
        return true;
      }
    }
    return false;
  }
};

// Why a varint of the level table could not be read: the bytes end (more may
// come), or it is longer than its type allows (no more bytes will mend it).
Status tableError(const Cursor& c) {
  return c.cutOff ? truncated("level table is cut off") : corrupt("level table holds a malformed number");
}

std::vector<uint8_t> serialize(const StreamHeader& h, size_t basePayload) {
  std::vector<uint8_t> out(kMagic, kMagic + 4);
  out.push_back(h.versionMajor);
  out.push_back(h.versionMinor);
  out.push_back(static_cast<uint8_t>(h.grid.bits));
  out.push_back(h.flags);
  for (float o : h.grid.origin) putF32(out, o);
  putF32(out, h.grid.range);
  out.push_back(static_cast<uint8_t>(h.levels.size()));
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
  // Level table: level 0 in full, later levels as growth over the previous
  // one, against predictions (LevelPrediction).
  const bool wedges = !h.attributes.empty();
  for (size_t i = 0; i < h.levels.size(); ++i) {
    const LevelEntry& e = h.levels[i];
    if (i == 0) {
      putVarint(out, e.vertexCount);
      putVarint(out, e.triangleCount);
      if (wedges) putVarint(out, e.wedgeCount - e.vertexCount);
      putVarint(out, basePayload);
    } else {
      const LevelEntry& p = h.levels[i - 1];
      const uint32_t added = e.vertexCount - p.vertexCount;
      const uint32_t extraTriangles = e.triangleCount - p.triangleCount - added, extraWedges = e.wedgeCount - p.wedgeCount - added;
      const bool closed = extraTriangles == added, seamless = !wedges || extraWedges == 0;
      const LevelPrediction predicted(h.levels, i, static_cast<uint32_t>(basePayload));
      const uint64_t flags = (closed ? 1u : 0u) | (wedges && seamless ? 2u : 0u);
      putVarint(out, (zigzag(int64_t(added) - int64_t(predicted.added)) << (wedges ? 2 : 1)) | flags);
      if (!closed) putVarint(out, extraTriangles);
      if (!seamless) putVarint(out, extraWedges);
      putVarint(out, zigzag(int64_t(e.byteLength) - int64_t(predicted.bytes(added))));
    }
  }
  return out;
}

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

std::vector<uint8_t> writeStreamHeader(StreamHeader& h, size_t basePayloadBytes) {
  std::vector<uint8_t> out = serialize(h, basePayloadBytes);
  h.headerBytes = out.size();
  h.levels[0].byteLength = static_cast<uint32_t>(out.size() + basePayloadBytes);
  return out;
}

Result<StreamHeader> readStreamHeader(const uint8_t* data, size_t size, const DecodeLimits& limits) {
  if (size < kHeaderFixedBytes) return truncated("only " + std::to_string(size) + " bytes");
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
  if (h.grid.bits < kMinQuantBits || h.grid.bits > kMaxQuantBits) return corrupt("quantization bits " + std::to_string(h.grid.bits) + " outside 4..20");
  for (int a = 0; a < 3; ++a) h.grid.origin[a] = getF32(data + 8 + 4 * a);
  h.grid.range = getF32(data + 20);
  if (!std::isfinite(h.grid.origin[0]) || !std::isfinite(h.grid.origin[1]) || !std::isfinite(h.grid.origin[2]) ||
      !std::isfinite(h.grid.range) || !(h.grid.range > 0))
    return corrupt("grid origin or range is not a finite positive number");
  const uint32_t levelCount = data[24];
  if (levelCount == 0 || levelCount > kMaxLevels) return corrupt("level count " + std::to_string(levelCount) + " outside 1..64");

  Cursor c{data + kHeaderFixedBytes, data + size};
  if (!c.need(1)) return truncated("attribute table is cut off");
  const uint32_t attributeCount = *c.p++;
  if (attributeCount > kMaxAttributes) return corrupt("more than 32 attributes");
  for (uint32_t i = 0; i < attributeCount; ++i) {
    AttributeDescriptor a;
    if (!c.need(1)) return truncated("attribute table is cut off");
    const size_t nameLength = *c.p++;
    if (nameLength == 0 || nameLength > kMaxAttributeNameBytes) return corrupt("attribute name length out of range");
    if (!c.need(nameLength + 6)) return truncated("attribute table is cut off");
    a.name.assign(reinterpret_cast<const char*>(c.p), nameLength);
    c.p += nameLength;
    const uint8_t kind = *c.p++;
    a.components = *c.p++;
    a.bits = *c.p++;
    a.normalized = *c.p++ != 0;
    a.componentType = static_cast<uint16_t>(c.p[0] | (c.p[1] << 8));
    c.p += 2;
    if (kind > 2) return corrupt("unknown attribute kind " + std::to_string(kind));
    a.kind = static_cast<AttributeKind>(kind);
    if (a.components < 1 || a.components > 4) return corrupt("attribute " + a.name + " has " + std::to_string(a.components) + " components");
    if (a.kind == AttributeKind::Octahedral && a.components < 3) return corrupt("octahedral attribute " + a.name + " needs 3 or 4 components");
    if (a.kind != AttributeKind::Integer && (a.bits < 2 || a.bits > 24)) return corrupt("attribute " + a.name + " has " + std::to_string(a.bits) + " bits");
    if (a.kind == AttributeKind::Quantized) {
      if (!c.need(4 * (size_t(a.components) + 1))) return truncated("attribute table is cut off");
      for (int k = 0; k < a.components; ++k, c.p += 4) a.minimum[k] = getF32(c.p);
      a.range = getF32(c.p);
      c.p += 4;
      bool finite = std::isfinite(a.range) && a.range > 0;
      for (int k = 0; k < a.components; ++k) finite = finite && std::isfinite(a.minimum[k]);
      if (!finite) return corrupt("attribute " + a.name + " has a non-finite quantization range");
    }
    h.attributes.push_back(std::move(a));
  }

  const bool wedges = !h.attributes.empty();
  h.levels.resize(levelCount);
  uint32_t basePayload = 0;
  for (uint32_t i = 0; i < levelCount; ++i) {
    LevelEntry& e = h.levels[i];
    uint32_t a = 0, b = 0, w = 0, bytes = 0;
    if (i == 0) {
      if (!c.varint(a) || !c.varint(b) || (wedges && !c.varint(w)) || !c.varint(bytes)) return tableError(c);
      e.vertexCount = a;
      e.triangleCount = b;
      if (uint64_t(a) + w > UINT32_MAX) return corrupt("level 0's wedge count does not fit 32 bits");
      e.wedgeCount = a + w;
      basePayload = bytes;
    } else {
      const LevelEntry& p = h.levels[i - 1];
      const LevelPrediction predicted(h.levels, i, basePayload);
      uint64_t first = 0, byteResidual = 0;
      const int flagBits = wedges ? 2 : 1;
      if (!c.varint64(first)) return tableError(c);
      const int64_t added = int64_t(predicted.added) + unzigzag(first >> flagBits);
      if (added < 1 || added > int64_t(UINT32_MAX)) return corrupt("level " + std::to_string(i) + " adds no vertices or too many");
      a = static_cast<uint32_t>(added);
      b = a;
      if (!(first & 1u) && !c.varint(b)) return tableError(c);
      if (wedges && !(first & 2u) && !c.varint(w)) return tableError(c);
      if (!c.varint64(byteResidual)) return tableError(c);
      const int64_t length = int64_t(predicted.bytes(a)) + unzigzag(byteResidual);
      if (length < 0 || length > int64_t(UINT32_MAX)) return corrupt("level " + std::to_string(i) + " byte length out of range");
      bytes = static_cast<uint32_t>(length);
      // A refinement adds n vertices, each replacing one or two triangles by two
      // or three (n..2n more triangles) and bringing one or two wedges.
      if (a == 0 || b > a || w > a || a > 3ull * p.triangleCount)
        return corrupt("level " + std::to_string(i) + " counts are inconsistent with level " + std::to_string(i - 1));
      const uint64_t v = uint64_t(p.vertexCount) + a, t = uint64_t(p.triangleCount) + a + b, wc = uint64_t(p.wedgeCount) + a + w;
      if (v > UINT32_MAX || t > UINT32_MAX || wc > UINT32_MAX) return corrupt("level counts overflow");
      e.vertexCount = static_cast<uint32_t>(v);
      e.triangleCount = static_cast<uint32_t>(t);
      e.wedgeCount = static_cast<uint32_t>(wc);
      e.byteLength = bytes;
    }
    if (!wedges) e.wedgeCount = e.vertexCount;
    if (e.vertexCount > limits.maxVertices || e.wedgeCount > limits.maxVertices || e.triangleCount > limits.maxTriangles)
      return Status(StatusCode::LimitExceeded, "level " + std::to_string(i) + " declares " + std::to_string(e.vertexCount) +
                                                   " vertices and " + std::to_string(e.triangleCount) + " triangles, over the decoder's limits");
  }
  h.headerBytes = size_t(c.p - data);
  if (uint64_t(h.headerBytes) + basePayload > UINT32_MAX) return corrupt("level 0 is too long");
  h.levels[0].byteLength = static_cast<uint32_t>(h.headerBytes + basePayload);
  return h;
}

}  // namespace pwmesh::codec
