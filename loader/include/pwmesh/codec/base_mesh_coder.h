// The base mesh (level 0): single-rate connectivity and predicted geometry.
//
// Triangles are coded in order, three corners each. A corner is either the
// next vertex not used yet (one bit), or a back-reference to a used vertex
// (distance from the newest one). A vertex's position is coded when it is
// first used, predicted from the corners of its triangle already known.
// Vertices no triangle uses (isolated points) follow, delta-coded.
//
// With attributes, each corner also names its wedge: a new vertex brings a new
// wedge; a used vertex either brings another one (a seam) or reuses one of its
// wedges, counted back from its newest. A new wedge's integers are predicted
// from the wedge coded before it.
// A template over the coder, like refinement.h, so both sides share one definition.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "pwmesh/codec/entropy_models.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/codec/integer_coder.h"
#include "pwmesh/codec/lifting.h"
#include "pwmesh/codec/mesh_state.h"
#include "pwmesh/status.h"

namespace pwmesh::codec {

struct BaseMeshModels {
  BitModel rawPositions;
  BitModel newVertex[4];  // by corner; 3: the third corner of an attached triangle
  BitModel attached;
  IntegerModel parentOffset;
  IntegerModel reference;
  IntegerModel coordinate[2][3];  // [first corner of a triangle or not][axis]
  BitModel newWedge;
  IntegerModel wedgeReference;
  std::vector<IntegerModel> attribute;  // one per coded attribute integer
  std::vector<FrequencyModel> shift = std::vector<FrequencyModel>(kShiftContexts, FrequencyModel(kMaxQuantBits - kMinAdaptiveBits + 1));

