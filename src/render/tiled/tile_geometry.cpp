// The tiled frame's geometry pass (tile_geometry.h).
#include "render/tiled/tile_geometry.h"

#include <algorithm>

#include "raster/tiled/tile_raster.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

using raster::tiled::kNoTriangle;
using raster::tiled::kTileSize;

namespace {

// The set of a tile's ids: at most one per pixel, in a table of twice that many slots.
constexpr std::size_t kSeenSlots = 2 * kTileSize * kTileSize;

// Adds id to the set (and to `shown`) unless it is there.
void see(std::uint32_t id, GeometryScratch& s) {
  for (std::size_t slot = (id * 2654435761u) % kSeenSlots;; slot = (slot + 1) % kSeenSlots) {
    if (s.seen[slot] == id) return;
    if (s.seen[slot] != kNoTriangle) continue;
    s.seen[slot] = id;
    s.shown.push_back(id);
    return;
  }
}

}  // namespace

void TileGeometry::add(std::uint32_t id, int x0, int x1, int y0, int y1, const VisiblePixels& visible,
                       GeometryBatch& batch) const {
  const raster::tiled::RasterTriangle& t = bins_.triangle(id);
  batch.add(scene_.parts[bins_.group(id) / 2], bins_.sourceTriangle(id), t.X, t.Y, bins_.piece(id), x0, x1, y0, y1,
            visible);
}

void TileGeometry::writeIds(const std::uint32_t* ids, const TileRect& rect, int tx, int ty, int tw, int th,
                            GeometryScratch* shown) const {
  const std::size_t width = static_cast<std::size_t>(scene_.image.width);
  const int x1 = std::min(rect.x1, tw);  // rect's columns are whole shading segments; the rest is not cleared
  std::uint32_t last = kNoTriangle;
  SurfaceGeometry named;  // the ids of `last`, as surfaceGeometry names them
  for (int y = 0; y < th; ++y) {
    const std::size_t row = static_cast<std::size_t>(ty + y) * width + static_cast<std::size_t>(tx);
    render::writeBackground(out_, row, static_cast<std::size_t>(tw));  // a row at once; covered pixels next
    if (!ids || y < rect.y0 || y >= rect.y1) continue;
    for (int x = rect.x0; x < x1; ++x) {
      const std::uint32_t id = ids[y * kTileSize + x];
      if (id == kNoTriangle) continue;
      if (shown) {  // the pieces' walks write these pixels
        if (id != last) see(id, *shown);
        last = id;
        continue;
      }
      if (id != last) {
        last = id;
        const PreparedPart& part = scene_.parts[bins_.group(id) / 2];
        named.objectId = static_cast<std::uint32_t>(part.object);
        named.triangleId = part.firstTriangle + bins_.sourceTriangle(id);
      }
      writeGeometry(out_, row + static_cast<std::size_t>(x), named);
    }
  }
}

void TileGeometry::write(const std::uint32_t* ids, const TileRect& rect, int tx, int ty, int tw, int th,
                         GeometryScratch& scratch) const {
  if (!surface_) return writeIds(ids, rect, tx, ty, tw, th, nullptr);
  if (scratch.seen.size() != kSeenSlots) scratch.seen.assign(kSeenSlots, kNoTriangle);
  scratch.shown.clear();
  writeIds(ids, rect, tx, ty, tw, th, &scratch);
  // Each piece the tile shows: the reference's walk over its box (in the tile's rectangle), where it shows.
  const int x1 = std::min(rect.x1, tw);
  scratch.batch.begin(scene_, out_, normal_);
  for (const std::uint32_t id : scratch.shown) {
    const raster::tiled::RasterTriangle& t = bins_.triangle(id);
    const int bx0 = std::max(t.minX - tx, rect.x0), bx1 = std::min(t.maxX - tx + 1, x1);
    const int by0 = std::max(t.minY - ty, rect.y0), by1 = std::min(t.maxY - ty + 1, rect.y1);
    add(id, tx + bx0, tx + bx1, ty + by0, ty + by1, {ids, kTileSize, tx, ty, id}, scratch.batch);
  }
  scratch.batch.finish();
  for (const std::uint32_t id : scratch.shown)  // empty the set again: as many steps as it holds
    for (std::size_t slot = (id * 2654435761u) % kSeenSlots;; slot = (slot + 1) % kSeenSlots)
      if (scratch.seen[slot] == id) {
        scratch.seen[slot] = kNoTriangle;
        break;
      }
}

void TileGeometry::writeCovered(std::uint32_t id, int tx, int ty, int tw, int th, GeometryScratch& scratch) const {
  if (!surface_) {  // every pixel: the ids of id
    const PreparedPart& part = scene_.parts[bins_.group(id) / 2];
    SurfaceGeometry named;
    named.objectId = static_cast<std::uint32_t>(part.object);
    named.triangleId = part.firstTriangle + bins_.sourceTriangle(id);
    const std::size_t width = static_cast<std::size_t>(scene_.image.width);
    for (int y = 0; y < th; ++y)
      for (int x = 0; x < tw; ++x)
        writeGeometry(out_, static_cast<std::size_t>(ty + y) * width + static_cast<std::size_t>(tx + x), named);
    return;
  }
  scratch.batch.begin(scene_, out_, normal_);
  add(id, tx, tx + tw, ty, ty + th, {}, scratch.batch);  // covered: every pixel shows it
  scratch.batch.finish();
}

void TileGeometry::writeBackground(int tx, int ty, int tw, int th) const {
  writeIds(nullptr, {}, tx, ty, tw, th, nullptr);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
