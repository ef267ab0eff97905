// An 8-bit RGB picture in memory: what the rasterizer resolves to, what the
// contact sheet lays out and what the PNG writer stores.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pwmesh {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(Rgb x, Rgb y) { return x.r == y.r && x.g == y.g && x.b == y.b; }
  friend bool operator!=(Rgb x, Rgb y) { return !(x == y); }
};

class RgbImage {
 public:
  RgbImage() = default;
  RgbImage(int width, int height, Rgb fill = {255, 255, 255})
      : width_(width > 0 ? width : 0), height_(height > 0 ? height : 0), pixels_(size_t(width_) * size_t(height_) * 3) {
    for (size_t i = 0; i < pixels_.size(); i += 3) {
      pixels_[i] = fill.r;
      pixels_[i + 1] = fill.g;
      pixels_[i + 2] = fill.b;
    }
  }

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  Rgb at(int x, int y) const {
    const uint8_t* p = &pixels_[offset(x, y)];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb c) {
    uint8_t* p = &pixels_[offset(x, y)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  // Ignores pixels outside the image, so callers can draw near the border freely.
  void setClipped(int x, int y, Rgb c) {
    if (contains(x, y)) set(x, y, c);
  }

  // Copies `source` with its top-left corner at (x, y), clipped to this image.
  void paste(const RgbImage& source, int x, int y) {
    for (int sy = 0; sy < source.height(); ++sy)
      for (int sx = 0; sx < source.width(); ++sx) setClipped(x + sx, y + sy, source.at(sx, sy));
  }

  // Rows top to bottom, 3 bytes per pixel.
  const std::vector<uint8_t>& bytes() const { return pixels_; }

 private:
  size_t offset(int x, int y) const { return (size_t(y) * size_t(width_) + size_t(x)) * 3; }

  int width_ = 0, height_ = 0;
  std::vector<uint8_t> pixels_;
};

}  // namespace pwmesh
