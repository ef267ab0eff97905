// Metro-style distance between two triangle surfaces: the symmetric Hausdorff
// distance and the RMS surface distance, estimated by sampling each surface and
// measuring the exact distance from every sample to the other surface.
//
// What is measured, per direction X -> Y:
//   samples: every vertex of X that a triangle references (once each), plus
//     areaSamples points spread over X's triangles in proportion to their area
//     (see SurfaceSampler), from a fixed seed, so results are deterministic.
//   d(p): the exact Euclidean distance from sample p to the closest point of
//     any triangle of Y (zero-area triangles of Y included).
//   min, max, mean = sum d / n, rms = sqrt(sum d^2 / n), n = sample count.
// These are the quantities MeshLab's "Hausdorff Distance" filter reports for
// one direction when it samples vertices and faces (Sample Vertices + Sample
// Faces, with Number of samples = areaSamples).
//
// Symmetric values:
//   hausdorff = max(aToB.max, bToA.max)
//   rms = sqrt((nAB * rmsAB^2 + nBA * rmsBA^2) / (nAB + nBA)), the RMS over the
//     pooled samples of both directions. (Some papers quote max(rmsAB, rmsBA)
//     instead; both per-direction values are in the result to derive it.)
//   diag = the bounding-box diagonal of A's referenced vertices;
//   hausdorffDiag = hausdorff / diag, rmsDiag = rms / diag (0 if diag is 0).
#pragma once

#include <cstddef>
#include <cstdint>

#include "pwmesh/status.h"
#include "pwmesh/triangle_bvh.h"

namespace pwmesh {

// A triangle mesh as raw arrays, independent of any file format.
struct TriangleMeshView {
  const float* positions = nullptr;  // x, y, z per vertex
  size_t vertexCount = 0;
  const uint32_t* indices = nullptr;  // 3 per triangle
  size_t triangleCount = 0;
};

// The default number of area samples for a mesh: 10 per triangle (Metro's
// default), at least kMinDefaultAreaSamples.
constexpr uint64_t kMinDefaultAreaSamples = 100000;
// The most area samples accepted per direction, to keep the run time bounded.
constexpr uint64_t kMaxAreaSamples = 100000000;
constexpr uint64_t kDefaultSampleSeed = 0x70776d6573682d64ull;  // "pwmesh-d"

uint64_t defaultAreaSamples(size_t triangleCount);

struct SurfaceDistanceOptions {
  // Area samples per direction; 0 picks defaultAreaSamples() of the sampled mesh.
  uint64_t areaSamples = 0;
  uint64_t seed = kDefaultSampleSeed;
};

struct DirectedDistance {
  double min = 0;
  double max = 0;
  double mean = 0;
  double rms = 0;
  uint64_t samples = 0;        // vertexSamples + areaSamples
  uint64_t vertexSamples = 0;
  uint64_t areaSamples = 0;
};

struct SurfaceDistance {
  DirectedDistance aToB;  // samples of A, distances to B
  DirectedDistance bToA;  // samples of B, distances to A
  double hausdorff = 0;
  double rms = 0;
  double diag = 0;
  double hausdorffDiag = 0;
  double rmsDiag = 0;
  uint64_t samples = 0;  // aToB.samples + bToA.samples
};

// Checks that a mesh can be measured: at least one triangle, indices below
// vertexCount, every coordinate finite. The message does not name the mesh;
// callers add that with withContext().
Status validateTriangleMesh(const TriangleMeshView& mesh);

// Errors (InvalidArgument): either mesh fails validateTriangleMesh() (the
// message says "first mesh" or "second mesh"), or options.areaSamples exceeds
// kMaxAreaSamples.
Result<SurfaceDistance> surfaceDistance(const TriangleMeshView& a, const TriangleMeshView& b,
                                        const SurfaceDistanceOptions& options = {});

// One direction only: samples of `sampled`, distances to `target`. Both must be valid.
Result<DirectedDistance> directedSurfaceDistance(const TriangleMeshView& sampled, const TriangleMeshView& target,
                                                 const SurfaceDistanceOptions& options = {});

// surfaceDistance(a, reference).hausdorff, for many meshes a measured against
// one reference (the converter's levels against the last): the reference is
// checked and its hierarchy built once, and a sample is searched exactly only
// when no triangle lies within the largest distance so far, so most samples
// cost a short search. The same samples and exact distances give the same value.
class HausdorffReference {
 public:
  // Errors as surfaceDistance()'s, with the reference as its second mesh. The
  // reference's arrays must outlive the result.
  static Result<HausdorffReference> make(const TriangleMeshView& reference, const SurfaceDistanceOptions& options = {});
  // Errors as surfaceDistance()'s for its first mesh.
  Result<double> distanceFrom(const TriangleMeshView& a) const;

 private:
  HausdorffReference(const TriangleMeshView& reference, const SurfaceDistanceOptions& options)
      : reference_(reference), options_(options), hierarchy_(reference.positions, reference.indices, reference.triangleCount) {}

  TriangleMeshView reference_;
  SurfaceDistanceOptions options_;
  TriangleBvh hierarchy_;
};

}  // namespace pwmesh
