// The fast frame: sort-middle tiled rendering on a persistent thread pool, with deferred SIMD shading. The
// frame's stages, each in its own file:
//
//   1. vertex stage      parallel over blocks of vertices                                (vertex_phase.h)
//   2. setup + binning   parallel over fixed chunks of triangles, in submission order: the shared triangle
//                        setup, then a raster record, a shading record and one bin entry per 64×64 tile
//                        the triangle can cover                                           (binning.h)
//   3. per tile          parallel over tiles (here): every binned triangle, chunk by chunk in submission
//                        order, into the tile's visibility buffer (depth + triangle id;
//                        raster/tiled/tile_raster.h); then each visible pixel is shaded exactly once, 16
//                        (or 8, 4, 1) pixels per SIMD batch grouped by material, whatever the overdraw and
//                        however small the triangles                                     (tile_shading.h);
//                        then, when the frame's geometry is wanted (phong/render.h's GeometryOutputs),
//                        the tile's                                                      (tile_geometry.h)
//
// Every result depends only on the submission order, never on which thread did what, so the image is
// identical for any number of threads. All buffers are kept across frames: after the first frame nothing
// is allocated.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>

#include "core/thread_pool.h"
#include "raster/sample_pattern.h"
#include "raster/tiled/tile_raster.h"
#include "render/frame.h"
#include "render/tiled/binning.h"
#include "render/tiled/lanes.h"
#include "render/tiled/pixel_packing.h"
#include "render/tiled/shading_record.h"
#include "render/tiled/tile_geometry.h"
#include "render/tiled/tile_shading.h"
#include "render/tiled/vertex_phase.h"

namespace phong::render {

namespace {

using raster::tiled::kTileSize;
using raster::tiled::TileBuffers;
using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// Worker scratch is written concurrently by different threads: each on its own cache lines.
struct alignas(64) WorkerScratch {
  TileBuffers tile;
  std::vector<TileBuffers> moreSamples;  // multisampled: the visibility buffers of samples 1 .. n − 1
  MultisampleScratch multisample;
  TileBuffers* planes[raster::kMaxSamples] = {};  // &tile, then moreSamples'
  // Frames with geometry (tile_geometry.h): the pass's buffers, and when multisampled the visibility at the
  // pixel centres (the geometry is the one-sample frame's). Allocated by the first such frame.
  std::unique_ptr<GeometryScratch> geometry;
  std::unique_ptr<TileBuffers> centres;
  std::uint64_t fragments = 0, shaded = 0, oneTriangleTiles = 0;
  Clock::duration shading{}, geometryPass{};  // in the tiles' shading loops and geometry passes (two clock reads each)
};

// What a tile's bins hold: how many triangles, the last one's id, and the rectangle they can cover (tile
// coordinates).
struct TileContents {
  std::size_t binned = 0;
  std::uint32_t lastId = 0;
  TileRect bounds;
};

class TiledFrame final : public FrameRenderer {
 public:
  explicit TiledFrame(int threads) : pool_(threads), scratch_(pool_.size()) {}

