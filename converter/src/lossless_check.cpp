#include "pwmesh/lossless_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace pwmesh {
namespace {

using Point = std::array<int32_t, 3>;
using Triangle = std::array<Point, 3>;

Point pointOf(const GridMesh& m, uint32_t v) {
  return {m.positions[3 * size_t(v)], m.positions[3 * size_t(v) + 1], m.positions[3 * size_t(v) + 2]};
}

// The smallest of the triangle's three rotations: orientation is kept, and
// triangles with repeated grid points compare correctly too.
Triangle canonical(Point a, Point b, Point c) {
  return std::min({Triangle{a, b, c}, Triangle{b, c, a}, Triangle{c, a, b}});
}

std::vector<Triangle> trianglesOf(const GridMesh& m, bool skipRepeated) {
  std::vector<Triangle> out;
  out.reserve(m.triangles.size() / 3);
  for (size_t f = 0; f + 2 < m.triangles.size(); f += 3) {
    const uint32_t a = m.triangles[f], b = m.triangles[f + 1], c = m.triangles[f + 2];
    if (skipRepeated && (a == b || b == c || a == c)) continue;
    out.push_back(canonical(pointOf(m, a), pointOf(m, b), pointOf(m, c)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string describe(const Point& p) {
  return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")";
}

}  // namespace

Status checkSameOnGrid(const GridMesh& source, const GridMesh& decoded) {
  const size_t vs = source.positions.size() / 3, vd = decoded.positions.size() / 3;
  if (vs != vd)
    return Status(StatusCode::Corrupt, "decoded mesh has " + std::to_string(vd) + " vertices, the source has " + std::to_string(vs));
  for (uint32_t v : decoded.triangles)
    if (v >= vd) return Status(StatusCode::Corrupt, "decoded triangle uses vertex " + std::to_string(v) + " out of range");
  std::vector<Point> ps, pd;
  for (uint32_t v = 0; v < vs; ++v) ps.push_back(pointOf(source, v));
  for (uint32_t v = 0; v < vd; ++v) pd.push_back(pointOf(decoded, v));
  std::sort(ps.begin(), ps.end());
  std::sort(pd.begin(), pd.end());
  for (size_t i = 0; i < ps.size(); ++i)
    if (ps[i] != pd[i]) return Status(StatusCode::Corrupt, "grid point " + describe(ps[i]) + " of the source is not decoded as such");
  const std::vector<Triangle> ts = trianglesOf(source, true), td = trianglesOf(decoded, false);
  if (ts.size() != td.size())
    return Status(StatusCode::Corrupt, "decoded mesh has " + std::to_string(td.size()) + " triangles, the source has " +
                                           std::to_string(ts.size()) + " (degenerate ones not counted)");
  for (size_t i = 0; i < ts.size(); ++i)
    if (ts[i] != td[i])
      return Status(StatusCode::Corrupt, "source triangle " + describe(ts[i][0]) + " " + describe(ts[i][1]) + " " +
                                             describe(ts[i][2]) + " is missing or flipped in the decoded mesh");
  return Status::ok();
}

}  // namespace pwmesh

namespace pwmesh {
namespace {

using Corner = std::vector<int32_t>;
using CornerTriangle = std::array<Corner, 3>;

Corner cornerOf(const WedgeGridMesh& m, uint32_t w) {
  Corner c(3 + size_t(m.stride));
  const uint32_t v = m.wedgeVertex[w];
  for (int k = 0; k < 3; ++k) c[size_t(k)] = m.positions[3 * size_t(v) + size_t(k)];
  for (int k = 0; k < m.stride; ++k) c[3 + size_t(k)] = m.wedgeValues[size_t(w) * size_t(m.stride) + size_t(k)];
  return c;
}

std::vector<CornerTriangle> cornerTriangles(const WedgeGridMesh& m, bool skipDegenerate) {
  std::vector<CornerTriangle> out;
  for (size_t f = 0; f + 2 < m.triangles.size(); f += 3) {
    const uint32_t a = m.triangles[f], b = m.triangles[f + 1], c = m.triangles[f + 2];
    const uint32_t va = m.wedgeVertex[a], vb = m.wedgeVertex[b], vc = m.wedgeVertex[c];
    if (skipDegenerate && (va == vb || vb == vc || va == vc)) continue;
    Corner x = cornerOf(m, a), y = cornerOf(m, b), z = cornerOf(m, c);
    out.push_back(std::min({CornerTriangle{x, y, z}, CornerTriangle{y, z, x}, CornerTriangle{z, x, y}}));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Status checkSameWithAttributes(const WedgeGridMesh& source, const WedgeGridMesh& decoded) {
  if (source.stride != decoded.stride) return Status(StatusCode::Corrupt, "the attribute layouts differ");
  for (uint32_t w : decoded.triangles)
    if (w >= decoded.wedgeVertex.size()) return Status(StatusCode::Corrupt, "decoded triangle uses wedge out of range");
  for (uint32_t v : decoded.wedgeVertex)
    if (3 * size_t(v) + 2 >= decoded.positions.size()) return Status(StatusCode::Corrupt, "decoded wedge names a vertex out of range");
  const auto a = cornerTriangles(source, true), b = cornerTriangles(decoded, false);
  if (a.size() != b.size())
    return Status(StatusCode::Corrupt, "decoded mesh has " + std::to_string(b.size()) + " triangles, the source has " + std::to_string(a.size()));
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return Status(StatusCode::Corrupt, "a source triangle's corners (position and attributes) are not decoded as such");
  return Status::ok();
}

}  // namespace pwmesh

namespace pwmesh {

Status checkWithinPrecision(const GridMesh& source, const GridMesh& decoded, const std::vector<uint8_t>& shifts, double& maxErrorGrid) {
  maxErrorGrid = 0;
  const size_t vs = source.positions.size() / 3, vd = decoded.positions.size() / 3;
  if (vs != vd || shifts.size() != vd)
    return Status(StatusCode::Corrupt, "decoded mesh has " + std::to_string(vd) + " vertices, the source has " + std::to_string(vs));
  // Source vertices by coarse cell, for every shift in use.
  std::map<std::pair<int, std::array<int32_t, 3>>, std::vector<uint32_t>> cells;
  std::vector<uint8_t> used(33, 0);
  for (uint8_t s : shifts) used[s] = 1;
  for (int s = 0; s < 33; ++s) {
    if (!used[size_t(s)]) continue;
    for (uint32_t v = 0; v < vs; ++v) {
      const Point p = pointOf(source, v);
      cells[{s, {p[0] >> s, p[1] >> s, p[2] >> s}}].push_back(v);
    }
  }
  std::vector<uint32_t> toSource(vd);
  std::vector<uint8_t> taken(vs, 0);
  // Finest precision first: a coarse cell may also hold the sources of finer
  // vertices (when neighbours are searched level by level), and those are
  // matched, and taken, before it. What is left in the cell is its own: a
  // vertex whose cell held another vertex of its level or coarser would have
  // been kept at a finer precision.
  std::vector<uint32_t> byPrecision(vd);
  std::iota(byPrecision.begin(), byPrecision.end(), 0u);
  std::stable_sort(byPrecision.begin(), byPrecision.end(), [&](uint32_t a, uint32_t b) { return shifts[a] < shifts[b]; });
  for (uint32_t v : byPrecision) {
    const int s = shifts[v];
    const Point d = pointOf(decoded, v);
    auto it = cells.find({s, {d[0] >> s, d[1] >> s, d[2] >> s}});
    if (it == cells.end()) return Status(StatusCode::Corrupt, "decoded vertex " + describe(d) + " has no source vertex in its cell");
    uint32_t match = UINT32_MAX;
    for (uint32_t c : it->second)
      if (!taken[c]) {
        match = c;
        break;
      }
    if (match == UINT32_MAX) return Status(StatusCode::Corrupt, "two decoded vertices claim the same source vertex");
    taken[match] = 1;
    toSource[v] = match;
    const Point p = pointOf(source, match);
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(double(p[size_t(k)]) - d[size_t(k)]);
      if (s > 0 && e > double(1 << (s - 1))) return Status(StatusCode::Corrupt, "decoded vertex lies outside its precision bound");
      maxErrorGrid = std::max(maxErrorGrid, e);
    }
  }
  GridMesh mapped;
  mapped.positions = source.positions;
  for (uint32_t t : decoded.triangles) {
    if (t >= vd) return Status(StatusCode::Corrupt, "decoded triangle uses a vertex out of range");
    mapped.triangles.push_back(toSource[t]);
  }
  return checkSameOnGrid(source, mapped);
}

}  // namespace pwmesh
