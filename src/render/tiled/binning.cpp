// The tiled frame's setup and binning (binning.h).
#include "render/tiled/binning.h"

#include <algorithm>

#include "render/tiled/attribute_planes.h"
#include "render/tiled/batch_lighting.h"
#include "render/tiled/lanes.h"
#include "render/tiled/shading_record.h"
#include "render/tiled/triangle_cull.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

namespace {

using raster::tiled::kTileSize;
using raster::tiled::RasterTriangle;

constexpr std::size_t kMaxPiecesPerTriangle = pipeline::kMaxClipVertices - 2;

// The chunk's first look, 16 triangles at a time in the order the setup walks them (per part, from its
// first triangle in the chunk; the last < 16 of a part one at a time): the triangles the setup would drop at
// once (culled, of zero area, or covering no pixel centre: most of a dense mesh's smallest triangles) are
// counted, and their masks kept in chunk.dropped for the flat colours and the setup, which then skip them
// (the flat colours had decided it again one triangle at a time).
void dropForChunk(const PreparedScene& scene, const FrameParts& parts, const TileGrid& grid, Chunk& chunk) {
  chunk.dropped.clear();
  std::size_t p = parts.partOf(chunk.begin);
  for (std::size_t t = chunk.begin; t < chunk.end;) {
    while (t >= parts.start[p + 1]) ++p;
    const std::size_t partEnd = std::min(chunk.end, parts.start[p + 1]);
    const std::uint32_t* indices = scene.parts[p].mesh->indices.data();
    for (; t + 16 <= partEnd; t += 16) {
      const DroppedTriangles d = droppedTriangles16(&indices[3 * (t - parts.start[p])], parts.screen[p],
                                                    scene.settings.cull, grid.width, grid.height, grid.reach);
      chunk.stats.in += static_cast<std::uint64_t>(__builtin_popcount(d.mask));
      chunk.stats.degenerate += static_cast<std::uint64_t>(d.degenerate);
      chunk.stats.culled += static_cast<std::uint64_t>(d.culled);
      chunk.stats.rasterized += static_cast<std::uint64_t>(d.noCentre);  // as emitPiece counts them
      chunk.dropped.push_back(d.mask);
    }
    t = partEnd;
  }
}

// Flat shading's colours for the chunk's triangles of flat parts, kLanes triangles at a time: the model
// at the centroid with the geometric normal, {front, back} per triangle. The triangles the setup will
// certainly drop (chunk.dropped, and droppedTriangle for the last of a part: setupTriangle's decision) need
// no colour.
void flatColorsForChunk(const PreparedScene& scene, const FrameParts& parts, const TileGrid& grid, Chunk& chunk) {
  chunk.flat.resize(2 * (chunk.end - chunk.begin));
  std::size_t p = parts.partOf(chunk.begin);
  std::size_t block = 0;  // into chunk.dropped
  for (std::size_t t = chunk.begin; t < chunk.end;) {
    while (t >= parts.start[p + 1]) ++p;
    const std::size_t partEnd = std::min(chunk.end, parts.start[p + 1]);
    const std::size_t first = t, blocks = (partEnd - t) / 16;
    if (scene.parts[p].shading != Shading::Flat || scene.parts[p].textured()) {  // textured: the setup's own
      t = partEnd;
      block += blocks;
      continue;
    }
    const std::vector<std::uint32_t>& idx = scene.parts[p].mesh->indices;
    const std::vector<pipeline::ClipVertex>& v = parts.vertices[p];
    constexpr int kBlock = kMaxBatchedPoints;  // the light loop takes kMaxPointBatches batches at once
    glm::vec3 C[kBlock], N[kBlock], color[kBlock];
    std::size_t slot[kBlock];  // the block's triangles (frame indices)
    int n = 0;
    auto flush = [&] {
      if (n == 0) return;
      const int batches = (n + kLanes - 1) / kLanes;
      for (int l = n; l < batches * kLanes; ++l) C[l] = C[0], N[l] = N[0];
      shadeBatches(parts.fronts[p], parts.frontTotals[p], batches, C, N, 1.0f, color);
      for (int l = 0; l < n; ++l) chunk.flat[2 * (slot[l] - chunk.begin)] = color[l];
      if (scene.settings.twoSided) {
        shadeBatches(parts.backs[p], parts.backTotals[p], batches, C, N, -1.0f, color);
        for (int l = 0; l < n; ++l) chunk.flat[2 * (slot[l] - chunk.begin) + 1] = color[l];
      }
      n = 0;
    };
    for (; t < partEnd; ++t) {
      const std::size_t tri = t - parts.start[p];
      const std::uint32_t i0 = idx[3 * tri], i1 = idx[3 * tri + 1], i2 = idx[3 * tri + 2];
      if (i0 >= v.size() || i1 >= v.size() || i2 >= v.size()) continue;
      const std::size_t k = t - first;
      const bool dropped = k < 16 * blocks ? (chunk.dropped[block + k / 16] >> (k % 16) & 1) != 0
                                           : droppedTriangle(&idx[3 * tri], parts.screen[p], parts.inside[p].data(),
                                                             scene.settings.cull, grid.width, grid.height,
                                                             grid.reach) != Drop::Kept;
      if (dropped) continue;
      const FlatPoint f = flatPoint(v[i0].v.pWorld, v[i1].v.pWorld, v[i2].v.pWorld);  // front; shadeBatches signs N
      C[n] = f.pWorld;
      N[n] = f.nWorld;
      slot[n++] = t;
      if (n == kBlock) flush();
    }
    flush();
    block += blocks;
  }
}

// makeRecord for a textured part: the planes of its textured set; flat's primary and secondary colours
// are the same at the three vertices.
[[gnu::noinline]] void makeTexturedRecord(const PreparedPart& part, const ScreenVertex& s0, const ScreenVertex& s1,
                                          const ScreenVertex& s2, const TriangleConstants& k, bool perspective, float* f,
                                          RasterTriangle& rt) {
  float depth[3];
  if (part.shading == Shading::Phong) {
    render::planes<kPhongTexturedAttributes>(s0, s1, s2, k.normalSign, perspective, &f[RecordLayout::kPlanes], depth);
    for (int i = 0; i < 3; ++i) f[kPhongTexturedRecord.faceCross + i] = k.faceCross[i];
    f[kPhongTexturedRecord.normalSign] = k.normalSign;
  } else if (part.shading == Shading::Gouraud) {
    render::planes<kColorTexturedAttributes>(s0, s1, s2, 1.0f, perspective, &f[RecordLayout::kPlanes], depth);
  } else {
    ScreenVertex v[3] = {s0, s1, s2};
    for (ScreenVertex& s : v) {
      s.v.color = k.flatColor;
      s.v.secondary = k.flatSecondary;
    }
    render::planes<kColorTexturedAttributes>(v[0], v[1], v[2], 1.0f, perspective, &f[RecordLayout::kPlanes], depth);
  }
  rt.xRef = s0.x;
  rt.yRef = s0.y;
  rt.z = depth[0];
  rt.dzdx = depth[1];
  rt.dzdy = depth[2];
}

// The shading record f of a piece (its layout: shading_record.h), and the depth plane of its raster record
// rt (computed with the attribute planes). Inlined, as binTriangle, into the piece's emission: as calls they
// cost the dense meshes' setup 2-3% of the frame (docs/performance.md).
[[gnu::always_inline]] inline void makeRecord(const PreparedPart& part, const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                const TriangleConstants& k, bool perspective, float* f, RasterTriangle& rt) {
  f[RecordLayout::kXRef] = s0.x;
  f[RecordLayout::kYRef] = s0.y;
  float* planes = &f[RecordLayout::kPlanes];
  if (part.textured()) return makeTexturedRecord(part, s0, s1, s2, k, perspective, f, rt);
  if (part.shading == Shading::Flat) {
    raster::tiled::setDepthPlane(s0, s1, s2, rt);
    // Constant planes: value 1·colour, no gradient, over a constant 1/w of 1: exactly the flat colour.
    for (int c = 0; c < kColorAttributes.components(); ++c) {
      planes[3 * c] = c == 0 ? 1.0f : k.flatColor[c - 1];
      planes[3 * c + 1] = planes[3 * c + 2] = 0.0f;
    }
    return;
  }
  float depth[3];
  if (part.shading == Shading::Phong)
    render::planes<kPhongAttributes>(s0, s1, s2, k.normalSign, perspective, planes, depth);
  else
    render::planes<kColorAttributes>(s0, s1, s2, 1.0f, perspective, planes, depth);
  rt.xRef = s0.x;
  rt.yRef = s0.y;
  rt.z = depth[0];
  rt.dzdx = depth[1];
  rt.dzdy = depth[2];
  if (part.shading != Shading::Phong) return;
  for (int i = 0; i < 3; ++i) f[kPhongRecord.faceCross + i] = k.faceCross[i];  // normalised where it is used
  f[kPhongRecord.normalSign] = k.normalSign;
}

// One bin entry per tile of rt's bounding box, but for a triangle larger than a tile those it covers no
// pixel of (its box is mostly outside it). Not for the small ones of dense meshes: the test cost more there
// than the rasterizer calls it saved (2–4%).
[[gnu::always_inline]] inline void binTriangle(const RasterTriangle& rt, std::uint32_t local, const TileGrid& grid, Chunk& chunk) {
  const int tx0 = rt.minX / kTileSize, tx1 = rt.maxX / kTileSize;
  const int ty0 = rt.minY / kTileSize, ty1 = rt.maxY / kTileSize;
  const bool large = rt.maxX - rt.minX >= kTileSize || rt.maxY - rt.minY >= kTileSize;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      if (large && raster::tiled::missesRectangle(rt, tx * kTileSize, ty * kTileSize, (tx + 1) * kTileSize - 1,
                                                  (ty + 1) * kTileSize - 1, grid.reach))
        continue;
      chunk.bins.push_back(static_cast<std::uint64_t>(ty * grid.tilesX + tx) << 32 | local);
    }
}

