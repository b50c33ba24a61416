// The fast frame: sort-middle tiled rendering on a persistent thread pool, with deferred SIMD shading.
//
//   1. vertex stage      parallel over blocks of vertices                        (render/triangle_setup.h)
//   2. setup + binning   parallel over fixed chunks of triangles, in submission order: the shared triangle
//                        setup (culling, flat colour, clipping, snapping), then a raster record, a shading
//                        record (attribute planes) and one bin entry per 64×64 tile the bounding box touches
//   3. per tile          parallel over tiles: every binned triangle, chunk by chunk in submission order,
//                        into the tile's visibility buffer (depth + triangle id; raster/tiled/tile_raster.h);
//                        then each visible pixel is shaded exactly once, 16 (or 8, 4) pixels per SIMD batch
//                        grouped by material, whatever the overdraw and however small the triangles
//
// Every result depends only on the submission order, never on which thread did what, so the image is
// identical for any number of threads. All buffers are kept across frames: after the first frame nothing
// is allocated.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "core/thread_pool.h"
#include "pipeline/vertex_batch.h"
#include "raster/tiled/tile_raster.h"
#include "render/attribute_planes.h"
#include "render/frame.h"
#include "render/light_loops.h"
#include "render/simd_float.h"
#include "render/triangle_cull.h"
#include "render/triangle_setup.h"

namespace phong::render {

namespace {

using raster::tiled::kNoTriangle;
using raster::tiled::kTileSize;
using raster::tiled::RasterTriangle;
using raster::tiled::TileBuffers;
using simd::Float;
using V3 = lighting::Vec3<Float>;
// Pixels of a shading segment, and vertices or triangles of a lighting batch: one SIMD batch.
constexpr int kLanes = Float::kLanes;

// A triangle's shading data: screen-space planes value + d/dx·(x − xRef) + d/dy·(y − yRef) of 1/w and of
// each attribute divided by w (perspective), or of 1 and the attributes themselves (screen interpolation),
// so that a pixel's attribute is plane(attribute)/plane(1/w) at its centre (Heckbert and Moreton 1991).
enum RecordField : int {
  kXRef = 0,
  kYRef = 1,
  kW = 2,            // 3 floats: the plane of 1/w
  kAttr = 5,         // 6 planes of 3 floats: Phong: pWorld xyz, normalSign·nWorld xyz; Gouraud and flat: colour rgb
  kNGeometric = 23,  // 3 floats: the face's cross product, normalised where it is used (rarely)
  kNormalSign = 26,  // −1 for back faces lit from behind (two-sided), else 1; for the geometric normal
  kRecordFloats = 27,
};

// Records are kRecordFloats floats in a frame with Phong-shaded parts, else only the first kColorRecordFloats
// (xRef, yRef, the 1/w plane and the colour planes: one cache line), so a Gouraud or flat frame moves half
// the memory.
constexpr int kColorRecordFloats = 16;
static_assert(kAttr + 9 <= kColorRecordFloats);

// Triangle ids in the visibility buffer: the chunk in the high bits, the triangle within the chunk below.
constexpr int kLocalBits = 20;
constexpr std::uint32_t kLocalMask = (1u << kLocalBits) - 1;
constexpr std::size_t kMaxPiecesPerTriangle = pipeline::kMaxClipVertices - 2;

// Chunks and worker scratch are written concurrently by different threads, the counters and vector ends
// for every triangle: each on its own cache lines (false sharing made the setup scale 1.2x on 2 threads).
struct alignas(64) Chunk {
  std::size_t begin = 0, end = 0;  // the frame's triangles [begin, end)
  std::size_t count = 0;                     // triangles set up this frame: tris[0, count)
  std::vector<RasterTriangle> tris;          // sized to the largest count so far
  std::vector<float> records;                // a shading record per entry of tris, recordFloats_ apart
  std::vector<std::uint32_t> groups;         // per entry of tris: 2·part + back (pixels are shaded in
                                             // batches of one material); dense, read per pixel
  bool oneGroup = true;                      // every entry of groups is groups[0]
  std::vector<std::uint64_t> bins;           // (tile << 32 | triangle), in submission order
  std::vector<std::uint32_t> binOffsets;     // per tile, into binTriangles
  std::vector<std::uint32_t> binTriangles;   // triangles sorted by tile, stable
  std::vector<glm::vec3> flat;               // flat parts: {front, back} colour per triangle
  SetupStats stats;
};

struct alignas(64) WorkerScratch {
  TileBuffers tile;
  std::uint64_t fragments = 0, shaded = 0, oneTriangleTiles = 0;
  std::chrono::steady_clock::duration shading{};  // in the tiles' shading loops (two clock reads per tile)
};

class TiledFrame final : public FrameRenderer {
 public:
  explicit TiledFrame(int threads) : pool_(threads), scratch_(pool_.size()) {}

