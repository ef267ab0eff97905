// Deterministic sampling of a triangle mesh surface, as Metro does it: every
// referenced vertex once, plus a requested number of points spread over the
// faces in proportion to their area. Zero-area triangles get no area samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pwmesh/point_triangle_distance.h"

namespace pwmesh {

// splitmix64: a tiny generator whose output is the same on every platform
// (std:: distributions are not), so the sample points are reproducible.
class SampleRandom {
 public:
  explicit SampleRandom(uint64_t seed) : state_(seed) {}
  uint64_t nextBits();
  double nextUnit();  // uniform in [0, 1), 53 random bits
 private:
  uint64_t state_;
};

// A uniformly distributed point of triangle abc from two uniform numbers in [0, 1).
Vec3d pointInTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& c, double u1, double u2);

// Yields the samples triangle by triangle, so consecutive samples are close
// together whenever the mesh's triangle order is coherent: first the corners
// of a triangle that no earlier triangle had, then its area samples.
//
// Area samples are stratified: triangle t gets floor(C(t) + u) - floor(C(t-1) + u)
// samples, where C(t) = areaSamples * (area of triangles 0..t) / total area and
// u is one random offset, so every triangle gets its expected count rounded up
// or down, and the total is exactly areaSamples (0 if the total area is 0).
// Inside a triangle the points are uniform random.
//
// The mesh must be valid (indices in range, finite positions); the arrays must
// outlive the sampler.
class SurfaceSampler {
 public:
  SurfaceSampler(const float* positions, size_t vertexCount, const uint32_t* indices, size_t triangleCount,
                 uint64_t areaSamples, uint64_t seed);

  // The next sample, or false when every sample has been produced.
  bool next(Vec3d& point);

  uint64_t vertexSampleCount() const { return vertexSamples_; }
  uint64_t areaSampleCount() const { return areaSamples_; }
  double totalArea() const { return totalArea_; }

 private:
  Vec3d vertex(uint32_t i) const;
  void beginTriangle();

  const float* positions_;
  const uint32_t* indices_;
  size_t triangleCount_;
  uint64_t areaSamples_ = 0;
  uint64_t vertexSamples_ = 0;
  double totalArea_ = 0;
  SampleRandom random_;
  double offset_ = 0;            // the stratification offset u
  std::vector<bool> seen_;       // vertices already produced

  size_t lastWithArea_ = 0;      // the last triangle of positive area: it takes the rounding rest
  size_t triangle_ = 0;          // the triangle being sampled
  int corner_ = 0;               // next corner of it to consider, 0..3
  uint64_t remaining_ = 0;       // area samples left in it
  uint64_t assigned_ = 0;        // area samples given to earlier triangles
  double cumulativeArea_ = 0;    // area of triangles before triangle_
  Vec3d a_, b_, c_;
};

// Twice the area of triangle abc.
double doubleArea(const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace pwmesh
