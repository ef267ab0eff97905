#include "pwmesh/mesh_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pwmesh {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kNearest = 1e-6f;  // points nearer the eye than this are not drawn
// A box whose height is below this fraction of its width is seen from above.
constexpr float kFlatRatio = 0.25f;
constexpr float kFlatElevationDegrees = 60;

struct Vec3 {
  float x = 0, y = 0, z = 0;
};
Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float length(Vec3 a) { return std::sqrt(dot(a, a)); }
Vec3 normalized(Vec3 a) {
  const float l = length(a);
  return l > 0 ? a * (1.0f / l) : Vec3{};
}
Vec3 load(const float* p) { return {p[0], p[1], p[2]}; }
void store(Vec3 v, float out[3]) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}
float radians(float degrees) { return degrees * kPi / 180.0f; }

bool finite(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

LinearColor scaled(LinearColor c, float s) { return {std::min(1.0f, c.r * s), std::min(1.0f, c.g * s), std::min(1.0f, c.b * s)}; }

// Lambert from the key light, a weak headlight and an ambient floor; `n` is unit, in camera space.
float lightAt(Vec3 n, const ShadingOptions& options, Vec3 key) {
  const float diffuse = std::max(0.0f, dot(n, key));
  const float fill = std::max(0.0f, n.z);
  return options.ambient + (1.0f - options.ambient) * diffuse + options.fillLight * fill;
}

}  // namespace

void Camera::toCamera(const float p[3], float out[3]) const {
  const Vec3 d = load(p) - load(eye);
  out[0] = dot(d, load(right));
  out[1] = dot(d, load(up));
  out[2] = dot(d, load(back));
}

bool Camera::project(const float p[3], float& x, float& y, float& z) const {
  float c[3];
  toCamera(p, c);
  const float distance = -c[2];
  if (projection == Projection::Orthographic) {
    x = offsetX + scale * c[0];
    y = offsetY - scale * c[1];
    z = distance;
    return true;
  }
  if (!(distance > kNearest)) return false;
  x = offsetX + scale * c[0] / distance;
  y = offsetY - scale * c[1] / distance;
  z = -1.0f / distance;  // affine across the screen, and increasing with distance
  return true;
}

Camera frameCamera(const float* positions, uint32_t vertexCount, int width, int height, const ViewOptions& view) {
  Camera camera;
  camera.projection = view.projection;
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (uint32_t v = 0; v < vertexCount; ++v) {
    const float* p = positions + 3 * size_t(v);
    if (!finite(p)) continue;
    lo = {std::min(lo.x, p[0]), std::min(lo.y, p[1]), std::min(lo.z, p[2])};
    hi = {std::max(hi.x, p[0]), std::max(hi.y, p[1]), std::max(hi.z, p[2])};
  }
  if (lo.x > hi.x) lo = hi = Vec3{};  // no usable point: any camera will do
  const Vec3 center = (lo + hi) * 0.5f;
  const Vec3 extent = hi - lo;
  const float radius = std::max(0.5f * length(extent), 1e-6f);

  // Face the box across its thinner horizontal axis, so that its wide side shows.
  const int u = std::clamp(view.upAxis, 0, 2), h1 = (u + 1) % 3, h2 = (u + 2) % 3;
  const float extents[3] = {extent.x, extent.y, extent.z};
  auto axis = [](int i, float sign) {
    Vec3 v;
    (i == 0 ? v.x : i == 1 ? v.y : v.z) = sign;
    return v;
  };
  const float upSign = view.upNegative ? -1.0f : 1.0f;
  const Vec3 worldUp = axis(u, upSign);
  const bool faceH2 = extents[h2] < extents[h1];
  const bool flat = extents[u] < kFlatRatio * std::max(extents[h1], extents[h2]);
  const float azimuth = radians(view.azimuthDegrees) + (faceH2 ? 0.5f * kPi : 0.0f);
  const float elevation = radians(flat ? kFlatElevationDegrees : view.elevationDegrees);
  // Turning the up axis over turns the horizontal plane over with it, so the turn keeps its sense.
  const Vec3 towardEye = (axis(h1, 1) * std::cos(azimuth) + axis(h2, upSign) * std::sin(azimuth)) * std::cos(elevation) +
                         worldUp * std::sin(elevation);
  const Vec3 back = normalized(towardEye);
  const Vec3 right = normalized(cross(worldUp, back));
  const Vec3 up = cross(back, right);
  const float distance = view.projection == Projection::Perspective
                             ? radius / std::sin(0.5f * radians(std::clamp(view.fieldOfViewDegrees, 1.0f, 120.0f)))
                             : 2.0f * radius;
  store(center + back * distance, camera.eye);
  store(right, camera.right);
  store(up, camera.up);
  store(back, camera.back);

  // Fit the projected points into the picture, less the margin.
  float minX = 1e30f, maxX = -1e30f, minY = 1e30f, maxY = -1e30f;
  for (uint32_t v = 0; v < vertexCount; ++v) {
    const float* p = positions + 3 * size_t(v);
    if (!finite(p)) continue;
    float x, y, z;
    if (!camera.project(p, x, y, z)) continue;
    minX = std::min(minX, x);
    maxX = std::max(maxX, x);
    minY = std::min(minY, -y);  // project() flips y; fit in the upward plane
    maxY = std::max(maxY, -y);
  }
  if (minX > maxX) minX = maxX = minY = maxY = 0;
  const float usableWidth = float(width) * (1.0f - 2.0f * view.margin);
  const float usableHeight = float(height) * (1.0f - 2.0f * view.margin);
  const float spanX = maxX - minX, spanY = maxY - minY;
  float scale = 1;
  if (spanX > 0 || spanY > 0)
    scale = std::min(spanX > 0 ? usableWidth / spanX : 1e30f, spanY > 0 ? usableHeight / spanY : 1e30f);
  camera.scale = scale;
  camera.offsetX = 0.5f * float(width) - scale * 0.5f * (minX + maxX);
  camera.offsetY = 0.5f * float(height) + scale * 0.5f * (minY + maxY);
  return camera;
}