// A stable counting sort of the chunk's bin entries by tile: each tile then walks its triangles in order.
void sortBins(std::size_t tiles, Chunk& chunk) {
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

// What every triangle of a chunk is set up with.
struct ChunkSetup {
  const PreparedScene& scene;
  const FrameParts& parts;
  const TileGrid& grid;
  std::size_t recordFloats;
  float guardBand;
  bool perspective;
  const GeometryKept& geometry;
};

// Triangle t of the frame (of part p) through the setup, each of its pieces into the chunk's records
// and bins.
void setupOneTriangle(const ChunkSetup& c, std::size_t p, std::size_t t, Chunk& chunk) {
  const PreparedScene& scene = c.scene;
  const FrameParts& parts = c.parts;
  const std::size_t recordFloats = c.recordFloats;
  const PreparedPart& part = scene.parts[p];
  auto emit = [&](const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2, const TriangleConstants& k) {
    // Records are written in place: built on the stack and copied, their small stores stalled the copy's
    // wide loads (store forwarding). The vectors only grow (value-initialising new elements once, not per
    // frame).
    if (chunk.count == chunk.tris.size()) {
      chunk.tris.resize(std::max<std::size_t>(256, 2 * chunk.count));
      chunk.records.resize(chunk.tris.size() * recordFloats);
    }
    RasterTriangle& rt = chunk.tris[chunk.count];
    if (!raster::tiled::setupRasterCoverage(s0, s1, s2, c.grid.width, c.grid.height, rt, c.grid.reach)) return;
    const auto local = static_cast<std::uint32_t>(chunk.count++);
    makeRecord(part, s0, s1, s2, k, c.perspective, &chunk.records[local * recordFloats], rt);
    const auto group = static_cast<std::uint32_t>(2 * p + (k.back ? 1 : 0));
    chunk.oneGroup = chunk.oneGroup && (chunk.groups.empty() || chunk.groups[0] == group);
    chunk.groups.push_back(group);
    if (c.geometry.sources) chunk.sourceTriangles.push_back(static_cast<std::uint32_t>(t - parts.start[p]));
    if (c.geometry.pieceFloats) {
      // The vertices in the raster record's order (setupRasterCoverage: the interior on the positive side).
      const ScreenVertex* v[3] = {&s0, &s1, &s2};
      if (pipeline::signedArea2(s0, s1, s2) < 0) std::swap(v[1], v[2]);
      const std::size_t floats = static_cast<std::size_t>(c.geometry.pieceFloats);
      if (chunk.pieces.size() < chunk.tris.size() * floats) chunk.pieces.resize(chunk.tris.size() * floats);  // only grows
      PieceRecord::write(v, k, c.geometry.normal, &chunk.pieces[local * floats]);
    }
    binTriangle(rt, local, c.grid, chunk);
  };
  setupTriangle(scene, part, parts.fronts[p], parts.backs[p], parts.vertices[p], parts.backColors[p],
                t - parts.start[p], c.guardBand, chunk.stats, emit,
                parts.screen[p], parts.inside[p],
                part.shading == Shading::Flat && !part.textured() ? &chunk.flat[2 * (t - chunk.begin)] : nullptr,
                /*unitFaceNormal=*/c.geometry.normal);  // the reference's face normal, for the normals' fallback
}

}  // namespace

