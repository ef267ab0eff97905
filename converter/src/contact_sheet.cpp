#include "pwmesh/contact_sheet.h"

#include <algorithm>
#include <cstdio>

#include "bitmap_font.h"

namespace pwmesh {
namespace {

constexpr int kOuterMargin = 16;   // around the whole sheet
constexpr int kGutter = 14;        // between tiles
constexpr int kLabelGap = 4;       // between a picture and its label
constexpr int kTitleScale = 2;
constexpr Rgb kInk{40, 44, 52};
constexpr Rgb kFaintInk{110, 116, 126};
constexpr Rgb kPaper{255, 255, 255};

std::vector<std::string> labelLines(const LevelMesh& level, bool split) {
  const std::string counts = formatCount(level.vertexCount()) + " v  " + formatCount(level.triangleCount()) + " t";
  const std::string name = "L" + std::to_string(level.level);
  const std::string size = formatKilobytes(level.cumulativeBytes);
  if (!split) return {name + "  " + counts + "  " + size};
  return {name + "  " + size, counts};
}

int widestLine(const std::vector<std::string>& lines, int scale) {
  int w = 0;
  for (const std::string& line : lines) w = std::max(w, textWidth(line, scale));
  return w;
}

}  // namespace

std::string formatCount(uint64_t n) {
  std::string digits = std::to_string(n);
  std::string out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string formatKilobytes(uint64_t bytes) {
  const double kb = double(bytes) / 1000.0;
  char buffer[32];
  if (kb < 1.0) {
    std::snprintf(buffer, sizeof buffer, "%.2f kB", kb);
    return buffer;
  }
  // Round to tenths in integers, so the thousands separator sees the rounded value.
  const uint64_t tenths = (bytes + 50) / 100;
  return formatCount(tenths / 10) + "." + std::to_string(tenths % 10) + " kB";
}

std::string levelLabel(const LevelMesh& level) { return labelLines(level, false)[0]; }

ContactSheetLayout layoutContactSheet(const std::vector<LevelMesh>& levels, const ContactSheetOptions& options) {
  ContactSheetLayout layout;
  const int count = int(levels.size());
  const int maxColumns = std::max(1, options.maxColumns);
  layout.rows = count == 0 ? 0 : (count + maxColumns - 1) / maxColumns;
  // Balanced rows: 6 levels make two rows of three rather than four and two.
  layout.columns = layout.rows == 0 ? 0 : (count + layout.rows - 1) / layout.rows;

  // The largest label scale (2 or 1) at which every label fits its tile, on one line if possible.
  bool split = false;
  layout.labelScale = options.tileWidth >= 200 ? 2 : 1;
  for (;;) {
    int single = 0, twoLine = 0;
    for (const LevelMesh& level : levels) {
      single = std::max(single, widestLine(labelLines(level, false), layout.labelScale));
      twoLine = std::max(twoLine, widestLine(labelLines(level, true), layout.labelScale));
    }
    if (single <= options.tileWidth) { split = false; break; }
    if (twoLine <= options.tileWidth || layout.labelScale == 1) { split = true; break; }
    --layout.labelScale;
  }
  const int lineHeight = kFontLineHeight * layout.labelScale;
  const int labelHeight = kLabelGap + (split ? 2 : 1) * lineHeight;

  int top = kOuterMargin;
  if (!options.title.empty()) {
    layout.titleY = top;
    top += kFontLineHeight * kTitleScale + kGutter;
  }
  const int cellHeight = options.tileHeight + labelHeight;
  layout.width = 2 * kOuterMargin + layout.columns * options.tileWidth + std::max(0, layout.columns - 1) * kGutter;
  layout.height = top + layout.rows * cellHeight + std::max(0, layout.rows - 1) * kGutter + kOuterMargin;
  if (!options.title.empty())
    layout.width = std::max(layout.width, 2 * kOuterMargin + textWidth(options.title, kTitleScale));
  for (int i = 0; i < count; ++i) {
    ContactSheetLayout::Tile tile;
    const int row = i / layout.columns, column = i % layout.columns;
    tile.x = kOuterMargin + column * (options.tileWidth + kGutter);
    tile.y = top + row * (cellHeight + kGutter);
    tile.labelY = tile.y + options.tileHeight + kLabelGap;
    tile.labelLines = labelLines(levels[size_t(i)], split);
    layout.tiles.push_back(std::move(tile));
  }
  return layout;
}

Result<RgbImage> renderContactSheet(const DecodedLevels& decoded, const ContactSheetOptions& options) {
  if (options.tileWidth < kMinTileSide || options.tileHeight < kMinTileSide || options.tileWidth > kMaxTileSide ||
      options.tileHeight > kMaxTileSide)
    return Status(StatusCode::InvalidArgument, "tile size must be between " + std::to_string(kMinTileSide) + " and " +
                                                   std::to_string(kMaxTileSide) + " pixels a side");
  if (options.supersample < 1 || options.supersample > 4)
    return Status(StatusCode::InvalidArgument, "supersampling must be 1 to 4");
  if (decoded.levels.empty()) return Status(StatusCode::InvalidArgument, "no levels to draw");
  if (decoded.levels.size() > kMaxContactSheetTiles)
    return Status(StatusCode::LimitExceeded, std::to_string(decoded.levels.size()) + " levels; a sheet holds at most " +
                                                 std::to_string(kMaxContactSheetTiles));

  const ContactSheetLayout layout = layoutContactSheet(decoded.levels, options);
  if (uint64_t(layout.width) * uint64_t(layout.height) > kMaxSheetPixels)
    return Status(StatusCode::LimitExceeded, "the sheet would be " + std::to_string(layout.width) + " x " + std::to_string(layout.height) +
                                                 " pixels; draw fewer levels or smaller ones");
  RgbImage sheet(layout.width, layout.height, kPaper);
  if (!options.title.empty()) drawText(sheet, kOuterMargin, layout.titleY, options.title, kInk, kTitleScale);

  const int ss = std::clamp(kMaxSamplesPerSide / std::max(options.tileWidth, options.tileHeight), 1, options.supersample);
  const std::vector<float>& framing = decoded.finalPositions.empty() ? decoded.levels.back().positions : decoded.finalPositions;
  const Camera camera =
      frameCamera(framing.data(), uint32_t(framing.size() / 3), options.tileWidth * ss, options.tileHeight * ss, options.view);
  ShadingOptions shading = options.shading;
  shading.edges.width *= float(ss);  // edge widths are given in pixels
  SoftwareRasterizer raster(options.tileWidth * ss, options.tileHeight * ss);
  const LinearColor background{1, 1, 1};
  for (size_t i = 0; i < decoded.levels.size(); ++i) {
    const LevelMesh& level = decoded.levels[i];
    const ContactSheetLayout::Tile& tile = layout.tiles[i];
    raster.clear(background);
    renderMesh(raster, camera, level.positions.data(), level.vertexCount(), level.triangles.data(), level.triangleCount(), shading);
    sheet.paste(raster.resolve(ss), tile.x, tile.y);
    for (size_t line = 0; line < tile.labelLines.size(); ++line) {
      const std::string& text = tile.labelLines[line];
      const int x = tile.x + (options.tileWidth - textWidth(text, layout.labelScale)) / 2;
      const int y = tile.labelY + int(line) * kFontLineHeight * layout.labelScale;
      drawText(sheet, x, y, text, line == 0 ? kInk : kFaintInk, layout.labelScale);
    }
  }
  return sheet;
}

}  // namespace pwmesh