  BaseMeshModels() { setExponentPrior(parentOffset, 2); }  // offsets are mostly 0 to 5
};

// The decoder's oracle; the encoder supplies the real answers.
struct NoBaseOracle {
  uint32_t corner(uint32_t /*triangle*/, int /*k*/) { return 0; }
  int32_t position(uint32_t /*vertex*/, int /*axis*/) { return 0; }
  // The decoder wedge this corner uses, or -1 when the corner brings a new one.
  int64_t cornerWedge(uint32_t /*triangle*/, int /*k*/) { return -1; }
  // Called when wedge `wedge` of vertex `vertex` is created at corner k of a
  // triangle (triangle = UINT32_MAX for an isolated vertex), before its values.
  void wedgeCreated(uint32_t /*triangle*/, int /*k*/, uint32_t /*vertex*/, uint32_t /*wedge*/) {}
  int32_t wedgeValue(uint32_t /*wedge*/, int /*component*/) { return 0; }
  int shift(uint32_t /*vertex*/) { return 0; }
  bool rawPositions() { return false; }
  // The half-edge of an earlier triangle that triangle f is attached to (its
  // first two corners are that edge reversed), or -1.
  int64_t parentEdge(uint32_t /*f*/) { return -1; }
};

template <class Coder, class Oracle>
Status codeBaseMesh(Coder& coder, Oracle& oracle, BaseMeshModels& models, MeshState& mesh, const LevelEntry& level,
                    const QuantGrid& grid, const std::vector<int32_t>& attributeMaxima, bool adaptive = false,
                    bool lifting = false, bool finalLevel = true) {
  const uint32_t V = level.vertexCount, F = level.triangleCount, W = level.wedgeCount;
  const int stride = static_cast<int>(attributeMaxima.size());
  mesh.positions.assign(3 * size_t(V), 0);
  mesh.triangles.assign(3 * size_t(F), 0);
  mesh.adaptive = adaptive;
  mesh.precisionShift.assign(adaptive ? V : 0, 0);
  const int maxShift = grid.bits - kMinAdaptiveBits;
  mesh.attributeStride = stride;
  if (stride > 0) {
    mesh.cornerWedges.assign(3 * size_t(F), 0);
    mesh.wedgeVertex.clear();
    mesh.wedgeVertex.reserve(W);
    mesh.wedgeValues.clear();
    mesh.wedgeValues.reserve(size_t(W) * size_t(stride));
    models.attribute.resize(size_t(stride));
  }
  std::vector<int64_t> newestWedge(stride > 0 ? V : 0, -1);  // per vertex: its newest wedge
  std::vector<int64_t> olderWedge;                           // per wedge: the same vertex's previous wedge
  const int32_t maxValue = static_cast<int32_t>(grid.maxValue());
  // A lifted base may lie off the grid, unless it is the last level (lifting.h).
  const PositionBounds bounds = positionBounds(grid.maxValue(), lifting, finalLevel);
  mesh.lifting = lifting;
  bool ok = true;
  uint32_t next = 0;
  // A small base's vertices lie far apart, and their predictions are worse
  // than no prediction: the encoder may send them as plain grid coordinates.
  const bool raw = coder.codeBit(models.rawPositions, Coder::kIsEncoder && oracle.rawPositions() ? 1 : 0) != 0;

  // With adaptive precision the vertex is sent without its `shift` low bits
  // and rebuilt at the centre of its cell, as in refinement.h.
  auto codePosition = [&](uint32_t v, const int64_t* prediction, int kind) -> bool {
    int shift = 0;
    if (adaptive) {
      const int context = v > 0 ? std::min<int>(mesh.precisionShift[v - 1], kShiftContexts - 1) : 0;
      shift = coder.codeSymbol(models.shift[size_t(context)], Coder::kIsEncoder ? oracle.shift(v) : 0);
      if (shift > maxShift) return false;
      mesh.precisionShift[v] = static_cast<uint8_t>(shift);
    }
    const int64_t low = bounds.low >> shift, high = bounds.high >> shift;
    const int plainBits = bitLength(static_cast<uint32_t>(high - low));
    for (int k = 0; k < 3; ++k) {
      const int32_t target = Coder::kIsEncoder ? (oracle.position(v, k) >> shift) : 0;
      int64_t value;
      if (raw) {
        value = low + coder.codeDirect(plainBits, static_cast<uint32_t>(target - low));
      } else {
        const int32_t p = static_cast<int32_t>(prediction[k] >> shift);
        value = int64_t(p) + codeInteger(coder, models.coordinate[kind][k], target - p, ok);
      }
      if (!ok || value < low || value > high) return false;
      mesh.positions[3 * size_t(v) + k] = static_cast<int32_t>(cellCentre(value, shift));
    }
    return true;
  };
  auto previousOrCentre = [&](uint32_t v, int64_t* prediction) {
    for (int k = 0; k < 3; ++k) prediction[k] = v > 0 ? mesh.positions[3 * size_t(v - 1) + k] : maxValue / 2;
  };
  // Creates a wedge of vertex v and codes its integers against the previous wedge's.
  auto newWedge = [&](uint32_t v, uint32_t f, int k) -> int64_t {
    const uint32_t w = static_cast<uint32_t>(mesh.wedgeVertex.size());
    if (w >= W) return -1;
    if constexpr (Coder::kIsEncoder) oracle.wedgeCreated(f, k, v, w);
    mesh.wedgeVertex.push_back(v);
    olderWedge.push_back(newestWedge[v]);
    newestWedge[v] = w;
    for (int c = 0; c < stride; ++c) {
      const int32_t prediction = w > 0 ? mesh.wedgeValues[size_t(w - 1) * size_t(stride) + size_t(c)] : 0;
      const int32_t d = codeInteger(coder, models.attribute[size_t(c)], Coder::kIsEncoder ? oracle.wedgeValue(w, c) - prediction : 0, ok);
      const int64_t value = int64_t(prediction) + d;
      if (!ok || !attributeValueInRange(value, attributeMaxima[size_t(c)])) return -1;
      mesh.wedgeValues.push_back(static_cast<int32_t>(value));
    }
    return w;
  };

  uint32_t parent = 0;  // the triangle the last attached one was attached to; they only grow
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t* tri = &mesh.triangles[3 * size_t(f)];
    // A triangle attached to an edge of an earlier one starts with that edge,
    // reversed, which is coded as its offset from the last parent's first half-edge.
    int known = 0;
    if (f > 0) {
      const int64_t want = Coder::kIsEncoder ? oracle.parentEdge(f) : -1;
      if (coder.codeBit(models.attached, want >= 0 ? 1 : 0)) {
        const int32_t offset = codeInteger(coder, models.parentOffset, Coder::kIsEncoder ? static_cast<int32_t>(want - 3 * int64_t(parent)) : 0, ok);
        const int64_t e = 3 * int64_t(parent) + offset;
        if (!ok || offset < 0 || e >= 3 * int64_t(f)) return Status(StatusCode::Corrupt, "base triangle " + std::to_string(f) + " attaches to an edge not yet decoded");
        parent = static_cast<uint32_t>(e / 3);
        tri[0] = mesh.triangles[nextHalfEdge(static_cast<uint32_t>(e))];
        tri[1] = mesh.triangles[static_cast<uint32_t>(e)];
        known = 2;
      }
    }
    for (int k = 0; k < 3; ++k) {
      const uint32_t want = Coder::kIsEncoder ? oracle.corner(f, k) : 0;
      uint32_t v;
      bool fresh = false;
      if (k < known) {
        v = tri[k];
      } else if (coder.codeBit(models.newVertex[known == 2 ? 3 : k], want == next ? 1 : 0)) {
        if (next >= V) return Status(StatusCode::Corrupt, "base mesh uses more vertices than it declares");
        v = next++;
        fresh = true;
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
      if (Coder::kIsEncoder && v != want) return Status(StatusCode::Internal, "base corner does not match its attachment");
      tri[k] = v;
      if (stride == 0) continue;
      // The corner's wedge.
      const int64_t wantWedge = Coder::kIsEncoder ? oracle.cornerWedge(f, k) : -1;
      int64_t w;
      if (fresh || coder.codeBit(models.newWedge, wantWedge < 0 ? 1 : 0)) {
        w = newWedge(v, f, k);
        if (w < 0) return Status(StatusCode::Corrupt, "base wedge out of range");
      } else {
        int32_t steps = 0;
        if constexpr (Coder::kIsEncoder) {
          for (int64_t x = newestWedge[v]; x >= 0 && x != wantWedge; x = olderWedge[size_t(x)]) ++steps;
        }
        steps = codeInteger(coder, models.wedgeReference, steps, ok);
        w = newestWedge[v];
        for (int32_t i = 0; ok && i < steps && w >= 0; ++i) w = olderWedge[size_t(w)];
        if (!ok || steps < 0 || w < 0) return Status(StatusCode::Corrupt, "base corner refers to a wedge its vertex does not have");
      }
      mesh.cornerWedges[3 * size_t(f) + size_t(k)] = static_cast<uint32_t>(w);
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      return Status(StatusCode::Corrupt, "base triangle " + std::to_string(f) + " repeats a vertex");
  }
  // Isolated vertices, each with one wedge.
  for (uint32_t v = next; v < V; ++v) {
    int64_t prediction[3];
    previousOrCentre(v, prediction);
    if (!codePosition(v, prediction, 0)) return Status(StatusCode::Corrupt, "base vertex outside the grid");
    if (stride > 0 && newWedge(v, UINT32_MAX, 0) < 0) return Status(StatusCode::Corrupt, "base wedge out of range");
  }
  if (stride > 0 && mesh.wedgeVertex.size() != W) return Status(StatusCode::Corrupt, "base mesh does not have the wedges it declares");
  if constexpr (!Coder::kIsEncoder) {
    if (coder.overran()) return Status(StatusCode::Truncated, "base mesh ends before its last symbol");
  }
  buildTwins(mesh);
  return Status::ok();
}

}  // namespace pwmesh::codec