  void render(const PreparedScene& scene, const ImageView& image, RenderStats& stats) override {
    width_ = scene.image.width;
    height_ = scene.image.height;
    tilesX_ = (width_ + kTileSize - 1) / kTileSize;
    tilesY_ = (height_ + kTileSize - 1) / kTileSize;
    const std::size_t tiles = static_cast<std::size_t>(tilesX_) * tilesY_;
    for (int i = 0; i < 3; ++i) background_[i] = lighting::quantize(scene.image.background[i]);
    for (int x = 0; x < kTileSize; ++x) std::memcpy(backgroundRow_ + 3 * x, background_, 3);

    auto t0 = std::chrono::steady_clock::now();
    recordFloats_ = kColorRecordFloats;
    for (const PreparedPart& part : scene.parts)
      if (part.shading == Shading::Phong) recordFloats_ = kRecordFloats;
    prepareParts(scene);
    runVertexStage(scene);
    auto t1 = std::chrono::steady_clock::now();
    runSetup(scene, tiles);
    auto t2 = std::chrono::steady_clock::now();
    for (WorkerScratch& s : scratch_) {
      s.fragments = s.shaded = s.oneTriangleTiles = 0;
      s.shading = {};
    }
    // Tiles are handed out column by column: the two threads then mostly work on tiles one above the
    // other, whose image rows share no cache line (side by side, a row's first and last line can be both
    // tiles'; 1%).
    pool_.run(tiles, [&](std::size_t task, int worker) {
      const std::size_t tile = (task % tilesY_) * tilesX_ + task / tilesY_;
      drawTile(scene, image, tile, scratch_[worker]);
    });
    auto t3 = std::chrono::steady_clock::now();
    stats.tiled.msVertex = std::chrono::duration<double, std::milli>(t1 - t0).count();
    stats.tiled.msSetup = std::chrono::duration<double, std::milli>(t2 - t1).count();
    stats.tiled.msTiles = std::chrono::duration<double, std::milli>(t3 - t2).count();
    for (std::size_t c = 0; c < chunkCount_; ++c) addSetupStats(chunks_[c].stats, stats);
    stats.tiled.msShadingAllThreads = 0;
    for (const WorkerScratch& s : scratch_) {
      stats.fragments += s.fragments;
      stats.pixelsShaded += s.shaded;
      stats.tiled.tilesOneTriangle += s.oneTriangleTiles;
      stats.tiled.msShadingAllThreads += std::chrono::duration<double, std::milli>(s.shading).count();
    }
  }

 private:
  // ---- 1. vertices ------------------------------------------------------------------------------------

  void prepareParts(const PreparedScene& scene) {
    const std::size_t n = scene.parts.size();
    vertices_.resize(n);
    backColors_.resize(n);
    screen_.resize(n);
    inside_.resize(n);
    fronts_.clear();
    backs_.clear();
    frontTotals_.clear();
    backTotals_.clear();
    partStart_.assign(n + 1, 0);
    for (std::size_t p = 0; p < n; ++p) {
      const PreparedPart& part = scene.parts[p];
      const std::size_t vertexCount = part.mesh->positions.size();
      vertices_[p].resize(vertexCount);
      screen_[p].resize(vertexCount);
      inside_[p].resize(vertexCount);
      backColors_[p].resize(part.shading == Shading::Gouraud && scene.settings.twoSided ? vertexCount : 0);
      fronts_.push_back(scene.shadeContext(part, false));
      backs_.push_back(scene.shadeContext(part, true));
      frontTotals_.push_back(totalFor(fronts_.back()));
      backTotals_.push_back(totalFor(backs_.back()));
      partStart_[p + 1] = partStart_[p] + part.mesh->triangleCount();
    }
  }

  void runVertexStage(const PreparedScene& scene) {
    constexpr std::size_t kBlock = 8192;
    vertexTasks_.clear();
    for (std::size_t p = 0; p < scene.parts.size(); ++p)
      for (std::size_t b = 0; b < vertices_[p].size(); b += kBlock)
        vertexTasks_.push_back({p, b, std::min(b + kBlock, vertices_[p].size())});
    pool_.run(vertexTasks_.size(), [&](std::size_t task, int) {
      const VertexTask& t = vertexTasks_[task];
      const PreparedPart& part = scene.parts[t.part];
      std::vector<ClipVertex>& v = vertices_[t.part];
      // Transformed and projected 16 at a time, with the reference's arithmetic (pipeline/vertex_batch.h).
      const std::size_t n = t.end - t.begin;
      pipeline::transformAndProject(pipeline::makeVertexTransform(part.worldFromObject, scene.camera.clipFromWorld),
                                    std::span(part.mesh->positions).subspan(t.begin, n),
                                    std::span(part.normalsObject).subspan(t.begin, n), width_, height_,
                                    pipeline::guardBandFor(width_, height_), std::span(v).subspan(t.begin, n),
                                    std::span(screen_[t.part]).subspan(t.begin, n),
                                    std::span(inside_[t.part]).subspan(t.begin, n));
      if (part.shading == Shading::Gouraud) {
        // The model at every vertex, kLanes vertices at a time (front, and back for two-sided lighting).
        glm::vec3 P[kLanes], N[kLanes], color[kLanes];
        for (std::size_t i = t.begin; i < t.end; i += kLanes) {
          const int n = static_cast<int>(std::min<std::size_t>(kLanes, t.end - i));
          for (int l = 0; l < kLanes; ++l) {
            P[l] = v[i + std::min(l, n - 1)].v.pWorld;
            N[l] = v[i + std::min(l, n - 1)].v.nWorld;
          }
          shadeBatch(fronts_[t.part], frontTotals_[t.part], P, N, 1.0f, color);
          for (int l = 0; l < n; ++l) v[i + l].v.color = color[l];
          if (scene.settings.twoSided) {
            shadeBatch(backs_[t.part], backTotals_[t.part], P, N, -1.0f, color);
            for (int l = 0; l < n; ++l) backColors_[t.part][i + l] = color[l];
          }
        }
      }
    });
  }

