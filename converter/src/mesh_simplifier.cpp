#include "mesh_simplifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <utility>

#include "carried_vertices.h"
#include "edge_key.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/point_triangle_distance.h"
#include "vertex_fans.h"

namespace pwmesh {

double coarseErrorWeight(size_t live, size_t vertices, double coarsest) {
  if (vertices == 0) return 1.0;
  if (double(live) <= kCoarsestPassShare * double(vertices)) return coarsest;
  return double(live) <= HoleErrorBudget::kLowErrorPassShare * double(vertices) ? kCoarseErrorWeight : 1.0;
}

double roughnessCap(std::vector<double> roughness) {
  if (roughness.empty()) return kRoughnessFloor;
  const auto middle = roughness.begin() + std::ptrdiff_t(roughness.size() / 2);
  std::nth_element(roughness.begin(), middle, roughness.end());
  return std::max(kRoughnessFloor, kRoughnessMedians * *middle);
}

namespace {

// Fewer candidates than this (a coarse mesh of a few dozen vertices) say too
// little about their median: every one of them may go.
constexpr size_t kMinCandidatesForCap = 20;

struct Vec3 {
  double x, y, z;
};
Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

class Simplifier {
 public:
  Simplifier(const std::vector<int32_t>& positions, std::vector<uint32_t>& triangles, std::vector<uint32_t>& wedges,
             const SimplifierOptions& options)
      : pos_(positions), tris_(triangles), wedges_(wedges), hasWedges_(!wedges.empty()), options_(options),
        vertexCount_(static_cast<uint32_t>(positions.size() / 3)), fans_(triangles, wedges, vertexCount_),
        errorWeight_(options.midpoints ? 1.0 : coarseErrorWeight(options.liveVertices, options.meshVertices, options.coarsestErrorWeight)) {}

  std::vector<RemovedVertex> run();

 private:
  // Forgets every removal the greedy chose: no vertex locked or removed, no
  // triangle dead, no new triangle or edge.
  void resetGreedy() {
    state_.assign(vertexCount_, 0);
    deadFace_.assign(tris_.size() / 3, 0);
    newTriangles_.clear();
    newWedges_.clear();
    newEdges_.clear();
    removed_.clear();
  }

