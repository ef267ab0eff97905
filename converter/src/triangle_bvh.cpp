// The hierarchy splits the triangles at the median centroid along the longest
// axis of their centroid bounds, so it is balanced (depth about log2 n) and
// its traversal stack has a fixed size. A query descends into the nearer child
// first and skips every box farther than the best distance found so far.
#include "pwmesh/triangle_bvh.h"

#include <algorithm>
#include <cassert>

namespace pwmesh {
namespace {

constexpr size_t kLeafSize = 4;
// Enough for any balanced tree over fewer than 2^32 triangles.
constexpr size_t kStackSize = 64;

Vec3d vertex(const float* positions, uint32_t i) {
  return {positions[3 * size_t(i)], positions[3 * size_t(i) + 1], positions[3 * size_t(i) + 2]};
}

double component(const Vec3d& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

}  // namespace

TriangleBvh::TriangleBvh(const float* positions, const uint32_t* indices, size_t triangleCount) {
  std::vector<Box> boxes(triangleCount);
  std::vector<Vec3d> centroids(triangleCount);
  std::vector<uint32_t> order(triangleCount);
  triangles_.resize(triangleCount);
  for (size_t t = 0; t < triangleCount; ++t) {
    Triangle& tri = triangles_[t];
    tri.a = vertex(positions, indices[3 * t]);
    tri.b = vertex(positions, indices[3 * t + 1]);
    tri.c = vertex(positions, indices[3 * t + 2]);
    tri.original = static_cast<uint32_t>(t);
    for (int axis = 0; axis < 3; ++axis) {
      double va = component(tri.a, axis), vb = component(tri.b, axis), vc = component(tri.c, axis);
      boxes[t].min[axis] = std::min({va, vb, vc});
      boxes[t].max[axis] = std::max({va, vb, vc});
    }
    centroids[t] = {(tri.a.x + tri.b.x + tri.c.x) / 3, (tri.a.y + tri.b.y + tri.c.y) / 3,
                    (tri.a.z + tri.b.z + tri.c.z) / 3};
    order[t] = static_cast<uint32_t>(t);
  }
  if (triangleCount == 0) return;
  nodes_.reserve(2 * (triangleCount / kLeafSize + 1));
  buildNode(order, boxes, centroids, 0, triangleCount);

  // Store the triangles in leaf order, so a leaf reads contiguous memory.
  std::vector<Triangle> ordered(triangleCount);
  slotOf_.resize(triangleCount);
  for (size_t slot = 0; slot < triangleCount; ++slot) {
    ordered[slot] = triangles_[order[slot]];
    slotOf_[order[slot]] = static_cast<uint32_t>(slot);
  }
  triangles_ = std::move(ordered);
}

uint32_t TriangleBvh::buildNode(std::vector<uint32_t>& order, const std::vector<Box>& boxes,
                                const std::vector<Vec3d>& centroids, size_t begin, size_t end) {
  const uint32_t index = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({});
  Box box = boxes[order[begin]];
  const Vec3d& c0 = centroids[order[begin]];
  Box centroidBox{{c0.x, c0.y, c0.z}, {c0.x, c0.y, c0.z}};
  for (size_t i = begin + 1; i < end; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      box.min[axis] = std::min(box.min[axis], boxes[order[i]].min[axis]);
      box.max[axis] = std::max(box.max[axis], boxes[order[i]].max[axis]);
      double c = component(centroids[order[i]], axis);
      centroidBox.min[axis] = std::min(centroidBox.min[axis], c);
      centroidBox.max[axis] = std::max(centroidBox.max[axis], c);
    }
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = static_cast<uint32_t>(begin);
    nodes_[index].count = static_cast<uint32_t>(end - begin);
    return index;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (centroidBox.max[a] - centroidBox.min[a] > centroidBox.max[axis] - centroidBox.min[axis]) axis = a;
  const size_t middle = begin + (end - begin) / 2;
  // Ties are broken by triangle index so the tree does not depend on how the
  // standard library orders equal keys.
  std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
                   [&](uint32_t l, uint32_t r) {
                     double cl = component(centroids[l], axis), cr = component(centroids[r], axis);
                     return cl < cr || (cl == cr && l < r);
                   });
  buildNode(order, boxes, centroids, begin, middle);
  const uint32_t second = buildNode(order, boxes, centroids, middle, end);
  nodes_[index].first = second;
  nodes_[index].count = 0;
  return index;
}

namespace {

double squaredDistanceToBox(const Vec3d& p, const double* lo, const double* hi) {
  double d = 0;
  const double q[3] = {p.x, p.y, p.z};
  for (int axis = 0; axis < 3; ++axis) {
    double e = std::max({lo[axis] - q[axis], 0.0, q[axis] - hi[axis]});
    d += e * e;
  }
  return d;
}

}  // namespace

template <class Prune, class Visit>
void TriangleBvh::descend(const Vec3d& query, Prune prune, Visit visit) const {
  uint32_t stack[kStackSize];
  size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (prune(squaredDistanceToBox(query, node.box.min, node.box.max))) continue;
    if (node.count > 0) {
      for (uint32_t i = 0; i < node.count; ++i)
        if (visit(node.first + i)) return;
      continue;
    }
    // Visit the nearer child first: push it last.
    const uint32_t left = static_cast<uint32_t>(&node - nodes_.data()) + 1;
    const uint32_t right = node.first;
    const double dl = squaredDistanceToBox(query, nodes_[left].box.min, nodes_[left].box.max);
    const double dr = squaredDistanceToBox(query, nodes_[right].box.min, nodes_[right].box.max);
    const bool leftFirst = dl <= dr;
    if (!prune(leftFirst ? dr : dl)) stack[top++] = leftFirst ? right : left;
    stack[top++] = leftFirst ? left : right;
  }
}

TriangleBvh::Nearest TriangleBvh::nearest(const Vec3d& query, uint32_t hint) const {
  assert(!triangles_.empty());
  Nearest best;
  auto consider = [&](uint32_t slot) {
    const Triangle& tri = triangles_[slot];
    ClosestPoint cp = closestPointOnTriangle(query, tri.a, tri.b, tri.c);
    if (best.triangle == kNoHint || cp.squaredDistance < best.squaredDistance) {
      best.squaredDistance = cp.squaredDistance;
      best.triangle = tri.original;
      best.point = cp.point;
    }
    return false;  // only the whole search knows the nearest
  };
  if (hint < slotOf_.size()) consider(slotOf_[hint]);
  descend(query, [&](double d) { return best.triangle != kNoHint && d >= best.squaredDistance; }, consider);
  return best;
}

bool TriangleBvh::anyWithin(const Vec3d& query, double bound, uint32_t hint, uint32_t* found) const {
  assert(!triangles_.empty());
  bool any = false;
  auto within = [&](uint32_t slot) {
    const Triangle& tri = triangles_[slot];
    if (closestPointOnTriangle(query, tri.a, tri.b, tri.c).squaredDistance > bound) return false;
    if (found) *found = tri.original;
    return any = true;
  };
  if (hint < slotOf_.size() && within(slotOf_[hint])) return true;
  descend(query, [&](double d) { return d > bound; }, within);
  return any;
}

}  // namespace pwmesh