  // The model, clamped, at kLanes points with normals sign·N.
  static void shadeBatch(const ShadeContext& ctx, TotalFn total, const glm::vec3* P, const glm::vec3* N, float sign,
                         glm::vec3* out) {
    auto lane = [](const glm::vec3* a, int k) { return Float::generate([&](int l) { return a[l][k]; }); };
    const V3 p(lane(P, 0), lane(P, 1), lane(P, 2));
    const Float s(sign);
    const V3 n(lane(N, 0) * s, lane(N, 1) * s, lane(N, 2) * s);
    const V3 E = ctx.viewer == Viewer::Local ? lighting::normalize(V3::from(ctx.eyeWorld) - p)
                                             : V3::from(ctx.backwardWorld);
    const V3 c = lighting::clampColor(total(ctx, p, n, E));
    for (int l = 0; l < Float::kLanes; ++l) out[l] = {c.x[l], c.y[l], c.z[l]};
  }

  // Flat shading's colours for the chunk's triangles of flat parts, kLanes triangles at a time: the model
  // at the centroid with the geometric normal, {front, back} per triangle.
  void flatColorsForChunk(const PreparedScene& scene, Chunk& chunk) {
    chunk.flat.resize(2 * (chunk.end - chunk.begin));
    std::size_t p = std::upper_bound(partStart_.begin(), partStart_.end(), chunk.begin) - partStart_.begin() - 1;
    for (std::size_t t = chunk.begin; t < chunk.end;) {
      while (t >= partStart_[p + 1]) ++p;
      const std::size_t partEnd = std::min(chunk.end, partStart_[p + 1]);
      if (scene.parts[p].shading != Shading::Flat) {
        t = partEnd;
        continue;
      }
      const std::vector<std::uint32_t>& idx = scene.parts[p].mesh->indices;
      const std::vector<ClipVertex>& v = vertices_[p];
      // The triangles the setup will certainly drop (setupTriangle's decision, droppedTriangle) need no
      // colour: batches of kLanes of the others.
      glm::vec3 C[kLanes], N[kLanes], color[kLanes];
      std::size_t slot[kLanes];  // the batch's triangles (frame indices)
      int n = 0;
      auto flush = [&] {
        if (n == 0) return;
        for (int l = n; l < kLanes; ++l) C[l] = C[0], N[l] = N[0];
        shadeBatch(fronts_[p], frontTotals_[p], C, N, 1.0f, color);
        for (int l = 0; l < n; ++l) chunk.flat[2 * (slot[l] - chunk.begin)] = color[l];
        if (scene.settings.twoSided) {
          shadeBatch(backs_[p], backTotals_[p], C, N, -1.0f, color);
          for (int l = 0; l < n; ++l) chunk.flat[2 * (slot[l] - chunk.begin) + 1] = color[l];
        }
        n = 0;
      };
      for (; t < partEnd; ++t) {
        const std::size_t tri = t - partStart_[p];
        const std::uint32_t i0 = idx[3 * tri], i1 = idx[3 * tri + 1], i2 = idx[3 * tri + 2];
        if (i0 >= v.size() || i1 >= v.size() || i2 >= v.size() ||
            droppedTriangle(&idx[3 * tri], screen_[p], inside_[p].data(), scene.settings.cull, width_, height_) !=
                Drop::Kept)
          continue;
        const FlatPoint f = flatPoint(v[i0].v.pWorld, v[i1].v.pWorld, v[i2].v.pWorld);  // front; shadeBatch signs N
        C[n] = f.pWorld;
        N[n] = f.nWorld;
        slot[n++] = t;
        if (n == kLanes) flush();
      }
      flush();
    }
  }

  // ---- 2. setup and binning ---------------------------------------------------------------------------

  void runSetup(const PreparedScene& scene, std::size_t tiles) {
    const std::size_t total = partStart_.back();
    // Chunks are a fixed size for a given scene (not per thread count); each holds at most 2^20 pieces.
    const std::size_t chunkSize =
        std::clamp<std::size_t>(total / 64 + 1, 1024, (std::size_t{1} << kLocalBits) / kMaxPiecesPerTriangle);
    chunkCount_ = (total + chunkSize - 1) / chunkSize;
    if (chunks_.size() < chunkCount_) chunks_.resize(chunkCount_);
    pool_.run(chunkCount_, [&](std::size_t c, int) {
      Chunk& chunk = chunks_[c];
      chunk.begin = c * chunkSize;
      chunk.end = std::min(total, chunk.begin + chunkSize);
      setupChunk(scene, chunk, tiles);
    });
    // One material group in the whole frame (the common case): mixed segments need no grouping.
    oneGroup_.reset();
    for (std::size_t c = 0; c < chunkCount_; ++c) {
      const Chunk& chunk = chunks_[c];
      if (chunk.groups.empty()) continue;
      if (!chunk.oneGroup || (oneGroup_ && *oneGroup_ != chunk.groups[0])) {
        oneGroup_.reset();
        break;
      }
      oneGroup_ = chunk.groups[0];
    }
  }

