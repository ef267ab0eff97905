// The base mesh (level 0): single-rate connectivity and predicted geometry.
//
// Triangles are coded in order, three corners each. A corner is either the
// next vertex not used yet (one bit), or a back-reference to a used vertex
// (distance from the newest one). A vertex's position is coded when it is
// first used, predicted from the corners of its triangle already known.
// Vertices no triangle uses (isolated points) follow, delta-coded.
// A template over the coder, like refinement.h, so both sides share one definition.
#pragma once

#include <cstdint>
#include <string>

#include "pwmesh/codec/entropy_models.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/codec/integer_coder.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {

struct BaseMeshModels {
  BitModel newVertex[3];
  IntegerModel reference;
  IntegerModel coordinate[2][3];  // [first corner of a triangle or not][axis]
};

// The decoder's oracle; the encoder supplies the real answers.
struct NoBaseOracle {
  uint32_t corner(uint32_t /*triangle*/, int /*k*/) { return 0; }
  int32_t position(uint32_t /*vertex*/, int /*axis*/) { return 0; }
};

template <class Coder, class Oracle>
Status codeBaseMesh(Coder& coder, Oracle& oracle, BaseMeshModels& models, MeshState& mesh, const LevelEntry& level,
                    const QuantGrid& grid) {
  const uint32_t V = level.vertexCount, F = level.triangleCount;
  mesh.positions.assign(3 * size_t(V), 0);
  mesh.triangles.assign(3 * size_t(F), 0);
  const int32_t maxValue = static_cast<int32_t>(grid.maxValue());
  bool ok = true;
  uint32_t next = 0;

  auto codePosition = [&](uint32_t v, const int64_t* prediction, int kind) -> bool {
    for (int k = 0; k < 3; ++k) {
      const int32_t p = static_cast<int32_t>(prediction[k]);
      const int32_t d = codeInteger(coder, models.coordinate[kind][k], Coder::kIsEncoder ? oracle.position(v, k) - p : 0, ok);
      const int64_t value = int64_t(p) + d;
      if (!ok || value < 0 || value > maxValue) return false;
      mesh.positions[3 * size_t(v) + k] = static_cast<int32_t>(value);
    }
    return true;
  };
  auto previousOrCentre = [&](uint32_t v, int64_t* prediction) {
    for (int k = 0; k < 3; ++k) prediction[k] = v > 0 ? mesh.positions[3 * size_t(v - 1) + k] : maxValue / 2;
  };

  for (uint32_t f = 0; f < F; ++f) {
    uint32_t* tri = &mesh.triangles[3 * size_t(f)];
    for (int k = 0; k < 3; ++k) {
      const uint32_t want = Coder::kIsEncoder ? oracle.corner(f, k) : 0;
      uint32_t v;
      if (coder.codeBit(models.newVertex[k], want == next ? 1 : 0)) {
        if (next >= V) return Status(StatusCode::Corrupt, "base mesh uses more vertices than it declares");
        v = next++;
        int64_t prediction[3];
        if (k == 0) {
          previousOrCentre(v, prediction);
        } else {
          for (int a = 0; a < 3; ++a) {
            int64_t s = 0;
            for (int j = 0; j < k; ++j) s += mesh.positions[3 * size_t(tri[j]) + a];
            prediction[a] = (s + k / 2) / k;
          }
        }
        if (!codePosition(v, prediction, k == 0 ? 0 : 1)) return Status(StatusCode::Corrupt, "base vertex outside the grid");
      } else {
        const int32_t back = codeInteger(coder, models.reference, static_cast<int32_t>(next - 1 - want), ok);
        if (!ok || back < 0 || uint32_t(back) >= next) return Status(StatusCode::Corrupt, "base mesh refers to a vertex not yet defined");
        v = next - 1 - static_cast<uint32_t>(back);
      }
      tri[k] = v;
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      return Status(StatusCode::Corrupt, "base triangle " + std::to_string(f) + " repeats a vertex");
  }
  // Isolated vertices.
  for (uint32_t v = next; v < V; ++v) {
    int64_t prediction[3];
    previousOrCentre(v, prediction);
    if (!codePosition(v, prediction, 0)) return Status(StatusCode::Corrupt, "base vertex outside the grid");
  }
  if constexpr (!Coder::kIsEncoder) {
    if (coder.overran()) return Status(StatusCode::Truncated, "base mesh ends before its last symbol");
  }
  buildTwins(mesh);
  return Status::ok();
}

}  // namespace pwmesh::codec
