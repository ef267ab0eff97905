// The surface distance metric and its parts: closest point on a triangle, the
// triangle BVH, the surface sampler, and the Hausdorff / RMS values on meshes
// whose answer is known exactly or bounded analytically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "pwmesh/point_triangle_distance.h"
#include "pwmesh/surface_distance.h"
#include "pwmesh/surface_sampler.h"
#include "pwmesh/triangle_bvh.h"

namespace pwmesh {
namespace {

struct TestMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  TriangleMeshView view() const { return {positions.data(), positions.size() / 3, indices.data(), indices.size() / 3}; }
  uint32_t addVertex(double x, double y, double z) {
    positions.insert(positions.end(), {float(x), float(y), float(z)});
    return uint32_t(positions.size() / 3 - 1);
  }
  void addTriangle(uint32_t a, uint32_t b, uint32_t c) { indices.insert(indices.end(), {a, b, c}); }
  Vec3d vertex(uint32_t i) const { return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]}; }
};

// The unit square [0,1]^2 at height z, as two triangles.
TestMesh square(double z) {
  TestMesh m;
  uint32_t a = m.addVertex(0, 0, z), b = m.addVertex(1, 0, z), c = m.addVertex(1, 1, z), d = m.addVertex(0, 1, z);
  m.addTriangle(a, b, c);
  m.addTriangle(a, c, d);
  return m;
}

// The unit cube [0,1]^3 shifted by dx along x, 12 outward-facing triangles.
TestMesh cube(double dx) {
  TestMesh m;
  for (int i = 0; i < 8; ++i) m.addVertex((i & 1) + dx, (i >> 1) & 1, (i >> 2) & 1);
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.addTriangle(q[0], q[1], q[2]);
    m.addTriangle(q[0], q[2], q[3]);
  }
  return m;
}

// An icosahedron subdivided `levels` times, every vertex on the unit sphere.
TestMesh icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<uint32_t> f = {0, 11, 5, 0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                             4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9,  4, 3,  4,  2, 3, 2, 6, 3,
                             6, 8,  3, 8,  9, 4, 9, 5, 2, 4, 11, 6, 2,  10, 8,  6, 7, 9, 8, 1};
  auto normalize = [](Vec3d p) {
    double l = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    return Vec3d{p.x / l, p.y / l, p.z / l};
  };
  for (auto& p : v) p = normalize(p);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      v.push_back(normalize({(v[a].x + v[b].x) / 2, (v[a].y + v[b].y) / 2, (v[a].z + v[b].z) / 2}));
      return midpoints[key] = uint32_t(v.size() - 1);
    };
    std::vector<uint32_t> finer;
    for (size_t i = 0; i < f.size(); i += 3) {
      uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
      uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.insert(finer.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f = std::move(finer);
  }
  TestMesh m;
  for (const auto& p : v) m.addVertex(p.x, p.y, p.z);
  m.indices = f;
  return m;
}

double distanceTo(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  return std::sqrt(closestPointOnTriangle(p, a, b, c).squaredDistance);
}

