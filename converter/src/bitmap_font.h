// A tiny bitmap font for labels in rendered pictures: printable ASCII in 5x7
// glyphs (with two rows below the baseline for g, j, p, q, y and friends),
// drawn at an integer scale without anti-aliasing.
#pragma once

#include <string_view>

#include "pwmesh/rgb_image.h"

namespace pwmesh {

constexpr int kGlyphWidth = 5;
constexpr int kGlyphRows = 9;       // 7 above the baseline, 2 below
constexpr int kGlyphAdvance = 6;    // one column of space between glyphs
constexpr int kFontLineHeight = 11; // rows from one baseline to the next

// Width in pixels of `text` drawn at `scale`, without the trailing space.
int textWidth(std::string_view text, int scale);

// Draws `text` with its top-left corner (the top of the capitals) at (x, y).
// Characters outside printable ASCII are drawn as '?'; pixels outside the image are skipped.
void drawText(RgbImage& image, int x, int y, std::string_view text, Rgb color, int scale);

}  // namespace pwmesh
