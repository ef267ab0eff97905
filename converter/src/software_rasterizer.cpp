#include "pwmesh/software_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pwmesh {
namespace {

constexpr int kSubpixelBits = 4;  // vertex positions snap to 1/16 sample
constexpr int64_t kSubpixel = int64_t(1) << kSubpixelBits;
// Larger coordinates would overflow the edge functions; a framed mesh never gets near this.
constexpr float kMaxCoordinate = 1.0e6f;

struct FixedPoint {
  int64_t x, y;
};

FixedPoint snap(const RasterVertex& v) {
  return {int64_t(std::lround(double(v.x) * double(kSubpixel))), int64_t(std::lround(double(v.y) * double(kSubpixel)))};
}

// Twice the signed area of (u, v, p); positive when p is on the inner side of
// u->v for a triangle with positive area.
int64_t edgeFunction(FixedPoint u, FixedPoint v, FixedPoint p) { return (v.x - u.x) * (p.y - u.y) - (v.y - u.y) * (p.x - u.x); }

// With y down and positive area, top edges run in +x and left edges in -y.
bool isTopLeft(FixedPoint u, FixedPoint v) {
  const int64_t dx = v.x - u.x, dy = v.y - u.y;
  return dy < 0 || (dy == 0 && dx > 0);
}

bool usable(const RasterVertex& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::fabs(v.x) < kMaxCoordinate &&
         std::fabs(v.y) < kMaxCoordinate;
}

float mix(float a, float b, float t) { return a + (b - a) * t; }

}  // namespace

uint8_t linearToSrgb8(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return uint8_t(std::lround(std::clamp(s, 0.0f, 1.0f) * 255.0f));
}

float srgbToLinear(float srgb) {
  const float s = std::clamp(srgb, 0.0f, 1.0f);
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

SoftwareRasterizer::SoftwareRasterizer(int width, int height)
    : width_(std::max(width, 0)), height_(std::max(height, 0)) {
  const size_t n = size_t(width_) * size_t(height_);
  color_.assign(n, LinearColor{});
  depth_.assign(n, std::numeric_limits<float>::infinity());
  covered_.assign(n, 0);
}

void SoftwareRasterizer::clear(LinearColor background) {
  std::fill(color_.begin(), color_.end(), background);
  std::fill(depth_.begin(), depth_.end(), std::numeric_limits<float>::infinity());
  std::fill(covered_.begin(), covered_.end(), uint8_t(0));
}

uint64_t SoftwareRasterizer::drawTriangle(const RasterVertex& a, const RasterVertex& b0, const RasterVertex& c0, const EdgeStyle& edges) {
  if (!usable(a) || !usable(b0) || !usable(c0)) return 0;
  const FixedPoint pa = snap(a);
  FixedPoint pb = snap(b0), pc = snap(c0);
  const RasterVertex* b = &b0;
  const RasterVertex* c = &c0;
  int64_t area = edgeFunction(pa, pb, pc);
  if (area == 0) return 0;  // degenerate after snapping: covers no sample centre
  if (area < 0) {           // two-sided: reorder so that the inside is positive
    std::swap(pb, pc);
    std::swap(b, c);
    area = -area;
  }

  const int64_t minX = std::max<int64_t>(0, std::min({pa.x, pb.x, pc.x}) / kSubpixel - 1);
  const int64_t maxX = std::min<int64_t>(width_ - 1, std::max({pa.x, pb.x, pc.x}) / kSubpixel + 1);
  const int64_t minY = std::max<int64_t>(0, std::min({pa.y, pb.y, pc.y}) / kSubpixel - 1);
  const int64_t maxY = std::min<int64_t>(height_ - 1, std::max({pa.y, pb.y, pc.y}) / kSubpixel + 1);
  if (minX > maxX || minY > maxY) return 0;

  // Samples exactly on an edge belong to the triangle only if the edge is top or left.
  const int64_t bias0 = isTopLeft(pb, pc) ? 0 : -1;
  const int64_t bias1 = isTopLeft(pc, pa) ? 0 : -1;
  const int64_t bias2 = isTopLeft(pa, pb) ? 0 : -1;

  // Distances to the edges, in samples, for the optional edge lines.
  const bool drawEdges = edges.width > 0;
  const double halfWidth = 0.5 * double(edges.width);
  auto length = [](FixedPoint u, FixedPoint v) { return std::hypot(double(v.x - u.x), double(v.y - u.y)); };
  const double toSamples0 = 1.0 / (length(pb, pc) * double(kSubpixel));
  const double toSamples1 = 1.0 / (length(pc, pa) * double(kSubpixel));
  const double toSamples2 = 1.0 / (length(pa, pb) * double(kSubpixel));

  const double inverseArea = 1.0 / double(area);
  uint64_t written = 0;
  for (int64_t y = minY; y <= maxY; ++y) {
    for (int64_t x = minX; x <= maxX; ++x) {
      const FixedPoint p{x * kSubpixel + kSubpixel / 2, y * kSubpixel + kSubpixel / 2};
      const int64_t w0 = edgeFunction(pb, pc, p), w1 = edgeFunction(pc, pa, p), w2 = edgeFunction(pa, pb, p);
      if (w0 + bias0 < 0 || w1 + bias1 < 0 || w2 + bias2 < 0) continue;
      const double l0 = double(w0) * inverseArea, l1 = double(w1) * inverseArea, l2 = 1.0 - l0 - l1;
      const float z = float(l0 * a.z + l1 * b->z + l2 * c->z);
      const size_t i = index(int(x), int(y));
      if (!(z < depth_[i])) continue;  // the nearest wins; on a tie the first drawn stays
      depth_[i] = z;
      covered_[i] = 1;
      LinearColor col{float(l0 * a.color.r + l1 * b->color.r + l2 * c->color.r),
                      float(l0 * a.color.g + l1 * b->color.g + l2 * c->color.g),
                      float(l0 * a.color.b + l1 * b->color.b + l2 * c->color.b)};
      if (drawEdges) {
        const double d = std::min({double(w0) * toSamples0, double(w1) * toSamples1, double(w2) * toSamples2});
        if (d < halfWidth) {
          col.r = mix(col.r, edges.color.r, edges.opacity);
          col.g = mix(col.g, edges.color.g, edges.opacity);
          col.b = mix(col.b, edges.color.b, edges.opacity);
        }
      }
      color_[i] = col;
      ++written;
    }
  }
  return written;
}

RgbImage SoftwareRasterizer::resolve(int factor) const {
  if (factor < 1 || width_ % factor != 0 || height_ % factor != 0) return RgbImage();
  RgbImage out(width_ / factor, height_ / factor);
  const float weight = 1.0f / float(factor * factor);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      float r = 0, g = 0, b = 0;
      for (int sy = 0; sy < factor; ++sy)
        for (int sx = 0; sx < factor; ++sx) {
          const LinearColor& c = color_[index(x * factor + sx, y * factor + sy)];
          r += c.r;
          g += c.g;
          b += c.b;
        }
      out.set(x, y, {linearToSrgb8(r * weight), linearToSrgb8(g * weight), linearToSrgb8(b * weight)});
    }
  return out;
}

}  // namespace pwmesh