  Vec3 point(uint32_t v) const { return {double(pos_[3 * v]), double(pos_[3 * v + 1]), double(pos_[3 * v + 2])}; }
  bool ringOf(uint32_t v, Ring& ring) const { return fans_.ringOf(v, ring); }
  // In the fine mesh (some triangle round one end holds the other: the fans
  // answer that without a sorted list of every edge per pass) or made by this pass.
  bool edgeExists(uint64_t key) const {
    const uint32_t a = static_cast<uint32_t>(key >> 32), b = static_cast<uint32_t>(key);
    const std::vector<uint32_t>& faces = fans_.faces();
    for (uint32_t j = fans_.first(a); j < fans_.first(a + 1); ++j) {
      const uint32_t* t = &tris_[3 * size_t(faces[j])];
      if (t[0] == b || t[1] == b || t[2] == b) return true;
    }
    return newEdges_.count(key) != 0;
  }
  void markSharpVertices();
  bool passesWgc(uint32_t v, uint32_t p1, uint32_t p2) const;
  // Candidate splits of a ring, best first: (rotation i, split offset s).
  // A ring of k vertices has at most k (k - 3) / 2 chords.
  struct Option {
    double score;
    int i, s;
    double error = 0;  // holeError's part of the score, before errorWeight_ (options() fills it)
    bool weighed = false;  // whether error is exact (else 0, or a lower bound where holeError stopped)
    static bool before(const Option& a, const Option& b) {
      return a.score != b.score ? a.score < b.score : (a.i != b.i ? a.i < b.i : a.s < b.s);
    }
    // Raises the error to e, and the score with it. A fold's infinite error
    // keeps the score infinite: inf - inf would make it NaN, which orders
    // nowhere (the options and the greedy's candidates were sorted with it).
    void raiseError(double e, double weight) {
      score = e == std::numeric_limits<double>::infinity() ? e : score + weight * (e - error);
      error = e;
    }
    // Swaps the first of out[from, n) by `before` into out[from]. Cheaper than
    // sorting them, whose comparisons mispredict: sorting the options was 7%
    // of cow's encode time.
    static void bringFirst(Option* out, int from, int n) {
      int first = from;
      for (int j = from + 1; j < n; ++j)
        if (before(out[j], out[first])) first = j;
      std::swap(out[from], out[first]);
    }
  };
  // The options, the best first and the rest in no order: splitOptions'
  // midpoint distances plus the surface error of each (holeError) times
  // errorWeight_, both in grid units.
  // The vertices v stands for are weighed only when the best option's own
  // error is within carriedWithin (a candidate over the budget waits anyway;
  // run() weighs them if the budget grows past that error).
  int options(uint32_t v, const Ring& ring, Option* out,
              double carriedWithin = std::numeric_limits<double>::infinity()) const;
  // Every way of taking v out, scored by its midpoint distance alone, in no order.
  int splitOptions(uint32_t v, const Ring& ring, Option* out) const;
  // The one option along v's coarse edge in options_.midpoints, if v has one
  // and it is an option.
  int alongCoarseEdge(uint32_t v, const Ring& ring, Option* out) const;
  // The two polygons an option cuts the hole into: side X runs p1 .. p2 and
  // side Y p2 .. p1 (none for a boundary vertex); with wedges, each polygon
  // vertex's wedge on that side.
  struct Sides {
    uint32_t x[kMaxRing + 1], y[kMaxRing + 1];
    uint32_t wedgeX[kMaxRing + 1], wedgeY[kMaxRing + 1];
    int nx = 0, ny = 0;
  };
  void sidesOf(const Ring& ring, const Option& option, Sides& out) const;
  // v's fine triangles, as holeError needs them for every option of v: each
  // one's plane and centroid, and their normals' sum (each as long as twice
  // its triangle's area).
  struct Star {
    struct Plane {
      const uint32_t* corners;
      Vec3 unit;  // zero for a triangle of no area: its plane bounds nothing
      double offset;
      Vec3 centroid;
    };
    Vec3 normal{0, 0, 0};
    Plane planes[kMaxRing];
    int planeCount = 0;
  };
  void starOf(uint32_t v, Star& out) const;
  // The squared distance from q to the star's triangles, exactly, unless it
  // is at most `enough`: then any value up to `enough` (the search stops).
  double squaredDistanceToStar(const Vec3d& q, const Star& star, double enough) const;
  // The hole's new triangles under `option` into holeTriangles_.
  void fillHole(const Ring& ring, const Option& option) const;
  Vec3d exact(uint32_t u) const { return {double(pos_[3 * u]), double(pos_[3 * u + 1]), double(pos_[3 * u + 2])}; }
  // q's squared distance to the triangle of the three corners at t.
  double squaredDistanceTo(const Vec3d& q, const uint32_t* t) const {
    return closestPointOnTriangle(q, exact(t[0]), exact(t[1]), exact(t[2])).squaredDistance;
  }
  // How far the hole's new triangles under `option` lie from the surface they
  // replace, both ways: v's distance to them, and the largest distance from a
  // new triangle's centroid to v's old triangles (a new triangle can leave the
  // old surface where v is close to another). Infinite when one of them turns
  // its back on v's star (its normal) or has no area, since a fold puts the
  // coarse surface on the wrong side of itself, whatever the distance says.
  // Such an option sorts last, and a vertex whose best option folds waits like
  // one over the budget; it is still taken out, folding, in a pass with an
  // unlimited budget or with too few candidates for the cap (skipping it there
  // too cost cow's Q12 BD-rate 7 points).
  // Past `enough` it may stop early, with any value above `enough`.
  double holeError(uint32_t v, const Ring& ring, const Option& option, const Star& star,
                   double enough = std::numeric_limits<double>::infinity()) const;
  // option.error, or more: kCarriedWeight times the most that the hole's new
  // triangles move a vertex v stands for away from the surface (beyond its
  // distance to v's star, carriedOld_).
  double carriedError(uint32_t v, const Ring& ring, const Option& option, const Star& star) const;
  // The mean distance from v to its ring's vertices (1 when they all coincide with v).
  double meanSpoke(uint32_t v, const Ring& ring) const;
  bool tryRemove(uint32_t v, const Ring& ring, const Option& option);