  void setupChunk(const PreparedScene& scene, Chunk& chunk, std::size_t tiles) {
    chunk.count = 0;
    if (chunk.records.size() < chunk.tris.size() * recordFloats_) chunk.records.resize(chunk.tris.size() * recordFloats_);
    chunk.groups.clear();
    chunk.oneGroup = true;
    chunk.bins.clear();
    chunk.stats = SetupStats{};
    const float guardBand = pipeline::guardBandFor(width_, height_);
    const bool perspective = scene.settings.interpolation == Interpolation::Perspective;
    flatColorsForChunk(scene, chunk);
    std::size_t p = std::upper_bound(partStart_.begin(), partStart_.end(), chunk.begin) - partStart_.begin() - 1;
    auto setupOne = [&](std::size_t t) {
      const PreparedPart& part = scene.parts[p];
      setupTriangle(scene, part, fronts_[p], backs_[p], vertices_[p], backColors_[p], t - partStart_[p], guardBand,
                    chunk.stats,
                    [&](const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                        const TriangleConstants& k) {
                      // Records are written in place: built on the stack and copied, their small stores
                      // stalled the copy's wide loads (store forwarding).
                      // The vectors only grow (value-initialising new elements once, not per frame).
                      if (chunk.count == chunk.tris.size()) {
                        chunk.tris.resize(std::max<std::size_t>(256, 2 * chunk.count));
                        chunk.records.resize(chunk.tris.size() * recordFloats_);
                      }
                      RasterTriangle& rt = chunk.tris[chunk.count];
                      if (!raster::tiled::setupRasterCoverage(s0, s1, s2, width_, height_, rt)) return;
                      const auto local = static_cast<std::uint32_t>(chunk.count++);
                      makeRecord(part, s0, s1, s2, k, perspective, &chunk.records[local * recordFloats_], rt);
                      const auto group = static_cast<std::uint32_t>(2 * p + (k.back ? 1 : 0));
                      chunk.oneGroup = chunk.oneGroup && (chunk.groups.empty() || chunk.groups[0] == group);
                      chunk.groups.push_back(group);
                      // Every tile of its bounding box, but for a triangle larger than a tile those it
                      // covers no pixel of (its box is mostly outside it). Not for the small ones of dense
                      // meshes: the test cost more there than the rasterizer calls it saved (2–4%).
                      const int tx0 = rt.minX / kTileSize, tx1 = rt.maxX / kTileSize;
                      const int ty0 = rt.minY / kTileSize, ty1 = rt.maxY / kTileSize;
                      const bool large = rt.maxX - rt.minX >= kTileSize || rt.maxY - rt.minY >= kTileSize;
                      for (int ty = ty0; ty <= ty1; ++ty)
                        for (int tx = tx0; tx <= tx1; ++tx) {
                          if (large && raster::tiled::missesRectangle(rt, tx * kTileSize, ty * kTileSize,
                                                                             (tx + 1) * kTileSize - 1,
                                                                             (ty + 1) * kTileSize - 1))
                            continue;
                          chunk.bins.push_back(static_cast<std::uint64_t>(ty * tilesX_ + tx) << 32 | local);
                        }
                    },
                    screen_[p], inside_[p], part.shading == Shading::Flat ? &chunk.flat[2 * (t - chunk.begin)] : nullptr,
                    /*unitFaceNormal=*/false);
    };
    for (std::size_t t = chunk.begin; t < chunk.end;) {
      while (t >= partStart_[p + 1]) ++p;
      const std::size_t partEnd = std::min(chunk.end, partStart_[p + 1]);
      const std::uint32_t* indices = scene.parts[p].mesh->indices.data();
      // 16 at a time, the triangles the setup would drop at once (culled, of zero area, or covering no pixel
      // centre: most of a dense mesh's smallest triangles) are counted and skipped: the setup runs for the
      // others only.
      for (; t + 16 <= partEnd; t += 16) {
        const DroppedTriangles d =
            droppedTriangles16(&indices[3 * (t - partStart_[p])], screen_[p], scene.settings.cull, width_, height_);
        chunk.stats.in += static_cast<std::uint64_t>(__builtin_popcount(d.mask));
        chunk.stats.degenerate += static_cast<std::uint64_t>(d.degenerate);
        chunk.stats.culled += static_cast<std::uint64_t>(d.culled);
        chunk.stats.rasterized += static_cast<std::uint64_t>(d.noCentre);  // as emitPiece counts them
        for (std::uint32_t keep = ~d.mask & 0xFFFFu; keep; keep &= keep - 1) setupOne(t + __builtin_ctz(keep));
      }
      for (; t < partEnd; ++t) setupOne(t);
    }
    // A stable counting sort of the bin entries by tile: each tile then walks its triangles in order.
    chunk.binOffsets.assign(tiles + 1, 0);
    for (std::uint64_t b : chunk.bins) ++chunk.binOffsets[(b >> 32) + 1];
    for (std::size_t i = 0; i < tiles; ++i) chunk.binOffsets[i + 1] += chunk.binOffsets[i];
    chunk.binTriangles.resize(chunk.bins.size());
    // binOffsets[tile] is used as the insertion cursor, then restored from the next tile's start.
    for (std::uint64_t b : chunk.bins)
      chunk.binTriangles[chunk.binOffsets[b >> 32]++] = static_cast<std::uint32_t>(b & 0xFFFFFFFFu);
    for (std::size_t i = tiles; i > 0; --i) chunk.binOffsets[i] = chunk.binOffsets[i - 1];
    chunk.binOffsets[0] = 0;
  }

