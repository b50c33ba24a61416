// An 8×8 bitmap font for captions in images (src/tools/compare.cpp), and text drawing with it.
//
// The glyphs are "font8x8_basic" by Daniel Hepper (https://github.com/dhepper/font8x8, font8x8_basic.h,
// public domain), derived from Marcel Sondaar's font8_8.asm, itself from the public-domain IBM PC VGA
// fonts. Only the printable ASCII range U+0020..U+007E is kept. Each glyph is eight rows, top row first;
// in a row, bit 0 is the leftmost pixel.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "phong/image.h"

namespace phong::font {

constexpr int kGlyphSize = 8;  // pixels, both ways, at scale 1; glyphs are drawn side by side

using Rgb8 = std::array<std::uint8_t, 3>;

// The eight rows of `c`'s glyph; a character outside U+0020..U+007E gets '?'.
const std::array<std::uint8_t, 8>& glyph(char c);

// The width in pixels of `text` drawn at `scale` (each glyph kGlyphSize·scale pixels square).
int textWidth(std::string_view text, int scale = 1);

// Draws the set pixels of `text`'s glyphs in `colour`, the top-left corner of the first at (x, y) (raster
// space, y down), each font pixel as a scale×scale square; the other pixels are left as they are. Pixels
// outside the image are skipped.
void drawText(Image& image, int x, int y, std::string_view text, const Rgb8& colour, int scale = 1);

}  // namespace phong::font
