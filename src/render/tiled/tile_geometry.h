// The tiled frame's geometry pass: after a tile's visibility, the geometry of each pixel's visible surface
// (phong/render.h's GeometryOutputs) written beside its colours, when the frame wants it.
//
// The tiled frame's own interpolation (the planes of attribute_planes.h) is not the reference's, and the
// geometry must be renderAovs' to the bit: so the triangle comes from this frame's visibility buffer and
// everything else from render/surface_geometry.h, compiled once for the baseline. The setup (binning.h) keeps
// each piece's vertices as the shared setupTriangle emitted them — the reference's own pieces, bit for bit:
// the vertex stage computes the reference's operations (pipeline/vertex_stage.h) and what the setup adds is
// exact or compiled once (clipping) — in a PieceRecord. Each piece that shows in the tile is walked there as
// the reference walks it (GeometryBatch), at the pixels where the visibility buffer holds it: the walk's own
// values, the ones renderAovs has. The ids alone need nothing but each entry's source (its part and its
// triangle).
#pragma once

#include "core/fast_path.h"

#include <cstddef>
#include <cstdint>
#include <vector>

#include "phong/render.h"
#include "render/prepared_scene.h"
#include "render/surface_geometry.h"
#include "render/tiled/binning.h"
#include "render/tiled/tile_shading.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// A worker's buffers for the pass, kept across tiles and frames.
struct GeometryScratch {
  GeometryBatch batch;
  std::vector<std::uint32_t> shown;  // the distinct ids a tile shows, in the order first seen
  std::vector<std::uint32_t> seen;   // an open-addressing set of them (kNoTriangle: a free slot)
};

class TileGeometry {
 public:
  TileGeometry(const PreparedScene& scene, const FrameBins& bins, const GeometryOutputs& out)
      : scene_(scene), bins_(bins), out_(out), surface_(wantsSurface(out)), normal_(!out.normal.empty()) {}

  // The tile of width tw and height th at image pixel (tx, ty): the pixels of `rect` as the
  // visibility buffer `ids` (tile coordinates, kTileSize apart) has them, every other pixel background.
  void write(const std::uint32_t* ids, const TileRect& rect, int tx, int ty, int tw, int th,
             GeometryScratch& scratch) const;
  // The same tile, every pixel of which shows triangle id.
  void writeCovered(std::uint32_t id, int tx, int ty, int tw, int th, GeometryScratch& scratch) const;
  // The same tile, background only.
  void writeBackground(int tx, int ty, int tw, int th) const;

 private:
  // Every pixel of the tile: background, but in `rect` where `ids` (null: none) has a triangle its ids when
  // they are all that is wanted, else (`shown`) nothing: those ids go to shown->shown.
  void writeIds(const std::uint32_t* ids, const TileRect& rect, int tx, int ty, int tw, int th,
                GeometryScratch* shown) const;
  // Adds piece id's pixels of the rectangle [x0, x1) × [y0, y1) (image pixels) that `visible` keeps.
  void add(std::uint32_t id, int x0, int x1, int y0, int y1, const VisiblePixels& visible, GeometryBatch& batch) const;

  const PreparedScene& scene_;
  const FrameBins& bins_;
  const GeometryOutputs& out_;
  bool surface_;  // more than the ids wanted
  bool normal_;
};

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
