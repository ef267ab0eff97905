#include "pwmesh/surface_sampler.h"

#include <algorithm>
#include <cmath>

namespace pwmesh {

uint64_t SampleRandom::nextBits() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double SampleRandom::nextUnit() { return static_cast<double>(nextBits() >> 11) * 0x1.0p-53; }

Vec3d pointInTriangle(const Vec3d& a, const Vec3d& b, const Vec3d& c, double u1, double u2) {
  // The square root makes the density uniform: without it points would
  // crowd towards corner a.
  const double s = std::sqrt(u1);
  const double wa = 1 - s, wb = s * (1 - u2), wc = s * u2;
  return {wa * a.x + wb * b.x + wc * c.x, wa * a.y + wb * b.y + wc * c.y, wa * a.z + wb * b.z + wc * c.z};
}

double doubleArea(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return std::sqrt(nx * nx + ny * ny + nz * nz);
}

SurfaceSampler::SurfaceSampler(const float* positions, size_t vertexCount, const uint32_t* indices,
                               size_t triangleCount, uint64_t areaSamples, uint64_t seed)
    : positions_(positions),
      indices_(indices),
      triangleCount_(triangleCount),
      random_(seed),
      seen_(vertexCount, false) {
  std::vector<bool> referenced(vertexCount, false);
  for (size_t t = 0; t < triangleCount; ++t) {
    for (int k = 0; k < 3; ++k) {
      uint32_t v = indices[3 * t + k];
      if (!referenced[v]) ++vertexSamples_;
      referenced[v] = true;
    }
    // Summed in the same order as in beginTriangle(), so the running sum
    // there ends exactly at this total.
    const double area = doubleArea(vertex(indices[3 * t]), vertex(indices[3 * t + 1]), vertex(indices[3 * t + 2]));
    totalArea_ += area;
    if (area > 0) lastWithArea_ = t;
  }
  areaSamples_ = totalArea_ > 0 ? areaSamples : 0;
  offset_ = random_.nextUnit();
  if (triangleCount_ > 0) beginTriangle();
}

Vec3d SurfaceSampler::vertex(uint32_t i) const {
  return {positions_[3 * size_t(i)], positions_[3 * size_t(i) + 1], positions_[3 * size_t(i) + 2]};
}

void SurfaceSampler::beginTriangle() {
  const uint32_t* tri = indices_ + 3 * triangle_;
  a_ = vertex(tri[0]);
  b_ = vertex(tri[1]);
  c_ = vertex(tri[2]);
  corner_ = 0;
  const double area = doubleArea(a_, b_, c_);
  cumulativeArea_ += area;
  // How many area samples triangles 0..triangle_ get together.
  uint64_t through = areaSamples_;
  if (triangle_ < lastWithArea_ && areaSamples_ > 0) {
    const double expected = std::floor(cumulativeArea_ * static_cast<double>(areaSamples_) / totalArea_ + offset_);
    through = expected <= 0 ? 0 : std::min<uint64_t>(static_cast<uint64_t>(expected), areaSamples_);
  }
  remaining_ = (area > 0 && through > assigned_) ? through - assigned_ : 0;
  assigned_ += remaining_;
}

bool SurfaceSampler::next(Vec3d& point) {
  while (triangle_ < triangleCount_) {
    while (corner_ < 3) {
      const uint32_t v = indices_[3 * triangle_ + corner_++];
      if (seen_[v]) continue;
      seen_[v] = true;
      point = vertex(v);
      return true;
    }
    if (remaining_ > 0) {
      --remaining_;
      const double u1 = random_.nextUnit();
      const double u2 = random_.nextUnit();
      point = pointInTriangle(a_, b_, c_, u1, u2);
      return true;
    }
    if (++triangle_ < triangleCount_) beginTriangle();
  }
  return false;
}

}  // namespace pwmesh
