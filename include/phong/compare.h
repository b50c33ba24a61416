// phong/compare.h — one scene rendered under several settings, as a grid of captioned images
// (`phong compare`, docs/compare.md).
//
// The pieces are usable alone: composeGrid lays out any images with captions drawn in an embedded 8×8
// bitmap font, diffHeatMap shows where two images differ, and compareScene does what the command does:
// every variant of a scene (scene_edit.h) rendered, laid out and, on request, compared with the first.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene.h"
#include "phong/scene_edit.h"

namespace phong {

using Rgb8 = std::array<std::uint8_t, 3>;

// One key and the values it takes, in order: a row (or a column) of the grid.
struct Variation {
  std::string key;                  // as written: a shorthand or a full path (scene_edit.h)
  std::vector<std::string> values;  // each JSON or a bare string, as in SceneEdit::value
};

// "KEY=V1,V2,..." → {KEY, {V1, V2, ...}}. The values are split at the commas that are outside brackets
// and quotes, so `globalAmbient=[0,0,0],[0.2,0.2,0.2]` has two values. Throws Error(Usage) for a text
// without '=', an empty key, or an empty value (`a=`, `a=1,,2`).
Variation parseVariation(const std::string& text);

// The layout of a grid (all sizes in pixels):
//
//   border | column 0 | border | column 1 | border ...
//   each cell: its image at the top left of its slot, then a caption band under it
//
// A column is as wide as its widest image; a row is as high as its highest image plus the caption band,
// whose height is captionHeight(n) for the most caption lines n of any cell in the row. Caption lines are
// wrapped to the column width less 2·padding (after '.', ',', '=', '-', ' ' where possible). So the grid is
//   width  = border + Σ (column width + border),
//   height = border + Σ (row image height + caption band + border).
struct GridStyle {
  int border = 4;             // around the grid and between cells
  int padding = 3;            // above, between and below caption lines, and either side of them
  int textScale = 1;          // each font pixel drawn as textScale × textScale pixels
  Rgb8 background{48, 48, 48};  // borders, caption bands, and the unused part of a slot
  Rgb8 text{235, 235, 235};
};

// padding + lines · (8 · textScale + padding): the caption band for `lines` lines (lines ≥ 0).
int captionHeight(int lines, const GridStyle& style = {});

struct GridCell {
  Image image;
  std::vector<std::string> caption;  // lines of ASCII text (other bytes are drawn as '?')
};

// The grid of `rows` (rows may have different lengths). Throws Error(InvalidValue) when a cell has no
// pixels or the grid would exceed kMaxGridPixels.
Image composeGrid(const std::vector<std::vector<GridCell>>& rows, const GridStyle& style = {});
constexpr std::int64_t kMaxGridPixels = std::int64_t{1} << 28;  // 256 Mpixel, 768 MB of RGB

// The colour of a difference d = max over the channels of |a − b| (0..255):
//   d = 0 → black, exactly;
//   d > 0 → t = sqrt(d / 255) on a ramp blue (0,0,192) at t = 0, crimson (224,0,128) at 1/3, amber
//           (255,192,0) at 2/3, white at 1, linear between (rounded to nearest).
// The square root spreads the small differences (1 to 10 of 255, the rounding of another shading order)
// over a visible part of the ramp while a 255 is still the brightest.
Rgb8 heatColour(int difference);

struct DiffSummary {
  int maxDifference = 0;          // 0..255
  std::size_t pixelsDiffering = 0;
  std::size_t pixels = 0;
};

// The heat map of |image − reference| per pixel (heatColour of the channel maximum). The images must be
// of one size (else Error(InvalidValue)).
Image diffHeatMap(const Image& image, const Image& reference, DiffSummary* summary = nullptr);

struct CompareOptions {
  bool diff = false;            // a row of heat maps under each row: each cell against the grid's first
  RenderOptions render;         // the renderer's settings for every cell
  std::function<void(Scene&)> adjust;  // applied to every variant after its edits (command-line overrides)
  GridStyle style;
};

// `source` rendered once per value of one variation (one row, a column per value) or per pair of values
// of two (rows: the first variation's values, columns: the second's), each cell captioned "key=value" per variation, with a
// heat-map row under each row when `options.diff`, each map of its cell against the grid's first cell,
// captioned "diff max D/255" and "in P% of px" (the largest difference and the share of pixels that
// differ). Every variant is built (and so validated) before the first is rendered, and the
// grid is returned whole, so a bad value costs no rendering and leaves nothing half-done. Throws
// Error(Usage) for no variation, more than two, a variation without values, or cells of different sizes
// with `diff`; the variants' errors as EditableScene::variant throws them.
Image compareScene(const EditableScene& source, const std::vector<Variation>& variations,
                   const CompareOptions& options = {}, std::vector<std::string>* warnings = nullptr);

}  // namespace phong
