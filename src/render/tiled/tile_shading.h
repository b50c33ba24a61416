// The tiled frame's shading stage: after a tile's visibility pass, each visible pixel shaded exactly once,
// row by row in segments of kLanes pixels (one SIMD batch), grouped by material: a segment usually shows one
// material (and often one triangle); where it shows several, each is shaded on its own lanes. A pixel's
// attributes are its triangle's planes (shading_record.h) evaluated at its centre; Phong shading then
// evaluates the model there (light_loops.h), Gouraud and flat take the interpolated colour; the bytes are
// written by pixel_packing.h.
#pragma once

#include "core/fast_path.h"

#include <cstdint>
#include <vector>

#include "phong/image.h"
#include "raster/tiled/tile_raster.h"
#include "render/prepared_scene.h"
#include "render/tiled/binning.h"
#include "render/tiled/lanes.h"
#include "render/tiled/light_loops.h"
#include "render/tiled/shading_record.h"
#include "render/tiled/simd_float.h"
#include "render/tiled/texture_lanes.h"
#include "render/tiled/vertex_phase.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// A rectangle of a tile, in tile coordinates: columns [x0, x1), rows [y0, y1).
struct TileRect {
  int x0, x1, y0, y1;
};

// The pixel centres a batch's lanes are shaded at. A row segment's, (px + l + ½, py + ½): computed where
// they are used, as the shading code always has (with FMA contraction, avx2's bytes depend on how the
// compiler sees the arithmetic: the same code, the same bytes).
struct RowCentres {
  int px, py;
  [[gnu::always_inline]] simd::Float x() const {
    return simd::Float::generate([&](int l) PHONG_SIMD_LAMBDA { return static_cast<float>(px + l) + 0.5f; });
  }
  [[gnu::always_inline]] simd::Float y() const { return simd::Float(static_cast<float>(py) + 0.5f); }
};
// Any pixels' (multisampling's extra shadings, packed from all over a tile).
struct PackedCentres {
  simd::Float cx, cy;
  simd::Float x() const { return cx; }
  simd::Float y() const { return cy; }
};

// A worker's buffers for shadeVisibleSamples, kept across tiles and frames.
struct MultisampleScratch {
  std::vector<std::uint16_t> edges;    // the tile's pixels whose samples differ, y·kTileSize + x
  std::vector<std::uint32_t> sources;  // per edge pixel and sample: the slot of `extra` holding its bytes
  std::vector<std::uint8_t> extra;     // 3 bytes per slot
};

// Phong-shaded batches of points of one material group waiting for the light loop, which takes up to
// kMaxPointBatches of them at once (lighting::evaluateTotals): their P, N, E and where their pixels go.
struct PhongQueue {
  int count = 0;
  std::uint32_t group = 0;
  lighting::Vec3<simd::Float> P[kMaxPointBatches], N[kMaxPointBatches], E[kMaxPointBatches];
  std::uint32_t lanes[kMaxPointBatches];
  std::uint8_t* out[kMaxPointBatches];
};

class TileShader {
 public:
  TileShader(const PreparedScene& scene, const FrameParts& parts, const FrameBins& bins)
      : scene_(scene), parts_(parts), bins_(bins) {}

  // The tile of width tw and height th at image pixel (tx, ty), every pixel of which shows triangle id.
  void shadeCovered(std::uint32_t id, int tx, int ty, int tw, int th, const ImageView& image) const;
  // The visible pixels of `rect` of the tile at (tx, ty) of width tw, as its visibility buffer has them;
  // returns how many were shaded.
  std::uint64_t shadeVisible(const raster::tiled::TileBuffers& tile, const TileRect& rect, int tx, int ty, int tw,
                             const ImageView& image) const;
  // The same for a multisampled tile, one visibility buffer per sample (planes[0 .. samples − 1]), resolved
  // into the image, whose pixels must hold the background (3 bytes) where no triangle is.
  std::uint64_t shadeVisibleSamples(const raster::tiled::TileBuffers* const* planes, int samples, const TileRect& rect,
                                    int tx, int ty, int tw, const ImageView& image, const std::uint8_t* background,
                                    MultisampleScratch& scratch) const;

 private:
  // At: RowCentres or PackedCentres.
  // uv: for a textured set (required there), the lanes' texture coordinates and their derivatives.
  template <const AttributeSet& Set, class At>
  void interpolate(const std::uint32_t* ids, std::uint32_t lanes, const At& at, simd::Float* out,
                   UvLanes* uv = nullptr) const;
  // queue: Phong shading's batches wait there for the light loop (flush: its pixels are written);
  // without one they are shaded at once.
  template <class At>
  void shadeLanes(std::uint32_t group, const std::uint32_t* ids, std::uint32_t lanes, const At& at,
                  std::uint8_t* out, PhongQueue* queue = nullptr) const;
  void flush(PhongQueue& queue) const;
  // A material group's shading context and light loop (even groups the parts' fronts, odd their backs).
  const ShadeContext& contextOf(std::uint32_t group) const {
    return (group & 1) ? parts_.backs[group / 2] : parts_.fronts[group / 2];
  }
  TotalFn totalOf(std::uint32_t group) const {
    return ((group & 1) ? parts_.backTotals : parts_.frontTotals)[group / 2];
  }
  template <class At>
  void phongPoints(const ShadeContext& ctx, const std::uint32_t* ids, std::uint32_t lanes, const At& at,
                   lighting::Vec3<simd::Float>& P, lighting::Vec3<simd::Float>& N,
                   lighting::Vec3<simd::Float>& E, const float* rowBase = nullptr) const;
  template <class At>
  void shadeTexturedLanes(std::uint32_t group, const std::uint32_t* ids, std::uint32_t lanes, const At& at,
                          std::uint8_t* out) const;
  // The maps' texels at the lanes' (u, v) (interpolate's): ke, ka, kd, ks.
  void sampleLanes(const texture::MaterialMaps& maps, const UvLanes& uv, lighting::Vec3<simd::Float> (&k)[4]) const;
  template <class At>
  void shadeMixedSegment(const std::uint32_t* ids, int n, const At& at, std::uint8_t* out, PhongQueue* queue) const;
  template <class At>
  std::uint32_t shadeSegment(const std::uint32_t* ids, int n, const At& at, std::uint8_t* out,
                             PhongQueue* queue = nullptr) const;

  const PreparedScene& scene_;
  const FrameParts& parts_;
  const FrameBins& bins_;
};

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
