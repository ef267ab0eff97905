// A bounding-volume hierarchy over the triangles of a mesh, for exact
// nearest-point queries: the closest point on the whole mesh to a query point.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pwmesh/point_triangle_distance.h"

namespace pwmesh {

class TriangleBvh {
 public:
  static constexpr uint32_t kNoHint = UINT32_MAX;

  struct Nearest {
    double squaredDistance = 0;
    uint32_t triangle = kNoHint;  // index of the closest triangle in the input
    Vec3d point;                  // the closest point on it
  };

  // positions: x, y, z per vertex; indices: 3 per triangle, each < the vertex
  // count (the caller checks). Degenerate triangles are kept: they are still
  // part of the surface.
  TriangleBvh(const float* positions, const uint32_t* indices, size_t triangleCount);

  size_t triangleCount() const { return triangles_.size(); }

  // The closest point on any triangle. hint, a triangle near the query (the
  // answer for a previous, nearby query), only speeds the search up: the
  // result is the same minimum distance with or without it.
  // Requires triangleCount() > 0.
  Nearest nearest(const Vec3d& query, uint32_t hint = kNoHint) const;

  // Whether some triangle lies within squared distance `bound` of the query;
  // if so, `found` (when not null) names one. Much cheaper than nearest() when
  // one is near: the search stops at the first, and skips every box farther
  // than the bound. `hint` is used as in nearest(). Requires triangleCount() > 0.
  bool anyWithin(const Vec3d& query, double bound, uint32_t hint = kNoHint, uint32_t* found = nullptr) const;

 private:
  struct Box {
    double min[3];
    double max[3];
  };
  struct Node {
    Box box;
    uint32_t first;  // leaf: first slot in triangles_; inner: index of the second child
    uint32_t count;  // leaf: number of triangles; inner: 0 (the first child follows the node)
  };
  struct Triangle {
    Vec3d a, b, c;
    uint32_t original;  // index in the input
  };

  // The descent both queries share: from the root, the nearer child first,
  // skipping every box whose squared distance `prune` rejects (asked again
  // when a box is reached, as the bound may have tightened); `visit(slot)` is
  // called for each triangle of each leaf reached, and stops the search by
  // returning true.
  template <class Prune, class Visit>
  void descend(const Vec3d& query, Prune prune, Visit visit) const;

  uint32_t buildNode(std::vector<uint32_t>& order, const std::vector<Box>& boxes, const std::vector<Vec3d>& centroids,
                     size_t begin, size_t end);

  std::vector<Node> nodes_;
  std::vector<Triangle> triangles_;   // in leaf order
  std::vector<uint32_t> slotOf_;      // input index -> slot in triangles_
};

}  // namespace pwmesh
