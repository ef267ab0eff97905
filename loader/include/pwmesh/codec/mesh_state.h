// The mesh a decoder refines level by level: quantized positions, triangles,
// and for every half-edge its twin, so a refinement can walk the surface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh::codec {

constexpr int32_t kBoundary = -1;     // half-edge with no twin
constexpr int32_t kNonManifold = -2;  // edge shared by more than two triangles, or inconsistently oriented

// Half-edge h belongs to triangle h / 3 and runs from corner h to the next corner.
// Written as arithmetic, not as a choice: the walks ask for these at every
// step, and a branch on h % 3 is one the processor cannot predict.
// x % 3 == 0 exactly when x times the inverse of 3 (mod 2^32) is at most
// (2^32 - 1) / 3: a multiply and a compare, where a remainder takes five.
inline bool multipleOfThree(uint32_t x) { return x * 0xAAAAAAABu <= 0x55555555u; }
inline uint32_t nextHalfEdge(uint32_t h) { return h + 1 - 3 * static_cast<uint32_t>(multipleOfThree(h + 1)); }
inline uint32_t prevHalfEdge(uint32_t h) { return h - 1 + 3 * static_cast<uint32_t>(multipleOfThree(h)); }

// Heap bytes a vector holds: its capacity, not its size.
template <class T>
size_t capacityBytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// Gives a vector's memory back. (`v = {}` would not: it assigns an empty
// initializer list and keeps the capacity.)
template <class T>
void releaseMemory(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

// Room for n elements in an empty vector, without holding the old block and
// the new one at once as reserve would.
template <class T>
void reserveEmpty(std::vector<T>& v, size_t n) {
  if (v.capacity() >= n) return;
  releaseMemory(v);
  v.reserve(n);
}

// The grid position of a coordinate sent without its `shift` low bits: the
// centre of its cell. A multiplication, not a shift: a lifted position may be
// negative (lifting.h), and shifting a negative value left is undefined.
inline int64_t cellCentre(int64_t value, int shift) {
  return value * (int64_t(1) << shift) + (shift > 0 ? int64_t(1) << (shift - 1) : 0);
}

struct MeshState {
  std::vector<int32_t> positions;  // x, y, z grid coordinates per vertex
  std::vector<uint32_t> triangles; // 3 vertex indices per triangle
  std::vector<int32_t> twins;      // per half-edge: the opposite half-edge, kBoundary or kNonManifold

  // Attributes, when the stream has any: every triangle corner names a wedge,
  // and every wedge a vertex and its attribute integers.
  int attributeStride = 0;             // integers per wedge; 0 when there are no attributes
  std::vector<uint32_t> cornerWedges;  // 3 per triangle
  std::vector<uint32_t> wedgeVertex;   // per wedge
  std::vector<int32_t> wedgeValues;    // attributeStride per wedge

  // Adaptive precision (stream flag kFlagAdaptive): per vertex, the number of
  // low bits its position was not sent with. Empty in uniform mode.
  bool adaptive = false;
  std::vector<uint8_t> precisionShift;
  // Lifting (stream flag kFlagLifting): each level codes a lifting weight, and
  // positions before the last level may lie off the grid (lifting.h).
  bool lifting = false;

  // Heap bytes of every vector above: a new one goes in here too.
  size_t memoryBytes() const {
    return capacityBytes(positions) + capacityBytes(triangles) + capacityBytes(twins) + capacityBytes(cornerWedges) +
           capacityBytes(wedgeVertex) + capacityBytes(wedgeValues) + capacityBytes(precisionShift);
  }

  bool hasWedges() const { return attributeStride > 0; }
  uint32_t wedgeCount() const { return hasWedges() ? static_cast<uint32_t>(wedgeVertex.size()) : vertexCount(); }
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
  uint32_t triangleCount() const { return static_cast<uint32_t>(triangles.size() / 3); }
  uint32_t from(uint32_t h) const { return triangles[h]; }
  uint32_t to(uint32_t h) const { return triangles[nextHalfEdge(h)]; }
};

// Computes `twins` from `triangles`: for the base mesh (refinements keep the
// twins up to date locally, but for a subdivision level's rare pillow).
void buildTwins(MeshState& mesh);

}  // namespace pwmesh::codec
