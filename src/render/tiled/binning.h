// The tiled frame's second stage, setup and binning: the frame's triangles in fixed chunks, in submission
// order, each through the shared triangle setup (render/triangle_setup.h: culling, the flat colour,
// clipping, snapping) into a raster record (raster/tiled/tile_raster.h), a shading record
// (shading_record.h, its planes from attribute_planes.h) and one bin entry per 64×64 tile it can cover.
// Chunks run in parallel; each chunk's output depends only on its triangles, so the frame's does only on
// the submission order.
#pragma once

#include "core/fast_path.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/clip.h"
#include "raster/tiled/tile_raster.h"
#include "render/prepared_scene.h"
#include "render/tiled/vertex_phase.h"
#include "render/surface_geometry.h"
#include "render/triangle_setup.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// Triangle ids in the visibility buffer: the chunk in the high bits, the triangle within the chunk below.
inline constexpr int kLocalBits = 20;
inline constexpr std::uint32_t kLocalMask = (1u << kLocalBits) - 1;

// Chunks are written concurrently by different threads, the counters and vector ends for every triangle:
// each on its own cache lines (false sharing made the setup scale 1.2x on 2 threads).
struct alignas(64) Chunk {
  std::size_t begin = 0, end = 0;                  // the frame's triangles [begin, end)
  std::size_t count = 0;                           // triangles set up this frame: tris[0, count)
  std::vector<raster::tiled::RasterTriangle> tris;  // sized to the largest count so far
  std::vector<float> records;                      // a shading record per entry of tris, recordFloats apart
  std::vector<std::uint32_t> groups;               // per entry of tris: 2·part + back (pixels are shaded in
                                                   // batches of one material); dense, read per pixel
  bool oneGroup = true;                            // every entry of groups is groups[0]
  std::vector<std::uint64_t> bins;                 // (tile << 32 | triangle), in submission order
  std::vector<std::uint32_t> binOffsets;           // per tile, into binTriangles
  std::vector<std::uint32_t> binTriangles;         // triangles sorted by tile, stable
  std::vector<glm::vec3> flat;                     // flat parts: {front, back} colour per triangle
  std::vector<std::uint32_t> dropped;              // per 16 triangles the setup walks at once: those it
                                                   // drops at once (droppedTriangles16's mask)
  // Only when the frame's geometry is wanted (tile_geometry.h), per entry of tris: the triangle within its
  // part, and when more than the ids is wanted its PieceRecord (render/surface_geometry.h), pieceFloats apart.
  std::vector<std::uint32_t> sourceTriangles;
  std::vector<float> pieces;
  SetupStats stats;
};

// What a frame that wants its geometry keeps of each entry (tile_geometry.h).
struct GeometryKept {
  bool sources = false;  // its triangle (any geometry)
  int pieceFloats = 0;   // its PieceRecord's size (0: only the ids are wanted)
  bool normal = false;   // the record's normals, and the face normal set up for them
};

// The frame's bins: what the tiles read.
struct FrameBins {
  std::vector<Chunk> chunks;  // [0, count) this frame; kept across frames
  std::size_t count = 0;
  std::size_t recordFloats = 0;         // the frame's shading record size (shading_record.h)
  GeometryKept geometry;                // this frame's
  std::optional<std::uint32_t> oneGroup;  // the frame's only material group, if it has one

  const float* record(std::uint32_t id) const {
    return &chunks[id >> kLocalBits].records[(id & kLocalMask) * recordFloats];
  }
  std::uint32_t group(std::uint32_t id) const { return chunks[id >> kLocalBits].groups[id & kLocalMask]; }
  const raster::tiled::RasterTriangle& triangle(std::uint32_t id) const {
    return chunks[id >> kLocalBits].tris[id & kLocalMask];
  }
  // Frames that keep them only (geometry).
  std::uint32_t sourceTriangle(std::uint32_t id) const { return chunks[id >> kLocalBits].sourceTriangles[id & kLocalMask]; }
  const float* piece(std::uint32_t id) const {
    return &chunks[id >> kLocalBits].pieces[(id & kLocalMask) * static_cast<std::size_t>(geometry.pieceFloats)];
  }
};

// The geometry of a frame's tiles.
struct TileGrid {
  int width = 0, height = 0;  // the image
  int tilesX = 0, tilesY = 0;
  int reach = 0;  // multisampled: how far samples lie from their pixel centres (raster::sampleReach)
  std::size_t tiles() const { return static_cast<std::size_t>(tilesX) * tilesY; }
};

// Sizes bins.chunks for `triangles` triangles (a fixed chunk size for a given scene, not per thread
// count) and sets each chunk's range; returns the chunk count.
std::size_t planChunks(std::size_t triangles, FrameBins& bins);
// Sets up and bins chunk c's triangles, keeping what `geometry` says of each entry.
void setupChunk(const PreparedScene& scene, const FrameParts& parts, const TileGrid& grid, std::size_t recordFloats,
                const GeometryKept& geometry, Chunk& chunk);
// The frame's only material group (the common case: segments then need no grouping), if it has one.
std::optional<std::uint32_t> onlyGroup(const FrameBins& bins);

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
