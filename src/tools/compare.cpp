// Comparison grids (include/phong/compare.h): parsing `--vary` values, laying out captioned cells,
// difference heat maps, and the whole `phong compare` run.
#include "phong/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "io/json_text.h"
#include "phong/error.h"
#include "tools/bitmap_font.h"

namespace phong {
namespace {

// ---- captions -----------------------------------------------------------------------------------------

bool isBreakAfter(char c) { return c == '.' || c == ',' || c == '=' || c == '-' || c == ' ' || c == ']'; }

// `line` cut into pieces of at most `maxChars` characters, each cut after the last break character of the
// piece when one is in its second half (so `materials.plastic.shininess=64` breaks at a dot, not inside
// a word), else at maxChars.
std::vector<std::string> wrapLine(std::string_view line, std::size_t maxChars) {
  maxChars = std::max<std::size_t>(maxChars, 1);
  std::vector<std::string> out;
  while (line.size() > maxChars) {
    std::size_t cut = maxChars;
    for (std::size_t k = maxChars; k > maxChars / 2; --k)
      if (isBreakAfter(line[k - 1])) {
        cut = k;
        break;
      }
    out.emplace_back(line.substr(0, cut));
    line.remove_prefix(cut);
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
  }
  if (!line.empty() || out.empty()) out.emplace_back(line);
  return out;
}

std::vector<std::string> wrapCaption(const std::vector<std::string>& lines, int width, const GridStyle& style) {
  const int glyph = font::kGlyphSize * style.textScale;
  const std::size_t maxChars = static_cast<std::size_t>(std::max(1, (width - 2 * style.padding) / glyph));
  std::vector<std::string> out;
  for (const std::string& line : lines)
    for (std::string& piece : wrapLine(line, maxChars)) out.push_back(std::move(piece));
  return out;
}

void fill(Image& image, int x0, int y0, int w, int h, const Rgb8& colour) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = colour[0];
      p[1] = colour[1];
      p[2] = colour[2];
    }
}

void blit(Image& dst, int x0, int y0, const Image& src) {
  const std::size_t rowBytes = static_cast<std::size_t>(src.width) * 3;
  for (int y = 0; y < src.height; ++y) std::copy_n(src.pixel(0, y), rowBytes, dst.pixel(x0, y0 + y));
}

// ---- the compare run ----------------------------------------------------------------------------------

std::string percent(std::size_t part, std::size_t whole) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%", whole ? 100.0 * static_cast<double>(part) / whole : 0.0);
  return text;
}

}  // namespace

Variation parseVariation(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return Error(ErrorCode::Usage, "", "", "--vary '" + text + "': " + why + " (expected KEY=V1,V2,...)");
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw bad("no '='");
  Variation v;
  v.key = text.substr(0, eq);
  if (v.key.empty()) throw bad("empty key");
  // Commas inside [...], {...} or "..." belong to a value.
  std::string value;
  io::JsonScanner scan;
  for (std::size_t i = eq + 1; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ',';
    if (i == text.size() || (c == ',' && scan.depth == 0 && !scan.inString)) {
      if (value.empty()) throw bad(v.values.empty() && i == text.size() ? "no values" : "an empty value");
      v.values.push_back(std::move(value));
      value.clear();
      continue;
    }
    scan.feed(c);
    value += c;
  }
  return v;
}

int captionHeight(int lines, const GridStyle& style) {
  return style.padding + lines * (font::kGlyphSize * style.textScale + style.padding);
}

Image composeGrid(const std::vector<std::vector<GridCell>>& rows, const GridStyle& style) {
  // Step 1: column widths, row heights and the wrapped captions.
  std::size_t columns = 0;
  for (const auto& row : rows) columns = std::max(columns, row.size());
  std::vector<int> columnWidth(columns, 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (row[c].image.width <= 0 || row[c].image.height <= 0)
        throw Error(ErrorCode::InvalidValue, "", "", "a grid cell has no pixels");
      columnWidth[c] = std::max(columnWidth[c], row[c].image.width);
    }
  std::vector<std::vector<std::vector<std::string>>> captions(rows.size());
  std::vector<int> imageHeight(rows.size(), 0), bandHeight(rows.size(), 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int lines = 0;
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      captions[r].push_back(wrapCaption(rows[r][c].caption, columnWidth[c], style));
      lines = std::max(lines, static_cast<int>(captions[r].back().size()));
      imageHeight[r] = std::max(imageHeight[r], rows[r][c].image.height);
    }
    bandHeight[r] = captionHeight(lines, style);
  }

  std::int64_t width = style.border, height = style.border;
  for (int w : columnWidth) width += w + style.border;
  for (std::size_t r = 0; r < rows.size(); ++r) height += imageHeight[r] + bandHeight[r] + style.border;
  if (width * height > kMaxGridPixels || width > 1 << 30 || height > 1 << 30)
    throw Error(ErrorCode::InvalidValue, "", "",
                "the grid would be " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels, more than the limit of " + std::to_string(kMaxGridPixels) +
                    " (make the cells smaller, e.g. with --width and --height)");

  // Step 2: the background, then each cell's image and caption.
  Image grid;
  grid.resize(static_cast<int>(width), static_cast<int>(height));
  fill(grid, 0, 0, grid.width, grid.height, style.background);
  const int lineStep = font::kGlyphSize * style.textScale + style.padding;
  int y = style.border;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int x = style.border;
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      blit(grid, x, y, rows[r][c].image);
      const int captionTop = y + imageHeight[r] + style.padding;
      for (std::size_t l = 0; l < captions[r][c].size(); ++l)
        font::drawText(grid, x + style.padding, captionTop + static_cast<int>(l) * lineStep, captions[r][c][l],
                       style.text, style.textScale);
      x += columnWidth[c] + style.border;
    }
    y += imageHeight[r] + bandHeight[r] + style.border;
  }
  return grid;
}

