// A contact sheet of a progressive mesh: one shaded picture per level, all
// from the same camera, in a grid on white, each labelled with its vertex and
// triangle counts and the kilobytes fetched to show it.
#pragma once

#include <string>
#include <vector>

#include "pwmesh/level_meshes.h"
#include "pwmesh/mesh_renderer.h"
#include "pwmesh/rgb_image.h"
#include "pwmesh/status.h"

namespace pwmesh {

constexpr int kMinTileSide = 32;
constexpr int kMaxTileSide = 2048;
constexpr size_t kMaxContactSheetTiles = 256;
constexpr uint64_t kMaxSheetPixels = uint64_t(40) << 20;  // ~120 MB of RGB: refuse bigger sheets
constexpr int kMaxSamplesPerSide = 2048;  // supersampling is reduced for large tiles to stay below this

struct ContactSheetOptions {
  int tileWidth = 320, tileHeight = 320;  // one level's picture, in pixels
  int maxColumns = 4;
  int supersample = 3;  // samples per pixel along each axis, for smooth edges (fewer for large tiles)
  ViewOptions view;
  ShadingOptions shading;
  std::string title;    // a line above the grid, when not empty
};

// Where everything goes; the same for the same level list and options.
struct ContactSheetLayout {
  struct Tile {
    int x = 0, y = 0;       // top-left corner of the picture
    int labelY = 0;         // top of the first label line
    std::vector<std::string> labelLines;
  };
  int width = 0, height = 0;
  int columns = 0, rows = 0;
  int labelScale = 1;       // font scale of the labels
  int titleY = 0;
  std::vector<Tile> tiles;  // one per level, row by row
};

// "1,204" for 1204.
std::string formatCount(uint64_t n);
// Cumulative bytes as kilobytes (1000 bytes): "0.81 kB", "6.1 kB", "1,204.5 kB".
std::string formatKilobytes(uint64_t bytes);
// "L3  1,204 v  2,380 t  6.1 kB".
std::string levelLabel(const LevelMesh& level);

ContactSheetLayout layoutContactSheet(const std::vector<LevelMesh>& levels, const ContactSheetOptions& options);

// Draws the sheet. The camera is framed on `decoded.finalPositions` (the full
// mesh), so every level is seen the same way.
Result<RgbImage> renderContactSheet(const DecodedLevels& decoded, const ContactSheetOptions& options);

}  // namespace pwmesh
