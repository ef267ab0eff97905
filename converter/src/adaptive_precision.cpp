#include "adaptive_precision.h"

#include <algorithm>
#include <cstddef>
#include <numeric>

namespace pwmesh {
namespace {

// A k-d tree over the vertices for nearest-neighbour queries (the closest
// other vertex; ties go to the lower index, so the result is deterministic).
class PointTree {
 public:
  // Over a subset of the vertices.
  PointTree(const std::vector<int32_t>& grid, std::vector<uint32_t> subset) : grid_(grid), order_(std::move(subset)) {
    build(0, order_.size(), 0);
  }

  uint32_t nearest(uint32_t v) const {
    Best best{UINT64_MAX, UINT32_MAX};
    search(v, 0, order_.size(), 0, best);
    return best.index;
  }

 private:
  struct Best {
    uint64_t d2;
    uint32_t index;
  };
  int64_t coord(uint32_t v, int axis) const { return grid_[3 * size_t(v) + size_t(axis)]; }
  void build(size_t lo, size_t hi, int axis) {
    if (hi - lo <= 1) return;
    const size_t mid = (lo + hi) / 2;
    std::nth_element(order_.begin() + std::ptrdiff_t(lo), order_.begin() + std::ptrdiff_t(mid), order_.begin() + std::ptrdiff_t(hi),
                     [&](uint32_t a, uint32_t b) { return coord(a, axis) != coord(b, axis) ? coord(a, axis) < coord(b, axis) : a < b; });
    build(lo, mid, (axis + 1) % 3);
    build(mid + 1, hi, (axis + 1) % 3);
  }
  void search(uint32_t v, size_t lo, size_t hi, int axis, Best& best) const {
    if (lo >= hi) return;
    const size_t mid = (lo + hi) / 2;
    const uint32_t p = order_[mid];
    if (p != v) {
      uint64_t d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const int64_t d = coord(p, k) - coord(v, k);
        d2 += uint64_t(d * d);
      }
      if (d2 < best.d2 || (d2 == best.d2 && p < best.index)) best = {d2, p};
    }
    const int64_t diff = coord(v, axis) - coord(p, axis);
    const int next = (axis + 1) % 3;
    const bool leftFirst = diff <= 0;
    if (leftFirst) search(v, lo, mid, next, best);
    else search(v, mid + 1, hi, next, best);
    if (uint64_t(diff * diff) <= best.d2) {
      if (leftFirst) search(v, mid + 1, hi, next, best);
      else search(v, lo, mid, next, best);
    }
  }

  const std::vector<int32_t>& grid_;
  std::vector<uint32_t> order_;
};

// Qi rises from 4 until v and its neighbour u, both quantized at Qi, are
// further apart than the threshold; the shift is Qm - Qi.
int shiftFor(const std::vector<int32_t>& grid, uint32_t v, uint32_t u, int bits, int64_t threshold) {
  int q = 4;
  for (; q < bits; ++q) {
    const int s = bits - q;
    int64_t d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const int64_t d = int64_t(grid[3 * size_t(v) + size_t(k)] >> s) - (grid[3 * size_t(u) + size_t(k)] >> s);
      d2 += d * d;
    }
    if (d2 > threshold) break;
  }
  return bits - q;
}

}  // namespace

std::vector<uint8_t> adaptivePrecisionShiftsByLevel(const std::vector<int32_t>& grid, int bits, int64_t threshold,
                                                    const std::vector<uint32_t>& level) {
  const size_t n = grid.size() / 3;
  std::vector<uint8_t> shifts(n, 0);
  // The vertices by level (stable, so each level keeps index order); the
  // vertices present once level l is decoded are then a prefix.
  std::vector<uint32_t> byLevel(n);
  std::iota(byLevel.begin(), byLevel.end(), 0u);
  std::stable_sort(byLevel.begin(), byLevel.end(), [&](uint32_t a, uint32_t b) { return level[a] < level[b]; });
  // One k-d tree per level, over the vertices present once it is decoded.
  for (size_t begin = 0; begin < n;) {
    size_t end = begin;
    while (end < n && level[byLevel[end]] == level[byLevel[begin]]) ++end;
    if (end >= 2) {
      const PointTree tree(grid, std::vector<uint32_t>(byLevel.begin(), byLevel.begin() + ptrdiff_t(end)));
      for (size_t i = begin; i < end; ++i)
        shifts[byLevel[i]] = static_cast<uint8_t>(shiftFor(grid, byLevel[i], tree.nearest(byLevel[i]), bits, threshold));
    }
    begin = end;
  }
  return shifts;
}

std::vector<uint8_t> adaptivePrecisionShifts(const std::vector<int32_t>& grid, int bits, int64_t threshold) {
  return adaptivePrecisionShiftsByLevel(grid, bits, threshold, std::vector<uint32_t>(grid.size() / 3, 0));
}

int32_t reconstructAtShift(int32_t value, int shift) {
  if (shift == 0) return value;
  return ((value >> shift) << shift) + (1 << (shift - 1));
}

}  // namespace pwmesh