  // The shading record f, and the depth plane of the raster record rt (computed with the attribute planes).
  static void makeRecord(const PreparedPart& part, const ScreenVertex& s0, const ScreenVertex& s1,
                         const ScreenVertex& s2, const TriangleConstants& k, bool perspective, float* f,
                         RasterTriangle& rt) {
    static_assert(kAttr == kW + 3);  // the planes of 1/w and the attributes are one run (attribute_planes.h)
    f[kXRef] = s0.x;
    f[kYRef] = s0.y;
    float depth[3];
    auto setDepth = [&] {
      rt.xRef = s0.x;
      rt.yRef = s0.y;
      rt.z = depth[0];
      rt.dzdx = depth[1];
      rt.dzdy = depth[2];
    };
    switch (part.shading) {
      case Shading::Phong:
        planes(PlaneSet::Phong, s0, s1, s2, k.normalSign, perspective, &f[kW], depth);
        setDepth();
        break;
      case Shading::Gouraud:
        planes(PlaneSet::Gouraud, s0, s1, s2, 1.0f, perspective, &f[kW], depth);
        setDepth();
        break;
      case Shading::Flat:
        raster::tiled::setDepthPlane(s0, s1, s2, rt);
        // A constant: value 1·colour, no gradient, over a constant 1/w of 1, exactly the flat colour.
        f[kW] = 1.0f;
        f[kW + 1] = f[kW + 2] = 0.0f;
        for (int i = 0; i < 3; ++i) {
          f[kAttr + 3 * i] = k.flatColor[i];
          f[kAttr + 3 * i + 1] = f[kAttr + 3 * i + 2] = 0.0f;
        }
        break;
    }
    if (part.shading != Shading::Phong) return;  // a colour record
    for (int i = 0; i < 3; ++i) f[kNGeometric + i] = k.faceCross[i];  // normalised where it is used
    f[kNormalSign] = k.normalSign;
  }

  // ---- 3. tiles ---------------------------------------------------------------------------------------

  const float* record(std::uint32_t id) const {
    return &chunks_[id >> kLocalBits].records[(id & kLocalMask) * recordFloats_];
  }
  std::uint32_t group(std::uint32_t id) const { return chunks_[id >> kLocalBits].groups[id & kLocalMask]; }

