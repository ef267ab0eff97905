// The exact closest point on a triangle to a query point, in double precision.
// Robust for degenerate triangles: a needle or a triangle whose three corners
// are collinear is treated as its longest edge, and one whose corners coincide
// as a point, so every input gives a finite answer.
#pragma once

namespace pwmesh {

struct Vec3d {
  double x = 0, y = 0, z = 0;
};

struct ClosestPoint {
  Vec3d point;             // the closest point on the triangle
  double squaredDistance;  // |query - point|^2
};

ClosestPoint closestPointOnTriangle(const Vec3d& query, const Vec3d& a, const Vec3d& b, const Vec3d& c);

// The closest point on the segment [a, b]; a == b gives a.
ClosestPoint closestPointOnSegment(const Vec3d& query, const Vec3d& a, const Vec3d& b);

}  // namespace pwmesh
