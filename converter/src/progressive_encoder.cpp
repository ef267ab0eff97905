// The encoder: quantize, analyse (simplify pass by pass), then code the base
// mesh and every level from coarse to fine by running the decoder's own code
// (refinement.h, base_mesh_coder.h) with an oracle that knows the answers.
#include <cmath>
#include <string>
#include <unordered_map>

#include "mesh_simplifier.h"
#include "pwmesh/codec/base_mesh_coder.h"
#include "pwmesh/codec/range_encoder.h"
#include "pwmesh/codec/refinement.h"
#include "pwmesh/encoder.h"
#include "pwmesh/position_quantizer.h"

namespace pwmesh {
namespace {

constexpr size_t kMinRemovedPerLevel = 8;  // below this a level costs more than it saves

uint64_t edgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

struct BaseOracle {
  const std::vector<uint32_t>& triangles;  // decoder numbering
  const std::vector<int32_t>& grid;        // source numbering
  const std::vector<uint32_t>& decodedToSource;
  uint32_t corner(uint32_t f, int k) { return triangles[3 * size_t(f) + size_t(k)]; }
  int32_t position(uint32_t v, int axis) { return grid[3 * size_t(decodedToSource[v]) + size_t(axis)]; }
};

struct LevelOracle {
  using Split = codec::NoOracle::Split;
  const std::unordered_map<uint64_t, uint32_t>& byEdge;
  const std::vector<RemovedVertex>& removed;
  const std::vector<uint32_t>& decodedToSource;
  const std::vector<int32_t>& grid;
  const codec::RangeEncoder& coder;
  int chosenPredictor = 0;
  double connectivityBits = 0;
  std::vector<uint32_t> order;  // removed[] index of each split, in decoder order

