// The exact closest point on a triangle to a query point, in double precision.
// Robust for degenerate triangles: a needle or a triangle whose three corners
// are collinear is treated as its longest edge, and one whose corners coincide
// as a point, so every input gives a finite answer.
//
// Inline, since the analysis's hole errors call it a few hundred thousand
// times per mesh (a fifth of the encode), and a call returning the point
// through memory cost them 1.5% of the encode time.
#pragma once

#include <algorithm>

namespace pwmesh {

struct Vec3d {
  double x = 0, y = 0, z = 0;
};

struct ClosestPoint {
  Vec3d point;             // the closest point on the triangle
  double squaredDistance;  // |query - point|^2
};

namespace point_triangle {

inline Vec3d sub(const Vec3d& u, const Vec3d& v) { return {u.x - v.x, u.y - v.y, u.z - v.z}; }
inline Vec3d addScaled(const Vec3d& u, const Vec3d& v, double s) { return {u.x + v.x * s, u.y + v.y * s, u.z + v.z * s}; }
inline double dot(const Vec3d& u, const Vec3d& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
inline Vec3d cross(const Vec3d& u, const Vec3d& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}

inline ClosestPoint at(const Vec3d& query, const Vec3d& point) {
  Vec3d d = sub(query, point);
  return {point, dot(d, d)};
}

// A triangle whose height is below this fraction of its longest edge is
// treated as its edges: the face formulas divide by the squared area.
constexpr double kRelativeHeightEpsilon = 1e-12;

}  // namespace point_triangle

// The closest point on the segment [a, b]; a == b gives a.
inline ClosestPoint closestPointOnSegment(const Vec3d& query, const Vec3d& a, const Vec3d& b) {
  using namespace point_triangle;
  Vec3d ab = sub(b, a);
  double length2 = dot(ab, ab);
  if (!(length2 > 0)) return at(query, a);
  double t = std::clamp(dot(sub(query, a), ab) / length2, 0.0, 1.0);
  return at(query, addScaled(a, ab, t));
}

// By the triangle's Voronoi regions: the query is classified against the
// three corner regions, the three edge regions and the face, using dot
// products of the edges with the vectors from the corners to the query.
inline ClosestPoint closestPointOnTriangle(const Vec3d& query, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  using namespace point_triangle;
  const Vec3d ab = sub(b, a);
  const Vec3d ac = sub(c, a);
  const Vec3d bc = sub(c, b);
  const Vec3d n = cross(ab, ac);
  const double longest2 = std::max({dot(ab, ab), dot(ac, ac), dot(bc, bc)});
  const double limit = kRelativeHeightEpsilon * longest2;
  if (!(dot(n, n) > limit * limit)) {
    // Degenerate: the closest point lies on one of the edges.
    ClosestPoint best = closestPointOnSegment(query, a, b);
    for (const ClosestPoint& other : {closestPointOnSegment(query, b, c), closestPointOnSegment(query, c, a)})
      if (other.squaredDistance < best.squaredDistance) best = other;
    return best;
  }

  const Vec3d ap = sub(query, a);
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return at(query, a);

  const Vec3d bp = sub(query, b);
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return at(query, b);

  // The v* values are the (unnormalised) barycentric weights of the
  // projection of the query onto the plane.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return at(query, addScaled(a, ab, d1 / (d1 - d3)));

  const Vec3d cp = sub(query, c);
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return at(query, c);

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return at(query, addScaled(a, ac, d2 / (d2 - d6)));

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return at(query, addScaled(b, bc, (d4 - d3) / ((d4 - d3) + (d5 - d6))));

  const double inverse = 1.0 / (va + vb + vc);
  return at(query, addScaled(addScaled(a, ab, vb * inverse), ac, vc * inverse));
}

}  // namespace pwmesh