uint64_t renderMesh(SoftwareRasterizer& target, const Camera& camera, const float* positions, uint32_t vertexCount,
                    const uint32_t* triangles, uint32_t triangleCount, const ShadingOptions& options) {
  // Every vertex once: its place on the screen and its camera-space position.
  std::vector<RasterVertex> screen(vertexCount);
  std::vector<Vec3> viewPosition(vertexCount);
  std::vector<uint8_t> visible(vertexCount, 0);
  for (uint32_t v = 0; v < vertexCount; ++v) {
    const float* p = positions + 3 * size_t(v);
    if (!finite(p)) continue;
    float c[3];
    camera.toCamera(p, c);
    viewPosition[v] = load(c);
    visible[v] = camera.project(p, screen[v].x, screen[v].y, screen[v].z) ? 1 : 0;
  }
  auto usableTriangle = [&](uint32_t t) {
    const uint32_t* f = triangles + 3 * size_t(t);
    return f[0] < vertexCount && f[1] < vertexCount && f[2] < vertexCount && visible[f[0]] && visible[f[1]] && visible[f[2]];
  };
  // Face normals in camera space; their length is twice the area, which weights the vertex normals.
  std::vector<Vec3> faceNormal(triangleCount);
  for (uint32_t t = 0; t < triangleCount; ++t) {
    if (!usableTriangle(t)) continue;
    const uint32_t* f = triangles + 3 * size_t(t);
    faceNormal[t] = cross(viewPosition[f[1]] - viewPosition[f[0]], viewPosition[f[2]] - viewPosition[f[0]]);
  }
  std::vector<Vec3> vertexNormal;
  if (options.shading == Shading::Gouraud) {
    vertexNormal.assign(vertexCount, Vec3{});
    for (uint32_t t = 0; t < triangleCount; ++t) {
      if (!usableTriangle(t)) continue;
      const uint32_t* f = triangles + 3 * size_t(t);
      for (int k = 0; k < 3; ++k) vertexNormal[f[k]] = vertexNormal[f[k]] + faceNormal[t];
    }
    for (Vec3& n : vertexNormal) n = normalized(n);
  }

  const Vec3 key = normalized(load(options.keyLight));
  const EdgeStyle noEdges{};
  const EdgeStyle& edges = options.wireframe ? options.edges : noEdges;
  uint64_t written = 0;
  for (uint32_t t = 0; t < triangleCount; ++t) {
    if (!usableTriangle(t)) continue;
    const uint32_t* f = triangles + 3 * size_t(t);
    const Vec3 n = normalized(faceNormal[t]);
    // Towards the eye: +z for an orthographic camera, from the triangle to the eye otherwise.
    const Vec3 toEye = camera.projection == Projection::Orthographic ? Vec3{0, 0, 1} : viewPosition[f[0]] * -1.0f;
    const bool frontFacing = dot(n, toEye) >= 0;
    const float side = frontFacing ? 1.0f : -1.0f;  // light the side that faces us
    const LinearColor base = frontFacing ? options.front : options.back;
    RasterVertex corner[3];
    for (int k = 0; k < 3; ++k) {
      corner[k] = screen[f[k]];
      Vec3 normal = n;
      if (options.shading == Shading::Gouraud) {
        const Vec3 smooth = vertexNormal[f[k]];
        // A vertex normal that points away from this face (a crease or a fold) would light it wrongly.
        if (dot(smooth, n) > 0.1f) normal = smooth;
      }
      corner[k].color = scaled(base, lightAt(normal * side, options, key));
    }
    written += target.drawTriangle(corner[0], corner[1], corner[2], edges);
  }
  return written;
}

}  // namespace pwmesh