  Split splitAt(const codec::MeshState& mesh, uint32_t h) {
    const uint32_t a = decodedToSource[mesh.from(h)], b = decodedToSource[mesh.to(h)];
    auto it = byEdge.find(edgeKey(a, b));
    if (it == byEdge.end()) return {};
    const RemovedVertex& r = removed[it->second];
    order.push_back(it->second);
    if (r.sideY == 0) return {true, r.sideX, 0};
    // Side X lies left of p2->p1; the decoder's first side lies left of a->b.
    return a == r.p2 ? Split{true, r.sideX, r.sideY} : Split{true, r.sideY, r.sideX};
  }
  int predictor() {
    connectivityBits = coder.cost();
    return chosenPredictor;
  }
  int32_t coefficient(uint32_t i, int axis, int32_t prediction) {
    return grid[3 * size_t(removed[order[i]].vertex) + size_t(axis)] - prediction;
  }
};

// Picks the predictor with the smallest estimated coefficient cost for a level,
// using the same arithmetic as refineLevel.
int choosePredictor(const std::vector<RemovedVertex>& removed, const std::vector<int32_t>& grid) {
  double best = 0;
  int bestIndex = 0;
  for (int j = 0; j < codec::kPredictorCount; ++j) {
    const int64_t quarters = codec::kPredictorCentroidQuarters[j];
    double cost = 0;
    for (const RemovedVertex& r : removed) {
      const int64_t ring = r.ringSize;
      for (int k = 0; k < 3; ++k) {
        const int64_t pa = grid[3 * size_t(r.p1) + size_t(k)], pb = grid[3 * size_t(r.p2) + size_t(k)];
        const int64_t pred = ((4 - quarters) * (pa + pb) * ring + 2 * quarters * r.ringSum[k] + 4 * ring) / (8 * ring);
        const int64_t d = grid[3 * size_t(r.vertex) + size_t(k)] - pred;
        cost += 2.0 * std::log2(1.0 + double(d < 0 ? -d : d)) + 1.0;
      }
    }
    if (j == 0 || cost < best) {
      best = cost;
      bestIndex = j;
    }
  }
  return bestIndex;
}

// Orders the base triangles breadth-first over shared edges, so that the
// vertices a triangle refers to were introduced recently.
std::vector<uint32_t> breadthFirstOrder(const std::vector<uint32_t>& triangles) {
  codec::MeshState m;
  m.triangles = triangles;
  codec::buildTwins(m);
  const uint32_t F = m.triangleCount();
  std::vector<uint8_t> seen(F, 0);
  std::vector<uint32_t> order;
  order.reserve(F);
  for (uint32_t seed = 0; seed < F; ++seed) {
    if (seen[seed]) continue;
    seen[seed] = 1;
    size_t head = order.size();
    order.push_back(seed);
    while (head < order.size()) {
      const uint32_t f = order[head++];
      for (uint32_t h = 3 * f; h < 3 * f + 3; ++h) {
        const int32_t t = m.twins[h];
        if (t < 0) continue;
        const uint32_t g = uint32_t(t) / 3;
        if (!seen[g]) {
          seen[g] = 1;
          order.push_back(g);
        }
      }
    }
  }
  std::vector<uint32_t> out;
  out.reserve(triangles.size());
  for (uint32_t f : order) out.insert(out.end(), &triangles[3 * size_t(f)], &triangles[3 * size_t(f)] + 3);
  return out;
}

}  // namespace

Result<EncodedStream> encodeMesh(const float* positions, uint32_t vertexCount, const uint32_t* indices, uint32_t triangleCount,
                                 const EncodeOptions& options) {
  if (options.quantBits < codec::kMinQuantBits || options.quantBits > codec::kMaxQuantBits)
    return Status(StatusCode::InvalidArgument, "quantization bits must be in 4..20, got " + std::to_string(options.quantBits));
  if (options.maxLevels < 1 || options.maxLevels > codec::kMaxLevels)
    return Status(StatusCode::InvalidArgument, "levels must be in 1..64");
  if (vertexCount == 0) return Status(StatusCode::InvalidArgument, "the mesh has no vertices");
  for (size_t i = 0; i < 3 * size_t(vertexCount); ++i)
    if (!std::isfinite(positions[i]))
      return Status(StatusCode::InvalidArgument, "vertex " + std::to_string(i / 3) + " has a coordinate that is not finite");

  EncodedStream out;
  out.grid = computeQuantGrid(positions, vertexCount, options.quantBits);
  const std::vector<int32_t> grid = quantizePositions(positions, vertexCount, out.grid);

  // Triangles that repeat a vertex carry no surface; they are dropped and counted.
  std::vector<uint32_t> triangles;
  triangles.reserve(3 * size_t(triangleCount));
  for (uint32_t f = 0; f < triangleCount; ++f) {
    const uint32_t* t = indices + 3 * size_t(f);
    for (int k = 0; k < 3; ++k)
      if (t[k] >= vertexCount)
        return Status(StatusCode::InvalidArgument, "triangle " + std::to_string(f) + " uses vertex " + std::to_string(t[k]) +
                                                       ", but only " + std::to_string(vertexCount) + " vertices exist");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++out.droppedDegenerateTriangles;
      continue;
    }
    triangles.insert(triangles.end(), t, t + 3);
  }

  // Analysis, fine to coarse.
  SimplifierOptions simplifier;
  simplifier.wgc = options.wgc;
  std::vector<std::vector<RemovedVertex>> passes;
  uint32_t remaining = vertexCount;
  while (passes.size() + 1 < options.maxLevels && (options.baseVertices == 0 || remaining > options.baseVertices)) {
    std::vector<uint32_t> coarse = triangles;
    std::vector<RemovedVertex> removed = simplifyOnce(grid, coarse, simplifier);
    if (removed.size() < kMinRemovedPerLevel) break;
    remaining -= static_cast<uint32_t>(removed.size());
    triangles.swap(coarse);
    passes.push_back(std::move(removed));
  }