std::size_t planChunks(std::size_t triangles, FrameBins& bins) {
  // Each chunk holds at most 2^kLocalBits pieces.
  const std::size_t chunkSize =
      std::clamp<std::size_t>(triangles / 64 + 1, 1024, (std::size_t{1} << kLocalBits) / kMaxPiecesPerTriangle);
  bins.count = (triangles + chunkSize - 1) / chunkSize;
  if (bins.chunks.size() < bins.count) bins.chunks.resize(bins.count);
  for (std::size_t c = 0; c < bins.count; ++c) {
    bins.chunks[c].begin = c * chunkSize;
    bins.chunks[c].end = std::min(triangles, bins.chunks[c].begin + chunkSize);
  }
  return bins.count;
}

void setupChunk(const PreparedScene& scene, const FrameParts& parts, const TileGrid& grid, std::size_t recordFloats,
                const GeometryKept& geometry, Chunk& chunk) {
  chunk.count = 0;
  chunk.sourceTriangles.clear();
  if (chunk.records.size() < chunk.tris.size() * recordFloats) chunk.records.resize(chunk.tris.size() * recordFloats);
  chunk.groups.clear();
  chunk.oneGroup = true;
  chunk.bins.clear();
  chunk.stats = SetupStats{};
  dropForChunk(scene, parts, grid, chunk);
  flatColorsForChunk(scene, parts, grid, chunk);
  const ChunkSetup setup{scene, parts, grid, recordFloats, pipeline::guardBandFor(grid.width, grid.height),
                         scene.settings.interpolation == Interpolation::Perspective, geometry};
  std::size_t p = parts.partOf(chunk.begin);
  std::size_t block = 0;  // into chunk.dropped: the setup runs for the triangles not dropped only
  for (std::size_t t = chunk.begin; t < chunk.end;) {
    while (t >= parts.start[p + 1]) ++p;
    const std::size_t partEnd = std::min(chunk.end, parts.start[p + 1]);
    const std::uint32_t* indices = scene.parts[p].mesh->indices.data();
    const pipeline::ClipVertex* vertices = parts.vertices[p].data();
    const std::size_t vertexCount = parts.vertices[p].size(), first = parts.start[p];
    for (; t + 16 <= partEnd; t += 16) {
      // The next block's kept triangles' vertices, asked for now: the setup reads each one's varyings from
      // the vertex stage's array, in index order, which a dense mesh's cache does not hold.
      if (t + 32 <= partEnd)
        for (std::uint32_t keep = ~chunk.dropped[block + 1] & 0xFFFFu; keep; keep &= keep - 1) {
          const std::uint32_t* v = &indices[3 * (t + 16 + __builtin_ctz(keep) - first)];
          for (int k = 0; k < 3; ++k)
            if (v[k] < vertexCount) {
              const char* a = reinterpret_cast<const char*>(&vertices[v[k]]);
              __builtin_prefetch(a);
              __builtin_prefetch(a + sizeof(pipeline::ClipVertex) - 1);
            }
        }
      for (std::uint32_t keep = ~chunk.dropped[block++] & 0xFFFFu; keep; keep &= keep - 1)
        setupOneTriangle(setup, p, t + __builtin_ctz(keep), chunk);
    }
    for (; t < partEnd; ++t) setupOneTriangle(setup, p, t, chunk);
  }
  sortBins(grid.tiles(), chunk);
}

std::optional<std::uint32_t> onlyGroup(const FrameBins& bins) {
  std::optional<std::uint32_t> group;
  for (std::size_t c = 0; c < bins.count; ++c) {
    const Chunk& chunk = bins.chunks[c];
    if (chunk.groups.empty()) continue;
    if (!chunk.oneGroup || (group && *group != chunk.groups[0])) return std::nullopt;
    group = chunk.groups[0];
  }
  return group;
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