  void drawTile(const PreparedScene& scene, const ImageView& image, std::size_t tile, WorkerScratch& s) const {
    const int tx = static_cast<int>(tile % tilesX_) * kTileSize, ty = static_cast<int>(tile / tilesX_) * kTileSize;
    const int tw = std::min(kTileSize, width_ - tx), th = std::min(kTileSize, height_ - ty);

    // The rectangle the tile's triangles can cover (tile coordinates; columns widened to whole shading
    // segments): only it is cleared, rasterized and shaded, the rest of the tile is background.
    int bx0 = tw, bx1 = 0, by0 = th, by1 = 0;
    std::size_t binned = 0, lastChunk = 0;
    for (std::size_t c = 0; c < chunkCount_; ++c) {
      const Chunk& chunk = chunks_[c];
      if (chunk.binOffsets[tile + 1] == chunk.binOffsets[tile]) continue;
      binned += chunk.binOffsets[tile + 1] - chunk.binOffsets[tile];
      lastChunk = c;
      for (std::uint32_t b = chunk.binOffsets[tile]; b < chunk.binOffsets[tile + 1]; ++b) {
        const RasterTriangle& t = chunk.tris[chunk.binTriangles[b]];
        bx0 = std::min(bx0, t.minX - tx);
        bx1 = std::max(bx1, t.maxX - tx + 1);
        by0 = std::min(by0, t.minY - ty);
        by1 = std::max(by1, t.maxY - ty + 1);
      }
    }
    // One triangle over the whole tile (large triangles: floors, walls, a full-screen pass): every pixel
    // shows it, nothing to clear, rasterize or depth-test.
    const std::uint32_t onlyLocal = binned == 1 ? chunks_[lastChunk].binTriangles[chunks_[lastChunk].binOffsets[tile]] : 0;
    if (binned == 1 && raster::tiled::coversRectangle(chunks_[lastChunk].tris[onlyLocal], tx, ty, tx + tw - 1, ty + th - 1)) {
      const std::uint32_t lastId = static_cast<std::uint32_t>(lastChunk) << kLocalBits | onlyLocal;
      std::uint32_t ids[kLanes];
      std::fill(ids, ids + kLanes, lastId);
      const auto shadingStart = std::chrono::steady_clock::now();
      const std::uint32_t g = group(lastId);
      for (int y = 0; y < th; ++y) {
        std::uint8_t* row = image.pixel(tx, ty + y);
        // The image's lines are first touched here (no background is written under such a tile): ask for
        // the next row's for writing, one row ahead (2 threads: 6% of the 8-light plane).
        if (y + 1 < th) prefetchRowForWriting(image.pixel(tx, ty + y + 1), 3 * tw);
        for (int x0 = 0; x0 < tw; x0 += kLanes) shadeLanes(scene, g, ids, lanesBelow(std::min(kLanes, tw - x0)), tx + x0, ty + y, row + 3 * x0);
      }
      s.shading += std::chrono::steady_clock::now() - shadingStart;
      s.fragments += static_cast<std::uint64_t>(tw) * th;
      s.shaded += static_cast<std::uint64_t>(tw) * th;
      ++s.oneTriangleTiles;
      return;
    }
    bx0 = std::max(bx0, 0) / kLanes * kLanes;
    bx1 = std::min((std::min(bx1, tw) + kLanes - 1) / kLanes * kLanes, kTileSize);
    by0 = std::max(by0, 0);
    by1 = std::min(by1, th);
    for (int y = 0; y < th; ++y) {  // shading overwrites what it covers
      // The first write of these image lines this frame: asked for two rows ahead (torus: 2%).
      if (y + 2 < th) prefetchRowForWriting(image.pixel(tx, ty + y + 2), 3 * tw);
      // A whole row as a constant-size copy, which the compiler inlines (three vector stores, not a call).
      if (tw == kTileSize)
        std::memcpy(image.pixel(tx, ty + y), backgroundRow_, sizeof backgroundRow_);
      else
        std::memcpy(image.pixel(tx, ty + y), backgroundRow_, 3 * static_cast<std::size_t>(tw));
    }
    if (bx0 >= bx1 || by0 >= by1) return;

    // Visibility: every triangle binned here, in submission order.
    s.tile.clear(bx0, bx1, by0, by1);
    for (std::size_t c = 0; c < chunkCount_; ++c) {
      const Chunk& chunk = chunks_[c];
      for (std::uint32_t b = chunk.binOffsets[tile]; b < chunk.binOffsets[tile + 1]; ++b) {
        const std::uint32_t local = chunk.binTriangles[b];
        // The shading pass reads the records of the tile's triangles: fetch them now (they were written by
        // the setup, usually long evicted to memory), not one cache miss per segment later.
        const char* r = reinterpret_cast<const char*>(&chunk.records[local * recordFloats_]);
        __builtin_prefetch(r);
        if (recordFloats_ > kColorRecordFloats) __builtin_prefetch(r + 64);
        s.fragments += raster::tiled::rasterizeInTile(chunk.tris[local], static_cast<std::uint32_t>(c) << kLocalBits | local,
                                                      tx, ty, s.tile);
      }
    }

    // Shading, row by row in segments of kLanes pixels: each visible pixel once. A segment usually shows
    // one material (and often one triangle); where it shows several, each is shaded on its own lanes.
    const auto shadingStart = std::chrono::steady_clock::now();
    for (int y = by0; y < by1; ++y) {
      std::uint8_t* row = image.pixel(tx, ty + y);
      for (int x0 = bx0; x0 < std::min(bx1, tw); x0 += kLanes) {
        const int n = std::min(kLanes, tw - x0);
        const std::uint32_t* ids = &s.tile.id[y * kTileSize + x0];
        // The common case, a whole segment of one triangle: one comparison, one record lookup.
        if (n == kLanes && ids[0] != kNoTriangle && sameId(ids, ids[0]) == lanesBelow(kLanes)) {
          s.shaded += kLanes;
          shadeLanes(scene, group(ids[0]), ids, lanesBelow(kLanes), tx + x0, ty + y, row + 3 * x0);
          continue;
        }
        if (oneGroup_) {
          const std::uint32_t lanes = ~sameId(ids, kNoTriangle) & lanesBelow(n);
          if (lanes) {
            s.shaded += static_cast<std::uint64_t>(__builtin_popcount(lanes));
            shadeLanes(scene, *oneGroup_, ids, lanes, tx + x0, ty + y, row + 3 * x0);
          }
          continue;
        }
        std::uint32_t group[kLanes];
        std::uint32_t pending = 0;  // lanes still to shade
        for (int l = 0; l < n; ++l) {
          if (ids[l] == kNoTriangle) continue;
          group[l] = (l > 0 && ids[l] == ids[l - 1] && (pending >> (l - 1) & 1)) ? group[l - 1] : this->group(ids[l]);
          pending |= 1u << l;
        }
        s.shaded += static_cast<std::uint64_t>(__builtin_popcount(pending));
        while (pending) {
          const std::uint32_t g = group[__builtin_ctz(pending)];
          std::uint32_t lanes = 0;
          for (int l = 0; l < n; ++l)
            if ((pending >> l & 1) && group[l] == g) lanes |= 1u << l;
          pending &= ~lanes;
          shadeLanes(scene, g, ids, lanes, tx + x0, ty + y, row + 3 * x0);
        }
      }
    }
    s.shading += std::chrono::steady_clock::now() - shadingStart;
  }

  // Asks for the cache lines of bytes [row, row + bytes) of the image, for writing.
  static void prefetchRowForWriting(const std::uint8_t* row, int bytes) {
    const auto end = reinterpret_cast<std::uintptr_t>(row) + static_cast<std::uintptr_t>(bytes);
    for (std::uintptr_t a = reinterpret_cast<std::uintptr_t>(row) & ~std::uintptr_t{63}; a < end; a += 64)
      __builtin_prefetch(reinterpret_cast<const void*>(a), 1);
  }

  // A bit mask of lanes as a SIMD mask.
  static simd::Mask laneMask(std::uint32_t bits) {
    return Float::generate([&](int l) { return static_cast<float>(bits >> l & 1); }) > Float(0.5f);
  }

  // The mask of lanes [0, n).
  static constexpr std::uint32_t lanesBelow(int n) { return n >= 32 ? ~0u : (1u << n) - 1; }

  // The lanes l of a segment whose id is `id` (a bit mask).
  static std::uint32_t sameId(const std::uint32_t* ids, std::uint32_t id) {
#if defined(__AVX512F__)
    if constexpr (kLanes % 16 == 0) {
      std::uint32_t m = 0;
      for (int r = 0; r < kLanes / 16; ++r)
        m |= static_cast<std::uint32_t>(_mm512_cmpeq_epi32_mask(_mm512_loadu_si512(ids + 16 * r),
                                                                _mm512_set1_epi32(static_cast<int>(id))))
             << (16 * r);
      return m;
    }
#endif
    std::uint32_t m = 0;
    for (int l = 0; l < kLanes; ++l) m |= static_cast<std::uint32_t>(ids[l] == id) << l;
    return m;
  }