  const std::vector<int32_t>& pos_;
  std::vector<uint32_t>& tris_;
  std::vector<uint32_t>& wedges_;
  bool hasWedges_;
  SimplifierOptions options_;
  std::vector<uint32_t> newWedges_;
  uint32_t vertexCount_;
  VertexFans fans_;  // of the fine mesh: built before the pass, which changes tris_ only at its end
  double errorWeight_;  // coarseErrorWeight: more than 1 in a coarse general pass
  std::unordered_set<uint64_t> newEdges_;       // edges created by this pass
  std::vector<uint8_t> state_;                  // 0 free, 1 locked (neighbour of a removed one), 2 removed
  std::vector<uint8_t> sharp_;
  std::vector<uint8_t> deadFace_;
  std::vector<uint32_t> newTriangles_;
  std::vector<RemovedVertex> removed_;
  // fillHole's: the hole's k - 2 new triangles (3 corners each) for a ring of k.
  mutable uint32_t holeTriangles_[3 * kMaxRing];
  mutable int holeCount_ = 0;
  mutable std::vector<double> carriedOld_;       // carriedError's: each carried vertex's distance to the star (-1: not yet)
};

void Simplifier::markSharpVertices() {
  sharp_.assign(vertexCount_, 0);
  const size_t F = tris_.size() / 3;
  std::vector<Vec3> normals(F);
  for (size_t f = 0; f < F; ++f) {
    const Vec3 a = point(tris_[3 * f]), b = point(tris_[3 * f + 1]), c = point(tris_[3 * f + 2]);
    Vec3 n = cross(sub(b, a), sub(c, a));
    const double len = std::sqrt(dot(n, n));
    normals[f] = len > 0 ? Vec3{n.x / len, n.y / len, n.z / len} : Vec3{0, 0, 0};
  }
  struct HalfEdge {
    uint64_t key;
    uint32_t face;
  };
  std::vector<HalfEdge> hes;
  hes.reserve(3 * F);
  for (size_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) hes.push_back({edgeKey(tris_[3 * f + k], tris_[3 * f + (k + 1) % 3]), uint32_t(f)});
  std::sort(hes.begin(), hes.end(), [](const HalfEdge& a, const HalfEdge& b) { return a.key != b.key ? a.key < b.key : a.face < b.face; });
  for (size_t i = 0; i < hes.size();) {
    size_t j = i + 1;
    while (j < hes.size() && hes[j].key == hes[i].key) ++j;
    bool isSharp = j - i != 2;
    if (!isSharp) {
      const Vec3 c = cross(normals[hes[i].face], normals[hes[i + 1].face]);
      isSharp = std::sqrt(dot(c, c)) > options_.sharpThreshold;
    }
    if (isSharp) {
      sharp_[uint32_t(hes[i].key >> 32)] = 1;
      sharp_[uint32_t(hes[i].key & 0xFFFFFFFFu)] = 1;
    }
    i = j;
  }
}

bool Simplifier::passesWgc(uint32_t v, uint32_t p1, uint32_t p2) const {
  if (!options_.wgc || !sharp_[v]) return true;
  const Vec3 a = point(p1), b = point(p2), c = point(v);
  const Vec3 mid{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
  const Vec3 w = sub(c, mid), e = sub(a, b);
  const double e2 = dot(e, e);
  if (e2 <= 0) return false;
  const Vec3 x = cross(w, e);
  return std::sqrt(dot(x, x)) / e2 < options_.wgcThreshold;
}

int Simplifier::options(uint32_t v, const Ring& ring, Option* out, double carriedWithin) const {
  const int n = splitOptions(v, ring, out);
  if (n > 0) {
    // The error only adds, so an option whose midpoint score alone is no
    // better than the best total so far cannot come first: its error is not
    // needed (it keeps its midpoint score, and so stays behind the best).
    double best = std::numeric_limits<double>::infinity();
    Star star;
    starOf(v, star);
    for (int j = 0; j < n; ++j) {
      // Best midpoint score first: once one is no better than the best total,
      // neither is any after it.
      Option::bringFirst(out, j, n);
      if (out[j].score >= best) break;
      // An error past `enough` cannot come first: holeError may stop there,
      // and the option stays unweighed (its score a lower bound).
      const double enough = (best - out[j].score) / errorWeight_;
      out[j].raiseError(holeError(v, ring, out[j], star, enough), errorWeight_);
      out[j].weighed = out[j].error <= enough;
      best = std::min(best, out[j].score);
    }
    Option::bringFirst(out, 0, n);
    // The vertices v stands for can only raise an option's error, so taken
    // best first, once an option's score so far is past the best total, no
    // later one can come first either.
    if (options_.carried && !options_.carried->of(v).empty() && out[0].error <= carriedWithin) {
      carriedOld_.clear();
      best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (j > 0) Option::bringFirst(out, j, n);
        if (out[j].score > best) break;
        if (!out[j].weighed) {
          out[j].raiseError(holeError(v, ring, out[j], star), errorWeight_);  // from 0, or where holeError stopped
          out[j].weighed = true;
        }
        out[j].raiseError(carriedError(v, ring, out[j], star), errorWeight_);
        best = std::min(best, out[j].score);
      }
      Option::bringFirst(out, 0, n);
    }
  }
  return n;
}

// How far v lies from the zig-zag strips that fill its hole under `option`.
void Simplifier::sidesOf(const Ring& ring, const Option& option, Sides& out) const {
  const int k = ring.size;
  out.nx = out.ny = 0;
  // Ring position t on a side whose fan triangles run from `begin` to `end - 1`.
  auto wedgeAt = [&](int t, int end) { return t == end ? ring.to[(end + k - 1) % k] : ring.from[t % k]; };
  if (ring.boundary) {
    for (int t = 0; t < k; ++t) {
      if (hasWedges_) out.wedgeX[out.nx] = t == k - 1 ? ring.to[k - 2] : ring.from[t];
      out.x[out.nx++] = ring.v[t];
    }
    return;
  }
  for (int t = 0; t <= option.s; ++t) {
    if (hasWedges_) out.wedgeX[out.nx] = wedgeAt(option.i + t, option.i + option.s);
    out.x[out.nx++] = ring.v[(option.i + t) % k];
  }
  for (int t = option.s; t <= k; ++t) {
    if (hasWedges_) out.wedgeY[out.ny] = wedgeAt(option.i + t, option.i + k);
    out.y[out.ny++] = ring.v[(option.i + t) % k];
  }
}

void Simplifier::starOf(uint32_t v, Star& out) const {
  out.normal = {0, 0, 0};
  out.planeCount = 0;
  for (uint32_t j = fans_.first(v); j < fans_.first(v + 1) && out.planeCount < kMaxRing; ++j) {
    const uint32_t* f = &tris_[3 * size_t(fans_.faces()[j])];
    const Vec3 a = point(f[0]), b = point(f[1]), c = point(f[2]);
    const Vec3 n = cross(sub(b, a), sub(c, a));
    out.normal = {out.normal.x + n.x, out.normal.y + n.y, out.normal.z + n.z};
    const double length = std::sqrt(dot(n, n));
    const Vec3 unit = length > 0 ? Vec3{n.x / length, n.y / length, n.z / length} : Vec3{0, 0, 0};
    out.planes[out.planeCount++] = {f, unit, dot(unit, a), {(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, (a.z + b.z + c.z) / 3}};
  }
}

double Simplifier::squaredDistanceToStar(const Vec3d& q, const Star& star, double enough) const {
  // Exact, but quicker than a closest point per triangle: the triangle whose
  // centroid is nearest goes first, and a triangle whose plane is already
  // further than the nearest one found cannot be nearer.
  int first = 0;
  double firstGap = std::numeric_limits<double>::infinity();
  for (int j = 0; j < star.planeCount; ++j) {
    const Vec3 d{star.planes[j].centroid.x - q.x, star.planes[j].centroid.y - q.y, star.planes[j].centroid.z - q.z};
    if (dot(d, d) < firstGap) firstGap = dot(d, d), first = j;
  }
  // A centroid lies on its triangle, so the nearest one bounds the distance.
  if (firstGap <= enough) return firstGap;
  double nearest = star.planeCount ? squaredDistanceTo(q, star.planes[first].corners) : std::numeric_limits<double>::infinity();
  for (int j = 0; j < star.planeCount && nearest > enough; ++j) {
    if (j == first) continue;
    const Star::Plane& p = star.planes[j];
    const double off = p.unit.x * q.x + p.unit.y * q.y + p.unit.z * q.z - p.offset;
    if (off * off > nearest * (1 + 1e-9) + 1e-9) continue;  // a margin for rounding: the bound must not skip a tie
    nearest = std::min(nearest, squaredDistanceTo(q, p.corners));
  }
  return nearest;
}

void Simplifier::fillHole(const Ring& ring, const Option& option) const {
  Sides sides;
  sidesOf(ring, option, sides);
  zigzagTriangulate(sides.x, sides.nx - 2, holeTriangles_);
  holeCount_ = sides.nx - 2;
  if (sides.ny) {
    zigzagTriangulate(sides.y, sides.ny - 2, holeTriangles_ + 3 * holeCount_);
    holeCount_ += sides.ny - 2;
  }
}

double Simplifier::carriedError(uint32_t v, const Ring& ring, const Option& option, const Star& star) const {
  double error = option.error;
  if (error == std::numeric_limits<double>::infinity()) return error;
  fillHole(ring, option);
  // Only how much further from the surface the new triangles put a vertex
  // counts, since one that lies beyond v's star is about as far from its
  // triangles as from the hole's.
  const CarriedList carried = options_.carried->of(v);
  if (carriedOld_.size() != carried.size()) carriedOld_.assign(carried.size(), -1);
  for (size_t i = 0; i < carried.size(); ++i) {
    // A new triangle within error / kCarriedWeight keeps the vertex from
    // raising the error, however near v's star it was; otherwise toNew is
    // its distance to the new triangles, and only then is its distance to
    // the star needed (the costlier half, kept for the other options).
    const Vec3d q = exact(carried[i]);
    const double floor = error / kCarriedWeight;
    double toNew = std::numeric_limits<double>::infinity();
    for (size_t t = 0; t < 3 * size_t(holeCount_) && toNew > floor * floor; t += 3)
      toNew = std::min(toNew, squaredDistanceTo(q, &holeTriangles_[t]));
    if (toNew <= floor * floor) continue;
    if (carriedOld_[i] < 0) carriedOld_[i] = std::sqrt(squaredDistanceToStar(q, star, 0));
    error = std::max(error, kCarriedWeight * (std::sqrt(toNew) - carriedOld_[i]));
  }
  return error;
}

double Simplifier::holeError(uint32_t v, const Ring& ring, const Option& option, const Star& star, double enough) const {
  fillHole(ring, option);
  // Measured against keeping folds (the 30 uniform streams of the shared
  // models and the LOD chain of `pwmesh compare`): 0.46% smaller on average,
  // fandisk 2.0% at Q10, and coarse levels closer to the surface (fandisk's
  // BD-rate against Draco cl10 at Q12 -47.6% -> -59.7%).
  // Each new triangle's squared distance from v's plane: no nearer than
  // that to v, so v tries the nearest plane first and skips those further
  // than the nearest triangle found.
  if (holeCount_ == 0) return 0;  // never, for a ring the options accept: a hole has k - 2 >= 1 triangles
  const Vec3 cv = point(v);
  double planeGap[kMaxRing];
  int nearestPlane = 0;
  for (size_t t = 0, i = 0; t < 3 * size_t(holeCount_); t += 3, ++i) {
    const Vec3 a = point(holeTriangles_[t]);
    const Vec3 n = cross(sub(point(holeTriangles_[t + 1]), a), sub(point(holeTriangles_[t + 2]), a));
    if (dot(n, star.normal) <= 0) return std::numeric_limits<double>::infinity();
    const double off = dot(n, sub(cv, a));
    planeGap[i] = off * off / dot(n, n);
    if (planeGap[i] < planeGap[nearestPlane]) nearestPlane = int(i);
  }
  const double enough2 = enough * enough;
  if (planeGap[nearestPlane] > enough2) return std::sqrt(planeGap[nearestPlane]);  // no nearer than its plane
  const Vec3d c = exact(v);
  double nearest = squaredDistanceTo(c, &holeTriangles_[3 * size_t(nearestPlane)]);
  for (size_t i = 0; i < size_t(holeCount_); ++i)
    if (int(i) != nearestPlane && planeGap[i] <= nearest * (1 + 1e-9) + 1e-9)
      nearest = std::min(nearest, squaredDistanceTo(c, &holeTriangles_[3 * i]));
  // The other way, which v's distance alone missed: measured against it, the
  // 30 uniform streams are 0.13% smaller and the coarse levels closer to the
  // surface (mean Q12 BD-rate against Draco cl10 over fandisk, cow, horse,
  // feline and armadillo -52.1% -> -53.9%; fandisk -59.7% -> -64.1%).
  // A centroid as near as `farthest` cannot raise it.
  double farthest = nearest;
  for (size_t t = 0; t < 3 * size_t(holeCount_) && farthest <= enough2; t += 3) {
    const Vec3d p0 = exact(holeTriangles_[t]), p1 = exact(holeTriangles_[t + 1]), p2 = exact(holeTriangles_[t + 2]);
    const Vec3d centroid{(p0.x + p1.x + p2.x) / 3, (p0.y + p1.y + p2.y) / 3, (p0.z + p1.z + p2.z) / 3};
    const double toOld = squaredDistanceToStar(centroid, star, farthest);
    farthest = std::max(farthest, toOld);
  }
  return std::sqrt(farthest);
}

double Simplifier::meanSpoke(uint32_t v, const Ring& ring) const {
  const Vec3 c = point(v);
  double sum = 0;
  for (int t = 0; t < ring.size; ++t) {
    const Vec3 d = sub(point(ring.v[t]), c);
    sum += std::sqrt(dot(d, d));
  }
  return sum > 0 ? sum / ring.size : 1.0;
}

int Simplifier::splitOptions(uint32_t v, const Ring& ring, Option* out) const {
  const int k = ring.size;
  int n = 0;
  const Vec3 c = point(v);
  // How far v lies from the chord's midpoint, in grid units: its detail
  // coefficients grow with that distance, so a chord whose midpoint is near v
  // costs fewer bits. (The distance over the chord's length, which this
  // replaced, favoured long chords far from v: the streams of the shared
  // models were 1.7% larger on average, 1.9% at Q10.)
  auto score = [&](uint32_t p1, uint32_t p2) {
    const Vec3 a = point(p1), b = point(p2);
    const Vec3 w = sub(c, Vec3{(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2});
    const Vec3 e = sub(a, b);
    return dot(e, e) > 0 ? std::sqrt(dot(w, w)) : 1e30;
  };
  // Seams: the ring vertices t where the wedges change from fan triangle t-1 to t.
  int seams[kMaxRing];
  int seamCount = 0;
  if (hasWedges_) {
    const int first = ring.boundary ? 1 : 0, last = ring.boundary ? k - 2 : k - 1;
    for (int t = first; t <= last; ++t) {
      const int prev = (t + k - 1) % k;
      if (ring.centre[prev] != ring.centre[t] || ring.to[prev] != ring.from[t]) seams[seamCount++] = t;
    }
  }
  if (ring.boundary) {
    if (seamCount > 0 || k < 3 || k - 2 > codec::kMaxSideVertices) return 0;
    if (!passesWgc(v, ring.v[0], ring.v[k - 1])) return 0;
    out[n++] = {score(ring.v[0], ring.v[k - 1]), 0, k - 1};
    return n;
  }
  if (k < 4) return 0;
  if (seamCount == 2) {
    // One seam through the vertex: it must become the split edge, and the
    // decoder must see it there (the wedges at p1 or p2 differ across it).
    const int i = seams[0], j = seams[1], s = j - i;
    const bool visible = ring.to[(i + k - 1) % k] != ring.from[i] || ring.to[(j + k - 1) % k] != ring.from[j];
    if (!visible || s - 1 < 1 || k - s - 1 < 1 || s - 1 > codec::kMaxSideVertices || k - s - 1 > codec::kMaxSideVertices) return 0;
    out[n++] = {score(ring.v[i], ring.v[j]), i, s};
    return n;
  }
  if (seamCount != 0) return 0;
  // Any chord of the ring: ring vertices i < j that are not neighbours, with
  // s = j - i - 1 of them on one side and k - s - 1 on the other. Unequal sides
  // cost no more bits (the decoder reads each side's size) and let the split
  // edge follow a crease whatever the vertex's valence: coarse levels of
  // fandisk lose a fifth of their error at the same size.
  for (int i = 0; i + 2 < k; ++i)
    for (int j = i + 2; j < k; ++j) {
      if (i == 0 && j == k - 1) continue;  // neighbours around the ring
      const int s = j - i;
      if (s - 1 > codec::kMaxSideVertices || k - s - 1 > codec::kMaxSideVertices) continue;
      const uint32_t p1 = ring.v[i], p2 = ring.v[j];
      if (!passesWgc(v, p1, p2)) continue;
      out[n++] = {score(p1, p2), i, s};
    }
  return n;
}

int Simplifier::alongCoarseEdge(uint32_t v, const Ring& ring, Option* out) const {
  const CoarseEdge edge = (*options_.midpoints)[v];
  if (!edge.exists() || ring.boundary) return 0;
  const int n = splitOptions(v, ring, out);
  for (int j = 0; j < n; ++j) {
    const uint32_t p1 = ring.v[out[j].i], p2 = ring.v[(out[j].i + out[j].s) % ring.size];
    if ((p1 == edge.a && p2 == edge.b) || (p1 == edge.b && p2 == edge.a)) {
      out[0] = out[j];
      return 1;
    }
  }
  return 0;
}

bool Simplifier::tryRemove(uint32_t v, const Ring& ring, const Option& option) {
  const int k = ring.size;
  Sides sides;
  sidesOf(ring, option, sides);
  const uint32_t *sideX = sides.x, *sideY = sides.y, *wedgeX = sides.wedgeX, *wedgeY = sides.wedgeY;
  const int nx = sides.nx, ny = sides.ny;
  const size_t before = newTriangles_.size();
  const size_t wedgesBefore = newWedges_.size();
  zigzagTriangulate(sideX, hasWedges_ ? wedgeX : nullptr, nx - 2, newTriangles_, hasWedges_ ? &newWedges_ : nullptr);
  if (ny) zigzagTriangulate(sideY, hasWedges_ ? wedgeY : nullptr, ny - 2, newTriangles_, hasWedges_ ? &newWedges_ : nullptr);
  // Every new edge (the split edge and the strip diagonals) must not exist yet.
  uint64_t created[2 * kMaxRing];
  int nc = 0;
  auto collect = [&](const uint32_t* P, int size) {
    // New edges of a zig-zag strip join polygon vertices that are not consecutive.
    for (size_t t = before; t < newTriangles_.size(); t += 3)
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = newTriangles_[t + size_t(e)], b = newTriangles_[t + size_t((e + 1) % 3)];
        int ia = -1, ib = -1;
        for (int q = 0; q < size; ++q) {
          if (P[q] == a) ia = q;
          if (P[q] == b) ib = q;
        }
        if (ia < 0 || ib < 0) continue;  // belongs to the other side's strip
        if (std::abs(ia - ib) >= 2) {
          const uint64_t key = edgeKey(a, b);
          if (std::find(created, created + nc, key) == created + nc) created[nc++] = key;
        }
      }
  };
  collect(sideX, nx);
  if (ny) collect(sideY, ny);
  for (int q = 0; q < nc; ++q) {
    if (edgeExists(created[q])) {
      newTriangles_.resize(before);
      newWedges_.resize(wedgesBefore);
      return false;
    }
  }
  for (int q = 0; q < nc; ++q) newEdges_.insert(created[q]);
  state_[v] = 2;
  for (int t = 0; t < k; ++t)
    if (state_[ring.v[t]] == 0) state_[ring.v[t]] = 1;
  for (uint32_t j = fans_.first(v); j < fans_.first(v + 1); ++j) deadFace_[fans_.faces()[j]] = 1;
  RemovedVertex r;
  r.vertex = v;
  r.p1 = sideX[0];
  r.p2 = sideX[nx - 1];
  r.sideX = static_cast<uint8_t>(nx - 2);
  r.sideY = static_cast<uint8_t>(ny ? ny - 2 : 0);
  r.holeError = option.error;
  if (hasWedges_) {
    r.wedgeX = ring.centre[ring.boundary ? 0 : option.i];
    r.wedgeY = ring.boundary ? r.wedgeX : ring.centre[(option.i + option.s) % k];
  }
  removed_.push_back(r);
  return true;
}

std::vector<RemovedVertex> Simplifier::run() {
  const size_t F = tris_.size() / 3;
  if (options_.wgc) markSharpVertices();
  resetGreedy();

  // The candidates: every vertex that has a way out, scored by how far its
  // removal moves the surface.
  // Kept small (16 bytes): the sort moves them about. Each vertex's first
  // option (its ring cannot change while it is free) waits in bestOption
  // instead.
  struct Candidate {
    double score;
    uint32_t v;
    // The greedy's key: the candidates around it, plus kHighErrorNeighbours
    // when its best removal is over options_.lowErrorLimit.
    int32_t neighbours;
  };
  std::vector<Candidate> candidates;
  std::vector<uint8_t> isCandidate(vertexCount_, 0);
  std::vector<Option> bestOption(vertexCount_);
  std::vector<double> roughness;  // parallel to candidates: that of each one's best option (roughnessCap)
  // Each candidate's ring vertices, kept from its one walk (VertexFans::ringOf
  // was a sixth of the encode time when every count asked for it again); the
  // fine mesh does not change during the pass, so neither do they.
  std::vector<uint32_t> ringBegin(vertexCount_ + 1, 0), ringVertices;
  Ring ring;
  Option opts[kMaxRing * (kMaxRing - 3) / 2 + 1];
  // Candidates over the starting limit have not weighed the vertices they
  // stand for: a grown limit weighs them before the greedy runs again.
  const double startLimit = options_.midpoints ? std::numeric_limits<double>::infinity()
                                               : (options_.budget ? options_.budget->limit() : options_.maxHoleError);
  std::vector<uint8_t> unweighedCarried(vertexCount_, 0);
  for (uint32_t v = 0; v < vertexCount_; ++v) {
    ringBegin[v] = static_cast<uint32_t>(ringVertices.size());
    if (fans_.isolated(v) || !ringOf(v, ring)) continue;
    const int n = options_.midpoints ? alongCoarseEdge(v, ring, opts) : options(v, ring, opts, startLimit);
    if (n == 0) continue;
    unweighedCarried[v] = options_.carried && !options_.midpoints && opts[0].error > startLimit && !options_.carried->of(v).empty();
    candidates.push_back({opts[0].score, v, 0});
    bestOption[v] = opts[0];
    if (!options_.midpoints) roughness.push_back(opts[0].error / meanSpoke(v, ring));
    isCandidate[v] = 1;
    ringVertices.insert(ringVertices.end(), ring.v, ring.v + ring.size);
  }
  ringBegin[vertexCount_] = static_cast<uint32_t>(ringVertices.size());
  for (Candidate& c : candidates)
    for (uint32_t j = ringBegin[c.v]; j < ringBegin[c.v + 1]; ++j) c.neighbours += isCandidate[ringVertices[j]];
  // A vertex whose removal would leave the surface far from it, for the size
  // of its ring (roughnessCap) or at all (maxHoleError), waits for a later
  // pass. Undoing a subdivision has no hole errors to weigh.
  const bool capped = !options_.midpoints && candidates.size() > kMinCandidatesForCap;
  const double cap = capped ? roughnessCap(roughness) : 0.0;
  HoleErrorBudget* budget = options_.midpoints ? nullptr : options_.budget;

  // Greedy independent set, fewest candidate neighbours first (then the
  // smallest score): removing a vertex locks its ring, so taking the least
  // connected ones leaves the most for the rest. Against ordering by score
  // alone this removes about 27% of the vertices per pass instead of 24%,
  // which means fewer levels, fewer split bits and a faster decoder.
  // The counts are those before the pass, on purpose. Keeping them current as
  // rings lock (the exact fewest-neighbours-first greedy) removes more,
  // 29.8% of horse's vertices in its first pass against 27.2%, but gave a
  // 5.7% larger stream (with f65ab8f's chord score: connectivity 4.59 bpv against 4.28, geometry 13.76
  // against 13.07): within a count the score order keeps the vertices that
  // their ring predicts well, and an exact greedy overrides it.
  // Undoing a subdivision, the coarse edges already fix which vertices can go
  // together, and the smallest score first saves 1 to 2% more (mannequin).
  const bool scoreFirst = options_.midpoints != nullptr;
  std::vector<Candidate> order;
  for (;;) {
    const double maxHoleError = budget ? budget->limit() : options_.maxHoleError;
    const double lowErrorLimit = budget ? budget->lowErrorLimit(options_.liveVertices, options_.meshVertices) : options_.lowErrorLimit;
    order.clear();
    for (size_t i = 0; i < candidates.size(); ++i) {
      if (capped && (roughness[i] > cap || bestOption[candidates[i].v].error > maxHoleError)) continue;
      Candidate c = candidates[i];
      if (bestOption[c.v].error > lowErrorLimit && !options_.midpoints) c.neighbours += kHighErrorNeighbours;
      order.push_back(c);
    }
    std::sort(order.begin(), order.end(), [scoreFirst](const Candidate& a, const Candidate& b) {
      if (!scoreFirst && a.neighbours != b.neighbours) return a.neighbours < b.neighbours;
      return a.score != b.score ? a.score < b.score : a.v < b.v;
    });
    for (const Candidate& cand : order) {
      if (state_[cand.v] != 0) continue;
      ringOf(cand.v, ring);  // a candidate's ring walk succeeded before, on the same fans
      if (tryRemove(cand.v, ring, bestOption[cand.v]) || options_.midpoints) continue;
      // Rarely, an edge the best option needs was made by an earlier removal.
      const int n = options(cand.v, ring, opts);
      std::sort(opts + 1, opts + n, Option::before);  // options() put only the best first
      for (int j = 1; j < n; ++j)
        if (tryRemove(cand.v, ring, opts[j])) break;
    }
    if (!budget || budget->unlimited() ||
        (removed_.size() >= options_.minRemoved && !budget->tooThin(removed_.size(), options_.liveVertices, options_.meshVertices)))
      break;
    budget->grow();
    resetGreedy();  // the candidates and their options stand
    for (size_t i = 0; i < candidates.size(); ++i) {
      const uint32_t v = candidates[i].v;
      if (!unweighedCarried[v] || bestOption[v].error > budget->limit()) continue;
      unweighedCarried[v] = 0;
      ringOf(v, ring);
      options(v, ring, opts);
      bestOption[v] = opts[0];
      candidates[i].score = opts[0].score;
      roughness[i] = opts[0].error / meanSpoke(v, ring);
    }
  }

  std::vector<uint32_t> coarse, coarseWedges;
  coarse.reserve(tris_.size());
  for (size_t f = 0; f < F; ++f)
    if (!deadFace_[f]) {
      coarse.insert(coarse.end(), &tris_[3 * f], &tris_[3 * f] + 3);
      if (hasWedges_) coarseWedges.insert(coarseWedges.end(), &wedges_[3 * f], &wedges_[3 * f] + 3);
    }
  coarse.insert(coarse.end(), newTriangles_.begin(), newTriangles_.end());
  coarseWedges.insert(coarseWedges.end(), newWedges_.begin(), newWedges_.end());
  tris_.swap(coarse);
  if (hasWedges_) wedges_.swap(coarseWedges);
  return std::move(removed_);
}

}  // namespace

void zigzagTriangulate(const uint32_t* P, int m, uint32_t* out) {
  int lo = 0, hi = m + 1;
  for (int step = 0; step < m; ++step, out += 3) {
    out[0] = P[lo];
    out[1] = P[step % 2 == 0 ? hi - 1 : lo + 1];
    out[2] = P[hi];
    if (step % 2 == 0) --hi;
    else ++lo;
  }
}

void zigzagTriangulate(const uint32_t* P, const uint32_t* W, int m, std::vector<uint32_t>& out, std::vector<uint32_t>* wedgesOut) {
  if (m <= 0) return;
  // The wedges follow the same corners as the vertices.
  out.resize(out.size() + 3 * size_t(m));
  zigzagTriangulate(P, m, &out[out.size() - 3 * size_t(m)]);
  if (W && wedgesOut) {
    wedgesOut->resize(wedgesOut->size() + 3 * size_t(m));
    zigzagTriangulate(W, m, &(*wedgesOut)[wedgesOut->size() - 3 * size_t(m)]);
  }
}

std::vector<RemovedVertex> simplifyOnce(const std::vector<int32_t>& positions, std::vector<uint32_t>& triangles,
                                        std::vector<uint32_t>& cornerWedges, const SimplifierOptions& options) {
  Simplifier s(positions, triangles, cornerWedges, options);
  return s.run();
}

}  // namespace pwmesh
