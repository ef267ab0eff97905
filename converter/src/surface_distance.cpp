#include "pwmesh/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pwmesh/surface_sampler.h"
#include "pwmesh/triangle_bvh.h"

namespace pwmesh {

uint64_t defaultAreaSamples(size_t triangleCount) {
  return std::max<uint64_t>(kMinDefaultAreaSamples, 10 * static_cast<uint64_t>(triangleCount));
}

Status validateTriangleMesh(const TriangleMeshView& mesh) {
  if (mesh.triangleCount == 0 || mesh.vertexCount == 0)
    return errorStatus(StatusCode::InvalidArgument, "mesh has no triangles");
  if (mesh.positions == nullptr || mesh.indices == nullptr)
    return errorStatus(StatusCode::InvalidArgument, "mesh arrays are missing");
  if (mesh.vertexCount > UINT32_MAX)
    return errorStatus(StatusCode::InvalidArgument, "mesh has more than 2^32 - 1 vertices");
  for (size_t i = 0; i < 3 * mesh.vertexCount; ++i) {
    if (!std::isfinite(mesh.positions[i]))
      return errorStatus(StatusCode::InvalidArgument,
                         "vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  }
  for (size_t i = 0; i < 3 * mesh.triangleCount; ++i) {
    if (mesh.indices[i] >= mesh.vertexCount)
      return errorStatus(StatusCode::InvalidArgument, "triangle " + std::to_string(i / 3) + " refers to vertex " +
                                                          std::to_string(mesh.indices[i]) + " of " +
                                                          std::to_string(mesh.vertexCount));
  }
  return Status::ok();
}

namespace {

Status validateOptions(const SurfaceDistanceOptions& options) {
  if (options.areaSamples > kMaxAreaSamples)
    return errorStatus(StatusCode::InvalidArgument, "sample count " + std::to_string(options.areaSamples) +
                                                        " exceeds the limit of " + std::to_string(kMaxAreaSamples));
  return Status::ok();
}

// The samples of `sampled` that both measurements below take.
SurfaceSampler samplerOf(const TriangleMeshView& sampled, const SurfaceDistanceOptions& options) {
  const uint64_t areaSamples = options.areaSamples ? options.areaSamples : defaultAreaSamples(sampled.triangleCount);
  return SurfaceSampler(sampled.positions, sampled.vertexCount, sampled.indices, sampled.triangleCount, areaSamples, options.seed);
}

DirectedDistance measure(const TriangleMeshView& sampled, const TriangleBvh& target,
                         const SurfaceDistanceOptions& options) {
  SurfaceSampler sampler = samplerOf(sampled, options);
  DirectedDistance d;
  d.vertexSamples = sampler.vertexSampleCount();
  d.areaSamples = sampler.areaSampleCount();
  double sum = 0, sumSquares = 0, minimum = INFINITY, maximum = 0;
  uint64_t count = 0;
  // Consecutive samples are close together, so the previous answer is a
  // good first guess that lets the search prune most of the tree at once.
  uint32_t hint = TriangleBvh::kNoHint;
  Vec3d p;
  while (sampler.next(p)) {
    TriangleBvh::Nearest nearest = target.nearest(p, hint);
    hint = nearest.triangle;
    const double distance = std::sqrt(nearest.squaredDistance);
    sum += distance;
    sumSquares += nearest.squaredDistance;
    minimum = std::min(minimum, distance);
    maximum = std::max(maximum, distance);
    ++count;
  }
  d.samples = count;
  d.min = count ? minimum : 0;
  d.max = maximum;
  d.mean = count ? sum / static_cast<double>(count) : 0;
  d.rms = count ? std::sqrt(sumSquares / static_cast<double>(count)) : 0;
  return d;
}

// The largest squared distance from a sample of `sampled` to `target`: the
// same maximum as measure()'s, squared (the square root is monotonic).
double largestSquaredDistance(const TriangleMeshView& sampled, const TriangleBvh& target, const SurfaceDistanceOptions& options) {
  SurfaceSampler sampler = samplerOf(sampled, options);
  double largest = 0;
  uint32_t hint = TriangleBvh::kNoHint;
  Vec3d p;
  while (sampler.next(p)) {
    if (target.anyWithin(p, largest, hint, &hint)) continue;  // it cannot raise the maximum
    const TriangleBvh::Nearest nearest = target.nearest(p, hint);
    hint = nearest.triangle;
    largest = std::max(largest, nearest.squaredDistance);
  }
  return largest;
}

TriangleBvh buildBvh(const TriangleMeshView& mesh) {
  return TriangleBvh(mesh.positions, mesh.indices, mesh.triangleCount);
}

double boundingBoxDiagonal(const TriangleMeshView& mesh) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < 3 * mesh.triangleCount; ++i) {
    const float* p = mesh.positions + 3 * size_t(mesh.indices[i]);
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = std::min(lo[axis], double(p[axis]));
      hi[axis] = std::max(hi[axis], double(p[axis]));
    }
  }
  const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

Result<DirectedDistance> directedSurfaceDistance(const TriangleMeshView& sampled, const TriangleMeshView& target,
                                                 const SurfaceDistanceOptions& options) {
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(sampled).withContext("sampled mesh"));
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(target).withContext("target mesh"));
  PWMESH_RETURN_IF_ERROR(validateOptions(options));
  return measure(sampled, buildBvh(target), options);
}

Result<SurfaceDistance> surfaceDistance(const TriangleMeshView& a, const TriangleMeshView& b,
                                        const SurfaceDistanceOptions& options) {
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(a).withContext("first mesh"));
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(b).withContext("second mesh"));
  PWMESH_RETURN_IF_ERROR(validateOptions(options));
  SurfaceDistance r;
  r.aToB = measure(a, buildBvh(b), options);
  r.bToA = measure(b, buildBvh(a), options);
  r.samples = r.aToB.samples + r.bToA.samples;
  r.hausdorff = std::max(r.aToB.max, r.bToA.max);
  const double pooledSquares = double(r.aToB.samples) * r.aToB.rms * r.aToB.rms +
                               double(r.bToA.samples) * r.bToA.rms * r.bToA.rms;
  r.rms = r.samples ? std::sqrt(pooledSquares / double(r.samples)) : 0;
  r.diag = boundingBoxDiagonal(a);
  r.hausdorffDiag = r.diag > 0 ? r.hausdorff / r.diag : 0;
  r.rmsDiag = r.diag > 0 ? r.rms / r.diag : 0;
  return r;
}

Result<HausdorffReference> HausdorffReference::make(const TriangleMeshView& reference, const SurfaceDistanceOptions& options) {
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(reference).withContext("second mesh"));
  PWMESH_RETURN_IF_ERROR(validateOptions(options));
  return HausdorffReference(reference, options);
}

Result<double> HausdorffReference::distanceFrom(const TriangleMeshView& a) const {
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(a).withContext("first mesh"));
  const double largest = std::max(largestSquaredDistance(a, hierarchy_, options_), largestSquaredDistance(reference_, buildBvh(a), options_));
  return std::sqrt(largest);
}

}  // namespace pwmesh
