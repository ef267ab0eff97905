// The pwmesh bitstream, version 11: the constants and the level table. The
// extension spec's Appendix A describes the same layout in prose.
//
// A stream is a sequence of levels, each in its own contiguous byte range:
//   level 0: the stream header, the level table, then the range-coded base mesh;
//   level k: one range-coded refinement that turns level k-1 into level k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/status.h"

namespace pwmesh::codec {

constexpr uint8_t kMagic[4] = {'P', 'W', 'M', 'W'};
// A decoder refuses other majors. 2: side sizes coded step by step; 3: bit
// models that slow down as they learn; 4: coefficient exponent models start
// from a prior, and each level ends without the two or three zero bytes of its
// flush; 5: each level's predictor weighs the ring centroid in eighths, coded
// adaptively, and may add a curvature term (vertex_predictor.h); 6: a stream
// may lift (kFlagLifting, lifting.h); 7: a new vertex's coefficients follow
// the axes in order of the normal estimate, and the first one's sign predicts
// the others' (level_geometry.h, axesByNormal); 8: a level may be a
// subdivision level, which undoes a 1:4 subdivision at once (subdivision_level.h);
// 9: each level weighs a plane correction of the first coefficient (level_geometry.h, planeCorrection);
// 10: the level table codes its counts and lengths against predictions, and the
// base mesh may send plain coordinates and attaches triangles to earlier edges
// (base_mesh_coder.h); 11: a new vertex's precision shift is read in the
// context of its ring's mean shift, with models that start from that guess
// (level_geometry.h, ringShiftContext).
constexpr uint8_t kVersionMajor = 11;
constexpr uint8_t kVersionMinor = 0;  // minors only add things a decoder may ignore

constexpr uint8_t kFlagAdaptive = 1;  // header flag: per-vertex adaptive precision
constexpr uint8_t kFlagLifting = 2;   // header flag: each level codes a lifting weight (lifting.h)
constexpr int kMinQuantBits = 4;
constexpr int kMinAdaptiveBits = 4;    // a vertex keeps at least this many bits per coordinate
constexpr int kShiftContexts = 8;      // base mesh: by the previous vertex's shift
constexpr int kRingShiftContexts = 29; // refinements: 4 x the ring's mean shift, rounded, up to 7
constexpr int kMaxQuantBits = 20;
constexpr uint32_t kMaxLevels = 64;
constexpr int kMaxSideVertices = 15;  // ring vertices on one side of a split edge

constexpr uint32_t kMaxAttributes = 32;
constexpr size_t kMaxAttributeNameBytes = 64;

// Fixed-size part of the header: magic, version, quant bits, flags, origin, range, level count.
// The attribute table and the level table (variable-length integers) follow.
constexpr size_t kHeaderFixedBytes = 4 + 1 + 1 + 1 + 1 + 4 * 3 + 4 + 1;

// How an attribute's values are turned into the integers the codec codes.
enum class AttributeKind : uint8_t {
  Quantized = 0,   // a uniform grid: value = minimum[c] + q * range / (2^bits - 1), one range for all components
  Octahedral = 1,  // a unit vector (NORMAL, or TANGENT's xyz with its w sign as a third integer 0/1)
  Integer = 2,     // exact integers (JOINTS_n, integer custom attributes)
};

// One vertex attribute carried through every level. Values live on wedges:
// a wedge is a vertex as glTF sees it (a position with one set of attribute
// values); a position on a UV seam or a hard edge has several wedges.
struct AttributeDescriptor {
  std::string name;            // glTF semantic: NORMAL, TEXCOORD_0, COLOR_0, _CUSTOM, ...
  AttributeKind kind = AttributeKind::Quantized;
  uint8_t components = 0;      // components of the decoded value, 1..4
  uint8_t bits = 12;           // bits per coded integer (Quantized, Octahedral)
  bool normalized = false;     // the output accessor's normalized flag
  uint16_t componentType = 5126;  // the output accessor's glTF componentType
  float minimum[4] = {0, 0, 0, 0};
  float range = 1;             // Quantized only

  // Integers coded per wedge: Octahedral NORMAL gives 2, TANGENT 3; others `components`.
  int codedComponents() const {
    if (kind == AttributeKind::Octahedral) return components == 4 ? 3 : 2;
    return components;
  }
};

// The uniform grid positions are quantized on. The same convention as Draco's
// position quantization: one cube for all axes, round to nearest.
struct QuantGrid {
  int bits = 12;
  float origin[3] = {0, 0, 0};
  float range = 1;  // extent of the largest axis

  uint32_t maxValue() const { return (1u << bits) - 1u; }
  float delta() const { return range / static_cast<float>(maxValue()); }
  float dequantize(int axis, int32_t q) const { return static_cast<float>(q) * delta() + origin[axis]; }
};

struct LevelEntry {
  uint32_t vertexCount = 0;    // vertices of the mesh after this level
  uint32_t wedgeCount = 0;     // wedges after this level (equal to vertexCount without attributes)
  uint32_t triangleCount = 0;  // triangles of the mesh after this level
  uint32_t byteLength = 0;     // bytes of this level's range (level 0 includes the header)
};

struct StreamHeader {
  uint8_t versionMajor = kVersionMajor;
  uint8_t versionMinor = kVersionMinor;
  uint8_t flags = 0;
  QuantGrid grid;
  std::vector<LevelEntry> levels;
  std::vector<AttributeDescriptor> attributes;
  size_t headerBytes = 0;  // bytes the header takes at the start of level 0 (set by read and write)

  // Integers per wedge over all attributes.
  int attributeStride() const {
    int n = 0;
    for (const AttributeDescriptor& a : attributes) n += a.codedComponents();
    return n;
  }
};

// Limits a decoder enforces before allocating anything.
struct DecodeLimits {
  uint32_t maxVertices = 1u << 26;
  uint32_t maxTriangles = 1u << 27;
};

// Bounds of the coded attribute integers, per integer of a wedge: values must
// lie in [0, maximum]; a maximum of -1 means any value (exact integers).
std::vector<int32_t> attributeMaxima(const StreamHeader& header);

// Whether a decoded attribute integer is within its attributeMaxima bound: in
// [0, maximum], or any int32 when the maximum is negative. The base mesh and
// the refinement levels both ask this, so they cannot disagree on a bound.
inline bool attributeValueInRange(int64_t value, int32_t maximum) {
  return maximum < 0 ? value >= INT32_MIN && value <= INT32_MAX : value >= 0 && value <= maximum;
}

// Serializes the header for a base mesh of `basePayloadBytes` range-coded
// bytes, and sets header.headerBytes and header.levels[0].byteLength (header
// plus payload). The other levels' byteLength must be set already.
std::vector<uint8_t> writeStreamHeader(StreamHeader& header, size_t basePayloadBytes);
// Parses and checks the header at the start of level 0. Needs only its bytes.
Result<StreamHeader> readStreamHeader(const uint8_t* data, size_t size, const DecodeLimits& limits = {});

}  // namespace pwmesh::codec