Rgb8 heatColour(int difference) {
  if (difference <= 0) return {0, 0, 0};
  struct Stop {
    double t;
    double rgb[3];
  };
  static constexpr Stop kRamp[] = {{0.0, {0, 0, 192}},
                                   {1.0 / 3.0, {224, 0, 128}},
                                   {2.0 / 3.0, {255, 192, 0}},
                                   {1.0, {255, 255, 255}}};
  const double t = std::sqrt(std::min(difference, 255) / 255.0);
  std::size_t i = 0;
  while (i + 2 < std::size(kRamp) && t > kRamp[i + 1].t) ++i;
  const Stop& a = kRamp[i];
  const Stop& b = kRamp[i + 1];
  const double s = (t - a.t) / (b.t - a.t);
  Rgb8 out;
  for (int k = 0; k < 3; ++k)
    out[k] = static_cast<std::uint8_t>(std::lround(a.rgb[k] + s * (b.rgb[k] - a.rgb[k])));
  return out;
}

Image diffHeatMap(const Image& image, const Image& reference, DiffSummary* summary) {
  if (image.width != reference.width || image.height != reference.height)
    throw Error(ErrorCode::InvalidValue, "", "",
                "cannot compare a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                    " image with a " + std::to_string(reference.width) + "x" +
                    std::to_string(reference.height) + " one");
  Image heat;
  heat.resize(image.width, image.height);
  DiffSummary s;
  s.pixels = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t i = 0; i < s.pixels; ++i) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(image.rgb[3 * i + k] - reference.rgb[3 * i + k]));
    const Rgb8 colour = heatColour(d);
    std::copy(colour.begin(), colour.end(), heat.rgb.begin() + 3 * i);
    s.maxDifference = std::max(s.maxDifference, d);
    s.pixelsDiffering += d > 0;
  }
  if (summary) *summary = s;
  return heat;
}

Image compareScene(const EditableScene& source, const std::vector<Variation>& variations,
                   const CompareOptions& options, std::vector<std::string>* warnings) {
  if (variations.empty() || variations.size() > 2)
    throw Error(ErrorCode::Usage, "", "",
                "expected one or two variations (rows, or rows x columns), got " +
                    std::to_string(variations.size()));
  for (const Variation& v : variations)
    if (v.values.empty()) throw Error(ErrorCode::Usage, "", "", "--vary " + v.key + ": no values");

  // Step 1: every variant, so that a bad key or value is reported before anything is rendered.
  // One variation is one row; with two, the first gives the rows and the second the columns.
  const Variation* rowsVary = variations.size() > 1 ? &variations[0] : nullptr;
  const Variation& columnsVary = variations.back();
  const std::size_t rows = rowsVary ? rowsVary->values.size() : 1, columns = columnsVary.values.size();
  struct Variant {
    Scene scene;
    std::vector<std::string> caption;
  };
  std::vector<Variant> variants;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c) {
      std::vector<SceneEdit> edits;
      if (rowsVary) edits.push_back({rowsVary->key, rowsVary->values[r]});
      edits.push_back({columnsVary.key, columnsVary.values[c]});
      Variant v{source.variant(edits), {}};
      if (options.adjust) options.adjust(v.scene);
      for (const SceneEdit& e : edits) v.caption.push_back(e.key + "=" + e.value);
      variants.push_back(std::move(v));
    }
  if (options.diff)
    for (const Variant& v : variants)
      if (v.scene.image.width != variants[0].scene.image.width ||
          v.scene.image.height != variants[0].scene.image.height)
        throw Error(ErrorCode::Usage, "", "",
                    "--diff needs cells of one size, but they are " + std::to_string(variants[0].scene.image.width) +
                        "x" + std::to_string(variants[0].scene.image.height) + " and " +
                        std::to_string(v.scene.image.width) + "x" + std::to_string(v.scene.image.height));
  if (warnings) *warnings = variants[0].scene.warnings;

  // Step 2: render them all with one renderer (its threads and buffers are kept across scenes).
  Renderer renderer(variants[0].scene, options.render);
  std::vector<std::vector<GridCell>> grid;
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<GridCell> row;
    for (std::size_t c = 0; c < columns; ++c) {
      Variant& v = variants[r * columns + c];
      if (r + c > 0) renderer.setScene(v.scene);
      row.push_back(GridCell{renderer.render(), std::move(v.caption)});
    }
    grid.push_back(std::move(row));
  }

  // Step 3: the heat-map rows, each under its row.
  if (options.diff) {
    const Image reference = grid[0][0].image;
    std::vector<std::vector<GridCell>> withDiffs;
    for (auto& row : grid) {
      std::vector<GridCell> heat;
      for (const GridCell& cell : row) {
        DiffSummary s;
        Image map = diffHeatMap(cell.image, reference, &s);
        heat.push_back(GridCell{std::move(map),
                                {"diff max " + std::to_string(s.maxDifference) + "/255",
                                 "in " + percent(s.pixelsDiffering, s.pixels) + " of px"}});
      }
      withDiffs.push_back(std::move(row));
      withDiffs.push_back(std::move(heat));
    }
    grid = std::move(withDiffs);
  }
  return composeGrid(grid, options.style);
}

}  // namespace phong