  void render(const PreparedScene& scene, const ImageView& image, RenderStats& stats,
              const GeometryOutputs& geometry) override {
    grid_.width = scene.image.width;
    grid_.height = scene.image.height;
    grid_.tilesX = (grid_.width + kTileSize - 1) / kTileSize;
    grid_.tilesY = (grid_.height + kTileSize - 1) / kTileSize;
    samples_ = scene.settings.samples;
    pattern_ = raster::samplePattern(samples_);
    grid_.reach = raster::sampleReach(samples_);
    for (WorkerScratch& s : scratch_) {
      s.moreSamples.resize(static_cast<std::size_t>(samples_ - 1));
      for (int k = 0; k < samples_; ++k) s.planes[k] = &plane(s, k);
    }
    std::uint8_t background[3];
    for (int i = 0; i < 3; ++i) background[i] = lighting::quantize(scene.image.background[i]);
    for (int x = 0; x < kTileSize; ++x) std::memcpy(backgroundRow_ + 3 * x, background, 3);

    const auto t0 = Clock::now();
    parts_.prepare(scene);
    vertexTasks(parts_, vertexTasks_);
    pool_.run(vertexTasks_.size(), [&](std::size_t task, int) {
      runVertexTask(scene, vertexTasks_[task], grid_.width, grid_.height, parts_);
    });
    const auto t1 = Clock::now();
    bins_.recordFloats = kColorRecordFloats;
    for (const PreparedPart& part : scene.parts)
      if (part.shading == Shading::Phong) bins_.recordFloats = std::max<std::size_t>(bins_.recordFloats, kMaxRecordFloats);
    for (const PreparedPart& part : scene.parts)
      if (part.textured()) bins_.recordFloats = kTexturedRecordFloats;
    const bool withGeometry = !geometry.empty();
    bins_.geometry = {withGeometry, wantsSurface(geometry) ? PieceRecord::floats(!geometry.normal.empty()) : 0,
                      !geometry.normal.empty()};
    pool_.run(planChunks(parts_.triangles(), bins_), [&](std::size_t c, int) {
      setupChunk(scene, parts_, grid_, bins_.recordFloats, bins_.geometry, bins_.chunks[c]);
    });
    bins_.oneGroup = onlyGroup(bins_);
    const auto t2 = Clock::now();
    for (WorkerScratch& s : scratch_) {
      s.fragments = s.shaded = s.oneTriangleTiles = 0;
      s.shading = s.geometryPass = {};
      if (withGeometry && !s.geometry) s.geometry = std::make_unique<GeometryScratch>();
      if (withGeometry && samples_ > 1 && !s.centres) s.centres = std::make_unique<TileBuffers>();
    }
    // Tiles are handed out column by column: the two threads then mostly work on tiles one above the
    // other, whose image rows share no cache line (side by side, a row's first and last line can be both
    // tiles'; 1%).
    const TileShader shader(scene, parts_, bins_);
    const TileGeometry tileGeometry(scene, bins_, geometry);
    pool_.run(grid_.tiles(), [&](std::size_t task, int worker) {
      drawTile(shader, withGeometry ? &tileGeometry : nullptr, image,
               (task % grid_.tilesY) * grid_.tilesX + task / grid_.tilesY, scratch_[worker]);
    });
    const auto t3 = Clock::now();
    addStats(stats, t0, t1, t2, t3);
  }

 private:
  // ---- 3. tiles ---------------------------------------------------------------------------------------

  TileContents contents(std::size_t tile, int tx, int ty, int tw, int th) const {
    TileContents c;
    c.bounds = {tw, 0, th, 0};
    for (std::size_t k = 0; k < bins_.count; ++k) {
      const Chunk& chunk = bins_.chunks[k];
      if (chunk.binOffsets[tile + 1] == chunk.binOffsets[tile]) continue;
      c.binned += chunk.binOffsets[tile + 1] - chunk.binOffsets[tile];
      c.lastId = static_cast<std::uint32_t>(k) << kLocalBits | chunk.binTriangles[chunk.binOffsets[tile + 1] - 1];
      for (std::uint32_t b = chunk.binOffsets[tile]; b < chunk.binOffsets[tile + 1]; ++b) {
        const raster::tiled::RasterTriangle& t = chunk.tris[chunk.binTriangles[b]];
        c.bounds.x0 = std::min(c.bounds.x0, t.minX - tx);
        c.bounds.x1 = std::max(c.bounds.x1, t.maxX - tx + 1);
        c.bounds.y0 = std::min(c.bounds.y0, t.minY - ty);
        c.bounds.y1 = std::max(c.bounds.y1, t.maxY - ty + 1);
      }
    }
    return c;
  }

  void fillBackground(const ImageView& image, int tx, int ty, int tw, int th) const {
    for (int y = 0; y < th; ++y) {  // shading overwrites what it covers
      // The first write of these image lines this frame: asked for two rows ahead (torus: 2%).
      if (y + 2 < th) prefetchForWriting(image.pixel(tx, ty + y + 2), 3 * tw);
      // A whole row as a constant-size copy, which the compiler inlines (three vector stores, not a call).
      if (tw == kTileSize)
        std::memcpy(image.pixel(tx, ty + y), backgroundRow_, sizeof backgroundRow_);
      else
        std::memcpy(image.pixel(tx, ty + y), backgroundRow_, 3 * static_cast<std::size_t>(tw));
    }
  }