double length(const Vec3d& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
Vec3d minus(const Vec3d& u, const Vec3d& v) { return {u.x - v.x, u.y - v.y, u.z - v.z}; }

// --- closest point on a triangle ------------------------------------------

TEST(PointTriangleDistance, EveryVoronoiRegion) {
  const Vec3d a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  // Face: straight above an interior point.
  EXPECT_DOUBLE_EQ(distanceTo({0.25, 0.25, 2}, a, b, c), 2);
  EXPECT_DOUBLE_EQ(distanceTo({0.25, 0.25, -0.5}, a, b, c), 0.5);
  // Corners.
  EXPECT_DOUBLE_EQ(distanceTo({-1, -1, 0}, a, b, c), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(distanceTo({2, -1, 0}, a, b, c), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(distanceTo({-0.5, 3, 1}, a, b, c), std::sqrt(0.25 + 4 + 1));
  // Edges: ab, ac, and the hypotenuse bc.
  EXPECT_DOUBLE_EQ(distanceTo({0.5, -1, 1}, a, b, c), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(distanceTo({-2, 0.5, 0}, a, b, c), 2);
  EXPECT_DOUBLE_EQ(distanceTo({1, 1, 0}, a, b, c), std::sqrt(0.5));
  ClosestPoint onHypotenuse = closestPointOnTriangle({1, 1, 3}, a, b, c);
  EXPECT_DOUBLE_EQ(onHypotenuse.point.x, 0.5);
  EXPECT_DOUBLE_EQ(onHypotenuse.point.y, 0.5);
  EXPECT_DOUBLE_EQ(onHypotenuse.point.z, 0);
  // A point on the triangle is at distance 0.
  EXPECT_EQ(distanceTo({0.5, 0, 0}, a, b, c), 0);
  EXPECT_EQ(distanceTo(c, a, b, c), 0);
}

TEST(PointTriangleDistance, DegenerateTriangles) {
  // Collinear corners: the triangle is the segment from (0,0,0) to (2,0,0).
  const Vec3d p{0, 0, 0}, q{1, 0, 0}, r{2, 0, 0};
  EXPECT_DOUBLE_EQ(distanceTo({1.5, 1, 0}, p, q, r), 1);
  EXPECT_DOUBLE_EQ(distanceTo({3, 0, 0}, p, q, r), 1);
  EXPECT_DOUBLE_EQ(distanceTo({-1, 0, 1}, r, p, q), std::sqrt(2.0));
  // Two corners coincide: the segment from (0,0,0) to (1,0,0).
  EXPECT_DOUBLE_EQ(distanceTo({0.5, 0, 2}, p, p, q), 2);
  EXPECT_DOUBLE_EQ(distanceTo({2, 0, 0}, q, p, p), 1);
  // All three coincide: a point.
  const Vec3d s{1, 1, 1};
  EXPECT_DOUBLE_EQ(distanceTo({0, 0, 0}, s, s, s), std::sqrt(3.0));
  ClosestPoint onPoint = closestPointOnTriangle({4, 5, 6}, s, s, s);
  EXPECT_EQ(onPoint.point.x, 1);
  EXPECT_EQ(onPoint.point.y, 1);
  EXPECT_EQ(onPoint.point.z, 1);
  // A needle far thinner than the degeneracy threshold still gives a finite answer.
  EXPECT_NEAR(distanceTo({0.5, 1, 0}, p, q, {0.5, 1e-15, 0}), 1, 1e-12);
}

TEST(PointTriangleDistance, NoPointOfTheTriangleIsCloser) {
  // Against a dense barycentric grid of each triangle: the exact answer is at
  // most the grid's best and at most one grid spacing below it, and the
  // returned point lies on the triangle's plane within the triangle's box.
  SampleRandom random(7);
  auto coordinate = [&] { return random.nextUnit() * 4 - 2; };
  const int kGrid = 200;
  for (int trial = 0; trial < 40; ++trial) {
    Vec3d a{coordinate(), coordinate(), coordinate()}, b{coordinate(), coordinate(), coordinate()},
        c{coordinate(), coordinate(), coordinate()};
    Vec3d query{coordinate() * 2, coordinate() * 2, coordinate() * 2};
    ClosestPoint exact = closestPointOnTriangle(query, a, b, c);
    double gridBest = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; i + j <= kGrid; ++j) {
        double u = double(i) / kGrid, v = double(j) / kGrid, w = 1 - u - v;
        Vec3d g{w * a.x + u * b.x + v * c.x, w * a.y + u * b.y + v * c.y, w * a.z + u * b.z + v * c.z};
        gridBest = std::min(gridBest, length(minus(query, g)));
      }
    }
    const double spacing = std::max({length(minus(b, a)), length(minus(c, a)), length(minus(c, b))}) / kGrid;
    const double d = std::sqrt(exact.squaredDistance);
    EXPECT_LE(d, gridBest + 1e-12) << "trial " << trial;
    EXPECT_GE(d, gridBest - spacing) << "trial " << trial;
    EXPECT_NEAR(length(minus(query, exact.point)), d, 1e-12);
  }
}

// --- the BVH ---------------------------------------------------------------

TEST(TriangleBvh, NearestMatchesBruteForce) {
  TestMesh m = icosphere(3);
  // Add degenerate triangles: they are part of the surface and must be found.
  uint32_t p = m.addVertex(0, 0, 2), q = m.addVertex(0, 0, 3);
  m.addTriangle(p, q, q);
  m.addTriangle(q, q, q);
  TriangleBvh bvh(m.positions.data(), m.indices.data(), m.indices.size() / 3);
  ASSERT_EQ(bvh.triangleCount(), m.indices.size() / 3);
  SampleRandom random(11);
  uint32_t hint = TriangleBvh::kNoHint;
  for (int i = 0; i < 300; ++i) {
    Vec3d query{random.nextUnit() * 6 - 3, random.nextUnit() * 6 - 3, random.nextUnit() * 6 - 3};
    double brute = std::numeric_limits<double>::infinity();
    for (size_t t = 0; t < m.indices.size() / 3; ++t) {
      brute = std::min(brute, closestPointOnTriangle(query, m.vertex(m.indices[3 * t]), m.vertex(m.indices[3 * t + 1]),
                                                     m.vertex(m.indices[3 * t + 2]))
                                  .squaredDistance);
    }
    TriangleBvh::Nearest plain = bvh.nearest(query);
    TriangleBvh::Nearest hinted = bvh.nearest(query, hint);
    EXPECT_EQ(plain.squaredDistance, brute) << "query " << i;
    EXPECT_EQ(hinted.squaredDistance, brute) << "query " << i;
    ASSERT_LT(plain.triangle, m.indices.size() / 3);
    hint = (i % 7 == 0) ? TriangleBvh::kNoHint : plain.triangle ^ 5u;  // a wrong or stale hint
    if (hint >= m.indices.size() / 3) hint = 0;
  }
  // A query on the degenerate segment's line finds it.
  EXPECT_NEAR(bvh.nearest({0, 0, 2.5}).squaredDistance, 0, 1e-24);
}

// anyWithin agrees with brute force on either side of the nearest distance,
// and the triangle it names is within the bound.
TEST(TriangleBvh, AnyWithinMatchesBruteForce) {
  TestMesh m = icosphere(3);
  TriangleBvh bvh(m.positions.data(), m.indices.data(), m.indices.size() / 3);
  SampleRandom random(23);
  auto squaredTo = [&](const Vec3d& q, uint32_t t) {
    return closestPointOnTriangle(q, m.vertex(m.indices[3 * t]), m.vertex(m.indices[3 * t + 1]), m.vertex(m.indices[3 * t + 2]))
        .squaredDistance;
  };
  int inside = 0, outside = 0;
  for (int i = 0; i < 300; ++i) {
    Vec3d query{random.nextUnit() * 4 - 2, random.nextUnit() * 4 - 2, random.nextUnit() * 4 - 2};
    double brute = std::numeric_limits<double>::infinity();
    for (uint32_t t = 0; t < m.indices.size() / 3; ++t) brute = std::min(brute, squaredTo(query, t));
    for (double bound : {0.5 * brute, brute, 1.5 * brute + 1e-12}) {
      uint32_t found = TriangleBvh::kNoHint;
      const bool any = bvh.anyWithin(query, bound, i % 3 == 0 ? TriangleBvh::kNoHint : uint32_t(i % 50), &found);
      EXPECT_EQ(any, brute <= bound) << "query " << i << " bound " << bound;
      if (any) {
        ASSERT_LT(found, m.indices.size() / 3);
        EXPECT_LE(squaredTo(query, found), bound);
        ++inside;
      } else {
        ++outside;
      }
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 100);
}

// The Hausdorff-only measurement gives exactly surfaceDistance's Hausdorff
// distance, with one reference (and its hierarchy) used for several first meshes.
TEST(SurfaceDistance, HausdorffAloneEqualsTheFullMeasurement) {
  const TestMesh fine = icosphere(4);
  SurfaceDistanceOptions options;
  options.areaSamples = 20000;
  auto reference = HausdorffReference::make(fine.view(), options);
  ASSERT_TRUE(reference.isOk()) << reference.status().message();
  TestMesh moved = icosphere(3);
  for (size_t i = 0; i < moved.positions.size(); i += 7) moved.positions[i] *= 1.05f;  // not only sagitta
  const TestMesh others[] = {icosphere(1), icosphere(2), moved, cube(0.3), fine};
  for (const TestMesh& a : others) {
    auto full = surfaceDistance(a.view(), fine.view(), options);
    auto alone = reference->distanceFrom(a.view());
    ASSERT_TRUE(full.isOk() && alone.isOk());
    EXPECT_EQ(*alone, full->hausdorff);
  }
  EXPECT_LT(*reference->distanceFrom(fine.view()), 1e-12);  // area samples round off the surface
  // An invalid mesh is refused, on either side.
  TestMesh broken = icosphere(1);
  broken.indices[0] = 100000;
  EXPECT_FALSE(reference->distanceFrom(broken.view()).isOk());
  EXPECT_FALSE(HausdorffReference::make(broken.view()).isOk());
}

// --- the sampler -------------------------------------------------------------

TEST(SurfaceSampler, StratifiedCountsAndVerticesOnce) {
  // Two disjoint triangles of area 0.5 and 1.5, sharing no vertex, plus a
  // zero-area triangle that must get no area samples.
  TestMesh m;
  m.addTriangle(m.addVertex(0, 0, 0), m.addVertex(1, 0, 0), m.addVertex(0, 1, 0));
  m.addTriangle(m.addVertex(10, 0, 0), m.addVertex(13, 0, 0), m.addVertex(10, 1, 0));
  uint32_t d0 = m.addVertex(20, 0, 0), d1 = m.addVertex(22, 0, 0);
  m.addTriangle(d0, d1, d1);
  m.addVertex(99, 99, 99);  // unreferenced: not a sample
  const uint64_t kArea = 1001;
  SurfaceSampler sampler(m.positions.data(), m.positions.size() / 3, m.indices.data(), m.indices.size() / 3, kArea, 3);
  EXPECT_EQ(sampler.vertexSampleCount(), 8u);
  EXPECT_EQ(sampler.areaSampleCount(), kArea);
  EXPECT_DOUBLE_EQ(sampler.totalArea(), 4.0);  // twice the area
  uint64_t first = 0, second = 0, onDegenerate = 0, total = 0;
  Vec3d p, sumFirst;
  while (sampler.next(p)) {
    ++total;
    ASSERT_EQ(p.z, 0);
    ASSERT_NE(p.x, 99);
    if (p.x < 5) {
      ++first;
      sumFirst = {sumFirst.x + p.x, sumFirst.y + p.y, 0};
    } else if (p.x < 15) {
      ++second;
    } else {
      ++onDegenerate;
    }
  }
  EXPECT_EQ(total, kArea + 8);
  EXPECT_EQ(onDegenerate, 2u);  // its two distinct vertices, nothing on the segment
  // 1001 * 1/4 = 250.25 and 1001 * 3/4 = 750.75, rounded either way, plus 3 corners each.
  EXPECT_GE(first, 250u + 3);
  EXPECT_LE(first, 251u + 3);
  EXPECT_EQ(first + second, kArea + 6);
  // Uniform inside the triangle: the mean is near its centroid (1/3, 1/3).
  EXPECT_NEAR(sumFirst.x / double(first), 1.0 / 3, 0.03);
  EXPECT_NEAR(sumFirst.y / double(first), 1.0 / 3, 0.03);
}

TEST(SurfaceSampler, PointsStayInTheirTriangle) {
  const Vec3d a{1, 2, 3}, b{4, 0, 3}, c{2, 5, -1};
  SampleRandom random(5);
  for (int i = 0; i < 1000; ++i) {
    Vec3d p = pointInTriangle(a, b, c, random.nextUnit(), random.nextUnit());
    EXPECT_LT(distanceTo(p, a, b, c), 1e-12);
  }
}

// --- the metric --------------------------------------------------------------

TEST(SurfaceDistance, IdenticalMeshesGiveZero) {
  TestMesh m = icosphere(2);
  auto r = surfaceDistance(m.view(), m.view());
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_LT(r->hausdorff, 1e-12);
  EXPECT_LT(r->rms, 1e-12);
  EXPECT_EQ(r->aToB.min, 0);  // vertices lie exactly on the other surface
  EXPECT_EQ(r->aToB.vertexSamples, m.positions.size() / 3);
  EXPECT_EQ(r->aToB.areaSamples, defaultAreaSamples(m.indices.size() / 3));
  EXPECT_EQ(r->samples, r->aToB.samples + r->bToA.samples);
  // Edge midpoints of the icosahedron reach the poles (±1, 0, 0) etc., so the box is [-1, 1]^3.
  EXPECT_NEAR(r->diag, 2 * std::sqrt(3.0), 1e-6);
}

TEST(SurfaceDistance, ParallelSquaresAreExactlyTheirOffsetApart) {
  // Every point of one square is straight above or below a point of the
  // other, so every sample is at distance d: max = mean = rms = d exactly.
  const double d = 0.25;
  TestMesh a = square(0), b = square(d);
  SurfaceDistanceOptions options;
  options.areaSamples = 20000;
  auto r = surfaceDistance(a.view(), b.view(), options);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  for (const DirectedDistance* dir : {&r->aToB, &r->bToA}) {
    EXPECT_NEAR(dir->max, d, 1e-12);
    EXPECT_NEAR(dir->min, d, 1e-12);
    EXPECT_NEAR(dir->mean, d, 1e-12);
    EXPECT_NEAR(dir->rms, d, 1e-12);
    EXPECT_EQ(dir->samples, 20000u + 4);
  }
  EXPECT_NEAR(r->hausdorff, d, 1e-12);
  EXPECT_NEAR(r->rms, d, 1e-12);
  EXPECT_DOUBLE_EQ(r->diag, std::sqrt(2.0));
  EXPECT_NEAR(r->rmsDiag, d / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r->hausdorffDiag, d / std::sqrt(2.0), 1e-12);
}

TEST(SurfaceDistance, TranslatedCubeMatchesTheAnalyticValues) {
  // A unit cube and a copy moved by t along x. The Hausdorff distance is t
  // (the -x face of A and the +x face of B are t from everything). The mean
  // squared distance over A's surface, integrated face by face, is
  //   -x face: t^2;  4 side faces: t^3/3 each;
  //   +x face (inside B, distance min(t, distance to the face's border)):
  //     4 (t^3/3 - t^4/2) + t^2 (1 - 2t)^2,  for t <= 1/2;
  // over the total area 6, and B -> A is the same by symmetry.
  const double t = 0.1;
  TestMesh a = cube(0), b = cube(t);
  auto r = surfaceDistance(a.view(), b.view());
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_NEAR(r->hausdorff, t, 1e-7);  // float coordinates: 0.1f
  const double integral = t * t + 4 * t * t * t / 3 + 4 * (t * t * t / 3 - t * t * t * t / 2) + t * t * (1 - 2 * t) * (1 - 2 * t);
  const double areaRms = std::sqrt(integral / 6);
  // The 8 vertex samples (4 at distance t, 4 at 0) barely move it.
  EXPECT_NEAR(r->aToB.rms, areaRms, 0.01 * areaRms);
  EXPECT_NEAR(r->bToA.rms, areaRms, 0.01 * areaRms);
  EXPECT_NEAR(r->rms, areaRms, 0.01 * areaRms);
  EXPECT_LT(r->rms, t);
  EXPECT_LT(r->aToB.min, 1e-12);  // e.g. A's vertex (1, 0, 0) lies on an edge of B
}

TEST(SurfaceDistance, SphereAgainstFinerSphereIsBoundedBySagitta) {
  // Both are convex polyhedra inscribed in the unit sphere, so along any ray
  // from the centre their surfaces lie between radius (1 - s) and 1, where s
  // is the largest sagitta: 1 minus the smallest distance of a face plane
  // from the centre. Hence the Hausdorff distance is at most s.
  TestMesh coarse = icosphere(2), fine = icosphere(4);
  double sagitta = 0;
  for (const TestMesh* m : {&coarse, &fine}) {
    for (size_t i = 0; i < m->indices.size(); i += 3) {
      Vec3d a = m->vertex(m->indices[i]), b = m->vertex(m->indices[i + 1]), c = m->vertex(m->indices[i + 2]);
      Vec3d u = minus(b, a), v = minus(c, a);
      Vec3d n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
      double planeDistance = std::abs(n.x * a.x + n.y * a.y + n.z * a.z) / length(n);
      sagitta = std::max(sagitta, 1 - planeDistance);
    }
  }
  SurfaceDistanceOptions options;
  options.areaSamples = 50000;
  auto r = surfaceDistance(coarse.view(), fine.view(), options);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_GT(r->hausdorff, 0.2 * sagitta);
  EXPECT_LE(r->hausdorff, sagitta + 1e-6);  // float vertices sit within 1e-7 of the sphere
  EXPECT_GT(r->rms, 0);
  EXPECT_LT(r->rms, r->hausdorff);
}

TEST(SurfaceDistance, SameInputGivesTheSameResult) {
  TestMesh coarse = icosphere(1), fine = icosphere(3);
  SurfaceDistanceOptions options;
  options.areaSamples = 30000;
  auto first = surfaceDistance(coarse.view(), fine.view(), options);
  auto second = surfaceDistance(coarse.view(), fine.view(), options);
  ASSERT_TRUE(first.isOk() && second.isOk());
  EXPECT_EQ(first->rms, second->rms);
  EXPECT_EQ(first->hausdorff, second->hausdorff);
  EXPECT_EQ(first->aToB.mean, second->aToB.mean);
  EXPECT_EQ(first->bToA.mean, second->bToA.mean);
  // The seed is what fixes the samples: another seed moves the estimate, a little.
  options.seed = 12345;
  auto reseeded = surfaceDistance(coarse.view(), fine.view(), options);
  ASSERT_TRUE(reseeded.isOk());
  EXPECT_NE(reseeded->aToB.mean, first->aToB.mean);
  EXPECT_NEAR(reseeded->rms, first->rms, 0.02 * first->rms);
}

TEST(SurfaceDistance, ZeroAreaTrianglesAreStillTargets) {
  // A: the unit square plus a small triangle near x = 5. B: the square plus a
  // degenerate triangle (a segment from x = 5 to 6) right below it. A's small
  // triangle is 0.01 from that segment, not about 4 from B's square.
  TestMesh a = square(0), b = square(0);
  a.addTriangle(a.addVertex(5, 0, 0.01), a.addVertex(5.5, 0, 0.01), a.addVertex(5.25, 0, 0.01));  // zero area too
  a.addTriangle(a.addVertex(5, 0, 0.01), a.addVertex(5.5, 0, 0.01), a.addVertex(5.5, 0.001, 0.01));
  uint32_t s0 = b.addVertex(5, 0, 0), s1 = b.addVertex(6, 0, 0);
  b.addTriangle(s0, s1, s1);
  auto r = surfaceDistance(a.view(), b.view());
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_NEAR(r->aToB.max, 0.01, 1e-3);
  // B -> A: the segment's vertex at x = 6 is 0.5 from A's nearest point (5.5, 0, 0.01).
  EXPECT_NEAR(r->bToA.max, std::sqrt(0.25 + 1e-4), 1e-6);
  EXPECT_EQ(r->bToA.vertexSamples, 6u);
}

TEST(SurfaceDistance, RejectsInvalidInput) {
  TestMesh good = square(0);
  TestMesh empty;
  auto r = surfaceDistance(empty.view(), good.view());
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), StatusCode::InvalidArgument);
  EXPECT_NE(r.status().message().find("first mesh"), std::string::npos);

  TestMesh noTriangles = square(0);
  noTriangles.indices.clear();
  EXPECT_FALSE(surfaceDistance(good.view(), noTriangles.view()).isOk());

  TestMesh nan = square(0);
  nan.positions[4] = std::numeric_limits<float>::quiet_NaN();
  auto rn = surfaceDistance(good.view(), nan.view());
  ASSERT_FALSE(rn.isOk());
  EXPECT_NE(rn.status().message().find("second mesh"), std::string::npos);
  EXPECT_NE(rn.status().message().find("vertex 1"), std::string::npos);

  TestMesh inf = square(0);
  inf.positions[0] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(surfaceDistance(inf.view(), good.view()).isOk());

  TestMesh badIndex = square(0);
  badIndex.indices[5] = 4;
  auto rb = surfaceDistance(badIndex.view(), good.view());
  ASSERT_FALSE(rb.isOk());
  EXPECT_NE(rb.status().message().find("triangle 1"), std::string::npos);

  SurfaceDistanceOptions tooMany;
  tooMany.areaSamples = kMaxAreaSamples + 1;
  EXPECT_FALSE(surfaceDistance(good.view(), good.view(), tooMany).isOk());
  EXPECT_FALSE(directedSurfaceDistance(good.view(), empty.view()).isOk());
}

TEST(SurfaceDistance, DirectedMatchesTheSymmetricParts) {
  TestMesh coarse = icosphere(1), fine = icosphere(2);
  SurfaceDistanceOptions options;
  options.areaSamples = 5000;
  auto both = surfaceDistance(coarse.view(), fine.view(), options);
  auto forward = directedSurfaceDistance(coarse.view(), fine.view(), options);
  auto backward = directedSurfaceDistance(fine.view(), coarse.view(), options);
  ASSERT_TRUE(both.isOk() && forward.isOk() && backward.isOk());
  EXPECT_EQ(both->aToB.rms, forward->rms);
  EXPECT_EQ(both->bToA.max, backward->max);
  // The pooled RMS lies between the two directions' values.
  EXPECT_GE(both->rms, std::min(forward->rms, backward->rms));
  EXPECT_LE(both->rms, std::max(forward->rms, backward->rms));
  const double n1 = double(forward->samples), n2 = double(backward->samples);
  EXPECT_NEAR(both->rms,
              std::sqrt((n1 * forward->rms * forward->rms + n2 * backward->rms * backward->rms) / (n1 + n2)),
              1e-15);
}

}  // namespace
}  // namespace pwmesh