  // A segment's interpolated attributes (Phong: P xyz, the signed n xyz; Gouraud and flat: the
  // colour rgb). They are evaluated with the record's fields broadcast: once
  // when one triangle covers every lane, otherwise once per distinct triangle of the segment (a few) and
  // blended into its lanes, rather than loading every field lane by lane. Each lane gets exactly the
  // arithmetic it would get alone. Lanes not shaded take the first shaded lane's triangle (finite math).
  template <bool Phong>
  void interpolate(const std::uint32_t* ids, std::uint32_t lanes, int px, int py, Float* out) const {
    constexpr int kValues = Phong ? 6 : 3;
    const Float cx = Float::generate([&](int l) PHONG_SIMD_LAMBDA { return static_cast<float>(px + l) + 0.5f; });
    const Float cy(static_cast<float>(py) + 0.5f);
    auto evaluate = [&](const float* rec, Float* values) PHONG_SIMD_LAMBDA {
      const Float dx = cx - Float(rec[kXRef]), dy = cy - Float(rec[kYRef]);
      auto planeAt = [&](int f) PHONG_SIMD_LAMBDA { return Float(rec[f]) + Float(rec[f + 1]) * dx + Float(rec[f + 2]) * dy; };
      const Float invW = Float(1.0f) / planeAt(kW);
      for (int slot = 0; slot < (Phong ? 6 : 3); ++slot) values[slot] = planeAt(kAttr + 3 * slot) * invW;
    };
    const std::uint32_t firstId = ids[__builtin_ctz(lanes)];
    evaluate(record(firstId), out);
    std::uint32_t remaining = lanes & ~sameId(ids, firstId);
    while (remaining) {
      const std::uint32_t id = ids[__builtin_ctz(remaining)];
      const std::uint32_t m = sameId(ids, id) & remaining;
      remaining &= ~m;
      Float values[kValues];
      evaluate(record(id), values);
#if defined(__AVX512F__)
      if constexpr (simd::kNativeLanes == 16) {
        for (int i = 0; i < kValues; ++i)
          for (int r = 0; r < simd::kRegisters; ++r)
            out[i].v[r] = simd::NativeFloat(_mm512_mask_mov_ps(static_cast<__m512>(out[i].v[r]),
                                                               static_cast<__mmask16>(m >> (16 * r)),
                                                               static_cast<__m512>(values[i].v[r])));
        continue;
      }
#endif
      const simd::Mask mask = laneMask(m);
      for (int i = 0; i < kValues; ++i) out[i] = simd::select(mask, values[i], out[i]);
    }
  }

  // Shades the lanes `lanes` (a bit mask) of the segment of pixels (px + l, py), all of one material
  // group, whose triangle ids are ids[l]; writes their RGB8 into out[3l..3l+2].
  void shadeLanes(const PreparedScene& scene, std::uint32_t group, const std::uint32_t* ids, std::uint32_t lanes,
                  int px, int py, std::uint8_t* out) const {
    const std::size_t partIndex = group / 2;
    const PreparedPart& part = scene.parts[partIndex];
    const ShadeContext& ctx = (group & 1) ? backs_[partIndex] : fronts_[partIndex];
    V3 color;
    if (part.shading == Shading::Phong) {
      Float a[6];
      interpolate<true>(ids, lanes, px, py, a);
      const V3 P(a[0], a[1], a[2]);
      const V3 n(a[3], a[4], a[5]);
      // N_X renormalised (unless render.normalize is off); where the interpolated normals cancel, the
      // geometric normal.
      const Float len2 = lighting::dot(n, n);
      const simd::Mask usable = len2 > Float(0.0f) && len2 < Float(3.0e38f);
      const Float inv = scene.settings.normalize ? rsqrtFinite(len2) : Float(1.0f);  // lanes not usable are replaced
      V3 N(n.x * inv, n.y * inv, n.z * inv);
      if (!simd::all(usable)) {
        // The geometric normal of each lane's triangle, normalised here (not per triangle in the setup);
        // (0, 0, 1) when degenerate. Rare: read lane by lane.
        auto field = [&](int f) {
          const int first = __builtin_ctz(lanes);
          return Float::generate([&](int l) { return record(ids[(lanes >> l & 1) ? l : first])[f]; });
        };
        const V3 g(field(kNGeometric), field(kNGeometric + 1), field(kNGeometric + 2));
        const Float sign = field(kNormalSign);
        const Float g2 = lighting::dot(g, g);
        const simd::Mask gUsable = g2 > Float(0.0f) && g2 < Float(3.0e38f);
        const Float gInv = rsqrt(g2);
        const V3 nGeometric(simd::select(gUsable, g.x * gInv, Float(0.0f)), simd::select(gUsable, g.y * gInv, Float(0.0f)),
                            simd::select(gUsable, g.z * gInv, Float(1.0f)));
        N = V3(simd::select(usable, N.x, nGeometric.x * sign), simd::select(usable, N.y, nGeometric.y * sign),
               simd::select(usable, N.z, nGeometric.z * sign));
      }
      const V3 E = ctx.viewer == Viewer::Local ? lighting::normalize(V3::from(ctx.eyeWorld) - P)
                                               : V3::from(ctx.backwardWorld);
      color = ((group & 1) ? backTotals_ : frontTotals_)[partIndex](ctx, P, N, E);
    } else {
      Float a[3];
      interpolate<false>(ids, lanes, px, py, a);
      color = V3(a[0], a[1], a[2]);
    }
    writePixels(color, lanes, out);
  }