  // Visibility: every triangle binned in the tile, in submission order, into s.tile.
  void rasterizeBins(std::size_t tile, int tx, int ty, WorkerScratch& s) const {
    for (std::size_t c = 0; c < bins_.count; ++c) {
      const Chunk& chunk = bins_.chunks[c];
      for (std::uint32_t b = chunk.binOffsets[tile]; b < chunk.binOffsets[tile + 1]; ++b) {
        const std::uint32_t local = chunk.binTriangles[b];
        // The shading pass reads the records of the tile's triangles: fetch them now (they were written by
        // the setup, usually long evicted to memory), not one cache miss per segment later.
        const char* r = reinterpret_cast<const char*>(&chunk.records[local * bins_.recordFloats]);
        __builtin_prefetch(r);
        if (bins_.recordFloats > kColorRecordFloats) __builtin_prefetch(r + 64);
        if (bins_.recordFloats > 32) __builtin_prefetch(r + 128);
        const std::uint32_t id = static_cast<std::uint32_t>(c) << kLocalBits | local;
        if (bins_.geometry.pieceFloats) {  // and the geometry pass reads its piece's (half of a 512² bunny's pass)
          const char* g = reinterpret_cast<const char*>(bins_.piece(id));
          __builtin_prefetch(g);
          __builtin_prefetch(g + sizeof(float) * static_cast<std::size_t>(bins_.geometry.pieceFloats) - 1);
        }
        if (samples_ == 1) {
          s.fragments += raster::tiled::rasterizeInTile(chunk.tris[local], id, tx, ty, s.tile);
          continue;
        }
        s.fragments += raster::tiled::rasterizeSamplesInTile(chunk.tris[local], id, tx, ty, s.planes, pattern_);
      }
    }
  }

  // Multisampled frames with geometry: every triangle binned in the tile into s.centres at the pixel
  // centres, as a one-sample frame's visibility pass.
  void rasterizeCentres(std::size_t tile, int tx, int ty, WorkerScratch& s) const {
    for (std::size_t c = 0; c < bins_.count; ++c) {
      const Chunk& chunk = bins_.chunks[c];
      for (std::uint32_t b = chunk.binOffsets[tile]; b < chunk.binOffsets[tile + 1]; ++b) {
        const std::uint32_t local = chunk.binTriangles[b];
        raster::tiled::rasterizeInTile(chunk.tris[local], static_cast<std::uint32_t>(c) << kLocalBits | local, tx, ty,
                                       *s.centres);
      }
    }
  }

  // The tile's geometry (tile_geometry.h), after its colours.
  void writeGeometry(const TileGeometry& g, std::size_t tile, const TileRect& r, int tx, int ty, int tw, int th,
                     WorkerScratch& s) const {
    const auto start = Clock::now();
    if (r.x0 >= r.x1 || r.y0 >= r.y1) {
      g.writeBackground(tx, ty, tw, th);
    } else if (samples_ == 1) {
      g.write(s.tile.id, r, tx, ty, tw, th, *s.geometry);
    } else {
      s.centres->clear(r.x0, r.x1, r.y0, r.y1);
      rasterizeCentres(tile, tx, ty, s);
      g.write(s.centres->id, r, tx, ty, tw, th, *s.geometry);
    }
    s.geometryPass += Clock::now() - start;
  }