  // Base mesh: decoder numbering by first use, then the isolated vertices.
  std::vector<uint8_t> removedFlag(vertexCount, 0);
  for (const auto& pass : passes)
    for (const RemovedVertex& r : pass) removedFlag[r.vertex] = 1;
  std::vector<uint32_t> baseTriangles = breadthFirstOrder(triangles);
  std::vector<int64_t> sourceToDecoded(vertexCount, -1);
  out.decodedToSource.reserve(vertexCount);
  for (uint32_t& v : baseTriangles) {
    if (sourceToDecoded[v] < 0) {
      sourceToDecoded[v] = int64_t(out.decodedToSource.size());
      out.decodedToSource.push_back(v);
    }
    v = static_cast<uint32_t>(sourceToDecoded[v]);
  }
  for (uint32_t v = 0; v < vertexCount; ++v)
    if (!removedFlag[v] && sourceToDecoded[v] < 0) out.decodedToSource.push_back(v);

  codec::StreamHeader header;
  header.grid = out.grid;
  header.levels.resize(passes.size() + 1);
  header.levels[0].vertexCount = static_cast<uint32_t>(out.decodedToSource.size());
  header.levels[0].triangleCount = static_cast<uint32_t>(baseTriangles.size() / 3);

  codec::MeshState mesh;
  std::vector<std::vector<uint8_t>> payloads;
  {
    codec::RangeEncoder coder;
    BaseOracle oracle{baseTriangles, grid, out.decodedToSource};
    codec::BaseMeshModels models;
    PWMESH_RETURN_IF_ERROR(codeBaseMesh(coder, oracle, models, mesh, header.levels[0], out.grid));
    EncodedLevel level;
    level.vertices = mesh.vertexCount();
    level.triangles = mesh.triangleCount();
    level.geometryBits = coder.cost();  // the base's split is not tracked; reported as geometry
    payloads.push_back(coder.finish());
    out.levels.push_back(level);
  }

  codec::RefinementModels models;
  codec::RefinementScratch scratch;
  for (size_t p = passes.size(); p-- > 0;) {
    const std::vector<RemovedVertex>& removed = passes[p];
    std::unordered_map<uint64_t, uint32_t> byEdge;
    byEdge.reserve(removed.size() * 2);
    for (uint32_t i = 0; i < removed.size(); ++i) byEdge[edgeKey(removed[i].p1, removed[i].p2)] = i;
    codec::RangeEncoder coder;
    LevelOracle oracle{byEdge, removed, out.decodedToSource, grid, coder, 0, 0, {}};
    oracle.chosenPredictor = choosePredictor(removed, grid);
    codec::LevelEntry& entry = header.levels[passes.size() - p];
    entry.vertexCount = mesh.vertexCount() + static_cast<uint32_t>(removed.size());
    uint32_t addedTriangles = 0;
    for (const RemovedVertex& r : removed) addedTriangles += r.sideY ? 2 : 1;
    entry.triangleCount = mesh.triangleCount() + addedTriangles;
    Status status = codec::refineLevel(coder, oracle, models, scratch, mesh, out.grid, entry);
    if (!status) return Status(StatusCode::Internal, "encoder could not replay its own analysis: " + status.message());
    if (oracle.order.size() != removed.size())
      return Status(StatusCode::Internal, "encoder lost vertices between analysis and coding");
    for (uint32_t idx : oracle.order) out.decodedToSource.push_back(removed[idx].vertex);
    EncodedLevel level;
    level.vertices = mesh.vertexCount();
    level.triangles = mesh.triangleCount();
    level.connectivityBits = oracle.connectivityBits;
    level.geometryBits = coder.cost() - oracle.connectivityBits;
    payloads.push_back(coder.finish());
    out.levels.push_back(level);
  }

  header.levels[0].byteLength = static_cast<uint32_t>(header.byteSize() + payloads[0].size());
  for (size_t i = 1; i < payloads.size(); ++i) header.levels[i].byteLength = static_cast<uint32_t>(payloads[i].size());
  out.bytes = codec::writeStreamHeader(header);
  for (size_t i = 0; i < payloads.size(); ++i) {
    out.bytes.insert(out.bytes.end(), payloads[i].begin(), payloads[i].end());
    out.levels[i].bytes = header.levels[i].byteLength;
  }
  return out;
}

}  // namespace pwmesh