  // clamp to [0,1] (NaN to 0), then round(255·c), as lighting::quantize; lanes in the mask only.
  static void writePixels(const V3& color, std::uint32_t lanes, std::uint8_t* out) {
    using simd::NativeFloat;
#if defined(__AVX512F__) && defined(__AVX512VBMI__) && defined(__BMI2__)
    if constexpr (simd::kNativeLanes == 16) {
      // Pack r, g, b of 16 lanes into 48 interleaved bytes with one byte permutation, and store the lanes
      // in the mask (3 bytes each) with one masked store.
      // vmaxps returns its second operand when the first is NaN, so NaN becomes 0, and the conversion is
      // the instruction's, defined for every input (a C++ float-to-int cast of NaN or ±inf is not).
      for (int reg = 0; reg < simd::kRegisters; ++reg) {
      auto quantized = [&](const Float& c) PHONG_SIMD_LAMBDA {
        __m512 v = _mm512_max_ps(static_cast<__m512>(c.v[reg]), _mm512_setzero_ps());
        v = _mm512_min_ps(v, _mm512_set1_ps(1.0f));
        return _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(v, _mm512_set1_ps(255.0f)), _mm512_set1_ps(0.5f)));
      };
      const __m512i packed = _mm512_or_si512(
          quantized(color.x),
          _mm512_or_si512(_mm512_slli_epi32(quantized(color.y), 8), _mm512_slli_epi32(quantized(color.z), 16)));
      alignas(64) static constexpr std::uint8_t kInterleave[64] = {
          0,  1,  2,  4,  5,  6,  8,  9,  10, 12, 13, 14, 16, 17, 18, 20, 21, 22, 24, 25, 26, 28, 29, 30,
          32, 33, 34, 36, 37, 38, 40, 41, 42, 44, 45, 46, 48, 49, 50, 52, 53, 54, 56, 57, 58, 60, 61, 62};
      const __m512i bytes = _mm512_permutexvar_epi8(_mm512_load_si512(kInterleave), packed);
      const __mmask64 byteMask = _pdep_u64((lanes >> (16 * reg)) & 0xFFFF, 0x249249249249ULL) * 7;  // lane l → bytes 3l..3l+2
      _mm512_mask_storeu_epi8(out + 48 * reg, byteMask, bytes);
      }
      return;
    }
#endif
    // Lane by lane with lighting::quantize, which is defined for NaN and ±inf.
    auto toBytes = [](const Float& c, std::int32_t* bytes) {
      for (int l = 0; l < Float::kLanes; ++l) bytes[l] = lighting::quantize(c[l]);
    };
    std::int32_t r[Float::kLanes], g[Float::kLanes], b[Float::kLanes];
    toBytes(color.x, r);
    toBytes(color.y, g);
    toBytes(color.z, b);
    if (lanes == lanesBelow(Float::kLanes)) {
      for (int l = 0; l < Float::kLanes; ++l) {
        out[3 * l] = static_cast<std::uint8_t>(r[l]);
        out[3 * l + 1] = static_cast<std::uint8_t>(g[l]);
        out[3 * l + 2] = static_cast<std::uint8_t>(b[l]);
      }
      return;
    }
    for (; lanes; lanes &= lanes - 1) {
      const int l = __builtin_ctz(lanes);
      out[3 * l] = static_cast<std::uint8_t>(r[l]);
      out[3 * l + 1] = static_cast<std::uint8_t>(g[l]);
      out[3 * l + 2] = static_cast<std::uint8_t>(b[l]);
    }
  }

  struct VertexTask {
    std::size_t part, begin, end;
  };

  ThreadPool pool_;
  std::vector<WorkerScratch> scratch_;
  int width_ = 0, height_ = 0, tilesX_ = 0, tilesY_ = 0;
  std::uint8_t background_[3] = {0, 0, 0};
  std::uint8_t backgroundRow_[3 * kTileSize] = {};
  std::vector<std::vector<ClipVertex>> vertices_;
  std::vector<std::vector<glm::vec3>> backColors_;
  std::vector<std::vector<pipeline::ScreenPosition>> screen_;  // each vertex projected, where inside the view volume
  std::vector<std::vector<std::uint8_t>> inside_;
  std::vector<ShadeContext> fronts_, backs_;
  std::vector<TotalFn> frontTotals_, backTotals_;  // per part: its contexts' model sums (totalFor)
  std::vector<std::size_t> partStart_;
  std::vector<VertexTask> vertexTasks_;
  std::vector<Chunk> chunks_;
  std::size_t chunkCount_ = 0;
  std::optional<std::uint32_t> oneGroup_;     // the frame's only material group, if it has one
  std::size_t recordFloats_ = kRecordFloats;  // the frame's shading record size
};

}  // namespace

namespace PHONG_SIMD_NAMESPACE {
std::unique_ptr<FrameRenderer> makeTiledRenderer(int threads) { return std::make_unique<TiledFrame>(threads); }
}  // namespace PHONG_SIMD_NAMESPACE

}  // namespace phong::render