  void drawTile(const TileShader& shader, const TileGeometry* geometry, const ImageView& image, std::size_t tile,
                WorkerScratch& s) const {
    const int tx = static_cast<int>(tile % grid_.tilesX) * kTileSize, ty = static_cast<int>(tile / grid_.tilesX) * kTileSize;
    const int tw = std::min(kTileSize, grid_.width - tx), th = std::min(kTileSize, grid_.height - ty);
    const TileContents c = contents(tile, tx, ty, tw, th);
    // One triangle over the whole tile (large triangles: floors, walls, a full-screen pass): every pixel
    // shows it, nothing to clear, rasterize or depth-test.
    if (c.binned == 1 &&
        raster::tiled::coversRectangle(bins_.triangle(c.lastId), tx, ty, tx + tw - 1, ty + th - 1, grid_.reach)) {
      const auto shadingStart = Clock::now();
      shader.shadeCovered(c.lastId, tx, ty, tw, th, image);
      s.shading += Clock::now() - shadingStart;
      s.fragments += static_cast<std::uint64_t>(tw) * th * samples_;
      s.shaded += static_cast<std::uint64_t>(tw) * th;
      ++s.oneTriangleTiles;
      if (geometry) {  // covered at every sample, so at every centre
        const auto start = Clock::now();
        geometry->writeCovered(c.lastId, tx, ty, tw, th, *s.geometry);
        s.geometryPass += Clock::now() - start;
      }
      return;
    }
    // Only the rectangle the tile's triangles can cover (columns widened to whole shading segments) is
    // cleared, rasterized and shaded; the rest of the tile is background.
    const TileRect r{std::max(c.bounds.x0, 0) / kLanes * kLanes,
                     std::min((std::min(c.bounds.x1, tw) + kLanes - 1) / kLanes * kLanes, kTileSize),
                     std::max(c.bounds.y0, 0), std::min(c.bounds.y1, th)};
    fillBackground(image, tx, ty, tw, th);
    if (r.x0 >= r.x1 || r.y0 >= r.y1) {
      if (geometry) writeGeometry(*geometry, tile, r, tx, ty, tw, th, s);  // background
      return;
    }
    for (int k = 0; k < samples_; ++k) plane(s, k).clear(r.x0, r.x1, r.y0, r.y1);
    rasterizeBins(tile, tx, ty, s);
    const auto shadingStart = Clock::now();
    if (samples_ == 1) {
      s.shaded += shader.shadeVisible(s.tile, r, tx, ty, tw, image);
    } else {
      s.shaded += shader.shadeVisibleSamples(s.planes, samples_, r, tx, ty, tw, image, backgroundRow_, s.multisample);
    }
    s.shading += Clock::now() - shadingStart;
    if (geometry) writeGeometry(*geometry, tile, r, tx, ty, tw, th, s);
  }

  void addStats(RenderStats& stats, Clock::time_point t0, Clock::time_point t1, Clock::time_point t2,
                Clock::time_point t3) const {
    stats.tiled.msVertex = msBetween(t0, t1);
    stats.tiled.msSetup = msBetween(t1, t2);
    stats.tiled.msTiles = msBetween(t2, t3);
    for (std::size_t c = 0; c < bins_.count; ++c) addSetupStats(bins_.chunks[c].stats, stats);
    stats.tiled.msShadingAllThreads = stats.tiled.msGeometryAllThreads = 0;
    for (const WorkerScratch& s : scratch_) {
      stats.tiled.msGeometryAllThreads += std::chrono::duration<double, std::milli>(s.geometryPass).count();
      stats.fragments += s.fragments;
      stats.pixelsShaded += s.shaded;
      stats.tiled.tilesOneTriangle += s.oneTriangleTiles;
      stats.tiled.msShadingAllThreads += std::chrono::duration<double, std::milli>(s.shading).count();
    }
  }

  static TileBuffers& plane(WorkerScratch& s, int sample) { return sample == 0 ? s.tile : s.moreSamples[sample - 1]; }

  ThreadPool pool_;
  std::vector<WorkerScratch> scratch_;
  int samples_ = 1;
  std::span<const raster::SampleOffset> pattern_;
  TileGrid grid_;
  std::uint8_t backgroundRow_[3 * kTileSize] = {};
  FrameParts parts_;
  std::vector<VertexTask> vertexTasks_;
  FrameBins bins_;
};

}  // namespace

namespace PHONG_SIMD_NAMESPACE {
std::unique_ptr<FrameRenderer> makeTiledRenderer(int threads) { return std::make_unique<TiledFrame>(threads); }
}  // namespace PHONG_SIMD_NAMESPACE

}  // namespace phong::render
