#include "subdivision_midpoints.h"

#include <algorithm>

#include "vertex_fans.h"

namespace pwmesh {
namespace {

// Seeds tried: the first few irregular vertices, and more only when one of
// those already finds a subdivision (a better labelling saves up to 0.6%).
// When none of the first kHopelessAfter seeds finds a third of the vertices
// to be midpoints (half are needed), the mesh is taken to be no subdivision
// and the search stops: each seed labels the whole mesh, and on cow, which is
// none, the 16 seeds took 2.6% of the encode time (perf). Their first four
// find at most 26% on cow and 14% on feline, the subdivided mannequin 72%;
// the 15 shared models keep their bytes.
constexpr size_t kFirstSeeds = 16;
constexpr size_t kSeedsTried = 64;
constexpr size_t kHopelessAfter = 4;

// Every interior vertex's closed ring (VertexFans::ringOf), walked once and
// kept: each seed's labelling reads them all again. Others have an empty ring.
class Rings {
 public:
  Rings(const std::vector<uint32_t>& triangles, uint32_t vertexCount) : begin_(vertexCount, 0), size_(vertexCount, 0) {
    const std::vector<uint32_t> noWedges;
    const VertexFans fans(triangles, noWedges, vertexCount);
    Ring ring;
    for (uint32_t v = 0; v < vertexCount; ++v) {
      begin_[v] = static_cast<uint32_t>(ring_.size());
      if (fans.isolated(v) || !fans.ringOf(v, ring) || ring.boundary) continue;
      ring_.insert(ring_.end(), ring.v, ring.v + ring.size);
      size_[v] = static_cast<uint8_t>(ring.size);
    }
  }

  int size(uint32_t v) const { return size_[v]; }
  uint32_t at(uint32_t v, int t) const { return ring_[begin_[v] + uint32_t(t)]; }

 private:
  std::vector<uint32_t> ring_, begin_;
  std::vector<uint8_t> size_;
};

enum Label : int8_t { kUnknown = -1, kOdd = 0, kEven = 1 };

// Labels the vertices reached from `seed`, taken as a coarse vertex: a coarse
// vertex's neighbours are all added ones; around an added vertex, coarse and
// added alternate as E O O E O O. Where the mesh breaks the pattern, the first
// label given stands.
std::vector<int8_t> labelFrom(const Rings& rings, uint32_t seed, uint32_t vertexCount) {
  std::vector<int8_t> label(vertexCount, kUnknown);
  std::vector<uint32_t> stack{seed};
  label[seed] = kEven;
  while (!stack.empty()) {
    const uint32_t v = stack.back();
    stack.pop_back();
    const int n = rings.size(v);
    if (label[v] == kEven) {
      for (int t = 0; t < n; ++t) {
        const uint32_t u = rings.at(v, t);
        if (label[u] == kUnknown) {
          label[u] = kOdd;
          stack.push_back(u);
        }
      }
      continue;
    }
    if (n != 6) continue;
    int even = -1;
    for (int t = 0; t < 6 && even < 0; ++t)
      if (label[rings.at(v, t)] == kEven) even = t;
    if (even < 0) continue;
    for (int t = 0; t < 6; ++t) {
      const uint32_t u = rings.at(v, (even + t) % 6);
      if (label[u] == kUnknown) {
        label[u] = t % 3 == 0 ? kEven : kOdd;
        stack.push_back(u);
      }
    }
  }
  return label;
}

// The added vertices whose whole ring agrees with the labels, with their coarse edges.
std::vector<CoarseEdge> midpointsOf(const Rings& rings, const std::vector<int8_t>& label, size_t& count) {
  std::vector<CoarseEdge> out(label.size());
  count = 0;
  for (uint32_t v = 0; v < label.size(); ++v) {
    if (label[v] != kOdd || rings.size(v) != 6) continue;
    int even[6], evens = 0;
    bool known = true;
    for (int t = 0; t < 6; ++t) {
      const int8_t l = label[rings.at(v, t)];
      known = known && l != kUnknown;
      if (l == kEven) even[evens++] = t;
    }
    if (!known || evens != 2 || even[1] - even[0] != 3) continue;
    out[v] = {rings.at(v, even[0]), rings.at(v, even[1])};
    ++count;
  }
  return out;
}

}  // namespace

std::vector<CoarseEdge> findSubdivisionMidpoints(const std::vector<uint32_t>& triangles, uint32_t vertexCount) {
  const Rings rings(triangles, vertexCount);
  // A coarse vertex of valence other than 6 keeps it through every subdivision,
  // so the irregular vertices are the seeds to try; a mesh without any (a
  // regular grid) is left to the general analysis.
  std::vector<uint32_t> seeds;
  for (uint32_t v = 0; v < vertexCount && seeds.size() < kSeedsTried; ++v)
    if (rings.size(v) != 0 && rings.size(v) != 6) seeds.push_back(v);
  std::vector<CoarseEdge> best;
  size_t bestCount = 0;
  for (size_t i = 0; i < seeds.size(); ++i) {
    if (i == kHopelessAfter && 3 * bestCount < vertexCount) break;
    if (i == kFirstSeeds && 2 * bestCount < vertexCount) break;
    const uint32_t seed = seeds[i];
    size_t count = 0;
    std::vector<CoarseEdge> found = midpointsOf(rings, labelFrom(rings, seed, vertexCount), count);
    if (count > bestCount) {
      bestCount = count;
      best.swap(found);
    }
  }
  if (2 * bestCount < vertexCount) return {};
  return best;
}

}  // namespace pwmesh
