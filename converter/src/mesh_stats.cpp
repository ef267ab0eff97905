#include "pwmesh/mesh_stats.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

namespace pwmesh {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), uint32_t(0)); }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving
      x = parent_[x];
    }
    return x;
  }
  // The smaller root wins, which keeps the result independent of call order.
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent_[b] = a;
    else parent_[a] = b;
  }

 private:
  std::vector<uint32_t> parent_;
};

struct EdgeUse {
  uint64_t key;  // (lower vertex << 32) | higher vertex
  uint32_t triangle;
  bool operator<(const EdgeUse& o) const { return key < o.key || (key == o.key && triangle < o.triangle); }
};

// triangles: 3 valid indices (< vertexCount) per triangle.
MeshTopology computeTopology(uint32_t vertexCount, const std::vector<uint32_t>& triangles) {
  MeshTopology t;
  t.vertices = vertexCount;
  const size_t triangleCount = triangles.size() / 3;

  std::vector<char> used(vertexCount, 0);
  UnionFind vertexSets(vertexCount);
  std::vector<EdgeUse> edges;
  edges.reserve(triangleCount * 3);
  for (size_t f = 0; f < triangleCount; ++f) {
    const uint32_t* v = &triangles[3 * f];
    for (int k = 0; k < 3; ++k) used[v[k]] = 1;
    vertexSets.unite(v[0], v[1]);
    vertexSets.unite(v[0], v[2]);
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    for (int k = 0; k < 3; ++k) {
      uint64_t a = v[k], b = v[(k + 1) % 3];
      edges.push_back({a < b ? (a << 32 | b) : (b << 32 | a), uint32_t(f)});
    }
  }
  for (uint32_t i = 0; i < vertexCount; ++i) {
    t.isolatedVertices += !used[i];
    t.components += vertexSets.find(i) == i;
  }
  std::sort(edges.begin(), edges.end());

  // Wedges are triangle corners (3 * triangle + corner). Two wedges at the
  // same vertex are in one fan when their triangles share an edge there.
  auto wedge = [&](uint32_t f, uint32_t vertex) {
    const uint32_t* v = &triangles[3 * size_t(f)];
    return 3 * f + (v[0] == vertex ? 0 : v[1] == vertex ? 1 : 2);
  };
  UnionFind fans(triangleCount * 3);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    const size_t incident = j - i;
    ++t.edges;
    if (incident == 1) ++t.boundaryEdges;
    if (incident > 2) ++t.nonManifoldEdges;
    const uint32_t a = uint32_t(edges[i].key >> 32), b = uint32_t(edges[i].key);
    for (size_t k = i + 1; k < j; ++k) {
      fans.unite(wedge(edges[i].triangle, a), wedge(edges[k].triangle, a));
      fans.unite(wedge(edges[i].triangle, b), wedge(edges[k].triangle, b));
    }
    i = j;
  }

  std::vector<uint32_t> firstFan(vertexCount, kNone);
  std::vector<char> flagged(vertexCount, 0);
  for (size_t f = 0; f < triangleCount; ++f) {
    const uint32_t* v = &triangles[3 * f];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t fan = fans.find(uint32_t(3 * f + k));
      uint32_t& first = firstFan[v[k]];
      if (first == kNone) first = fan;
      else if (first != fan && !flagged[v[k]]) {
        flagged[v[k]] = 1;
        ++t.nonManifoldVertices;
      }
    }
  }
  return t;
}

// Positions are compared by bit pattern, so the order is total even with NaN
// (all NaNs count as one value); -0 and +0 are the same position.
uint32_t canonicalBits(float x) {
  if (x == 0.0f) return 0;
  if (x != x) return 0x7fc00000u;
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

bool zeroArea(const float* p, const uint32_t* v) {
  const float* a = p + 3 * size_t(v[0]);
  const float* b = p + 3 * size_t(v[1]);
  const float* c = p + 3 * size_t(v[2]);
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = double(b[k]) - a[k];
    e2[k] = double(c[k]) - a[k];
  }
  double x = e1[1] * e2[2] - e1[2] * e2[1];
  double y = e1[2] * e2[0] - e1[0] * e2[2];
  double z = e1[0] * e2[1] - e1[1] * e2[0];
  return x == 0 && y == 0 && z == 0;
}

}  // namespace

MeshStats computeMeshStats(const Primitive& primitive) {
  MeshStats s;
  const uint32_t n = primitive.vertexCount();
  const float* p = primitive.positions.data();
  s.vertices = n;
  s.triangles = primitive.triangleCount();

  if (n > 0) {
    s.hasBounds = true;
    for (int k = 0; k < 3; ++k) s.boundsMin[size_t(k)] = s.boundsMax[size_t(k)] = p[k];
    for (uint32_t i = 1; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        s.boundsMin[size_t(k)] = std::min(s.boundsMin[size_t(k)], p[3 * size_t(i) + size_t(k)]);
        s.boundsMax[size_t(k)] = std::max(s.boundsMax[size_t(k)], p[3 * size_t(i) + size_t(k)]);
      }
  }

  std::vector<uint32_t> valid;
  valid.reserve(primitive.indices.size());
  for (size_t f = 0; f < s.triangles; ++f) {
    const uint32_t* v = &primitive.indices[3 * f];
    if (v[0] >= n || v[1] >= n || v[2] >= n) {
      ++s.invalidTriangles;
      continue;
    }
    valid.insert(valid.end(), v, v + 3);
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || zeroArea(p, v)) ++s.degenerateTriangles;
  }
  s.topology = computeTopology(n, valid);

  // Weld by sorting the vertices by position; each run of equal positions
  // becomes one welded vertex.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), uint32_t(0));
  auto bitsAt = [p](uint32_t v, int k) { return canonicalBits(p[3 * size_t(v) + size_t(k)]); };
  auto less = [&](uint32_t a, uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (bitsAt(a, k) != bitsAt(b, k)) return bitsAt(a, k) < bitsAt(b, k);
    return a < b;
  };
  auto samePosition = [&](uint32_t a, uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (bitsAt(a, k) != bitsAt(b, k)) return false;
    return true;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<uint32_t> weldedId(n);
  uint32_t distinct = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (i > 0 && samePosition(order[i - 1], order[i])) ++s.duplicatePositions;
    else ++distinct;
    weldedId[order[i]] = distinct - 1;
  }
  if (s.duplicatePositions == 0) {
    s.welded = s.topology;  // welding renumbers the vertices and changes nothing else
  } else {
    for (uint32_t& v : valid) v = weldedId[v];
    s.welded = computeTopology(distinct, valid);
  }
  return s;
}

}  // namespace pwmesh
