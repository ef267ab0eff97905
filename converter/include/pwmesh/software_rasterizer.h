// A small z-buffered triangle rasterizer on the CPU, for pictures of meshes
// without a GPU or a display. It knows nothing of meshes or cameras: it takes
// triangles already in sample coordinates (see mesh_renderer.h for those).
#pragma once

#include <cstdint>
#include <vector>

#include "pwmesh/rgb_image.h"

namespace pwmesh {

// Colour in linear light, 0..1 per channel; converted to sRGB only on resolve.
struct LinearColor {
  float r = 0, g = 0, b = 0;
};

struct RasterVertex {
  float x = 0, y = 0;  // sample coordinates, y down; sample (i, j) has its centre at (i + 0.5, j + 0.5)
  float z = 0;         // depth, smaller is nearer; it must be affine across the screen (e.g. -1/distance)
  LinearColor color;   // interpolated across the triangle (Gouraud)
};

// Thin lines along the triangle's edges, drawn inside the triangle so that
// they are hidden exactly where the surface is.
struct EdgeStyle {
  float width = 0;      // in samples; 0 draws no edges
  LinearColor color;
  float opacity = 1;    // 1 replaces the surface colour, less blends with it
};

class SoftwareRasterizer {
 public:
  SoftwareRasterizer(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }

  // Every sample to `background`, every depth to infinitely far.
  void clear(LinearColor background);

  // Fills the samples whose centres lie inside the triangle (either winding)
  // and are nearer than what is there. Shared edges follow the top-left rule,
  // so two triangles that share an edge never both cover a sample on it.
  // Vertex coordinates are snapped to 1/16 sample. Returns the samples written.
  uint64_t drawTriangle(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, const EdgeStyle& edges = {});

  LinearColor colorAt(int x, int y) const { return color_[index(x, y)]; }
  float depthAt(int x, int y) const { return depth_[index(x, y)]; }
  bool coveredAt(int x, int y) const { return covered_[index(x, y)] != 0; }

  // Averages each factor x factor block of samples into one pixel (in linear
  // light, which gives correct anti-aliasing) and encodes it as sRGB.
  // `factor` must divide both dimensions.
  RgbImage resolve(int factor) const;

 private:
  size_t index(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }

  int width_ = 0, height_ = 0;
  std::vector<LinearColor> color_;
  std::vector<float> depth_;
  std::vector<uint8_t> covered_;
};

// The sRGB transfer function, 0..1 linear to an 8-bit value.
uint8_t linearToSrgb8(float linear);
float srgbToLinear(float srgb);

}  // namespace pwmesh
