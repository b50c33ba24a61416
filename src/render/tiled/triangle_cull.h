// The tiled renderer's first look at its triangles, 16 at a time: which of them setupTriangle would drop at
// once, being inside the view volume and of zero snapped area or culled by their facing (half of a closed
// mesh), and which would reach the rasterizer only to cover no pixel centre (a box between centres, or a
// box of at most 2 × 2 centres that its edges leave out: most of a dense mesh's subpixel triangles). The
// setup then runs only for the others; the decisions are setupTriangle's own (the sign of the snapped
// window-space area, triangle_setup.h) and the raster record's (its box and edge functions,
// raster/tiled/tile_raster.h), on the same integers, so the image is the same.
#pragma once

#include <cstdint>
#include <span>

#include "phong/scene.h"
#include "pipeline/viewport.h"
#include "render/triangle_setup.h"

#include "core/fast_path.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

struct DroppedTriangles {
  std::uint32_t mask = 0;  // bit l: triangle l is dropped
  int degenerate = 0;      // of them, zero snapped area
  int culled = 0;          // of them, culled by the cull mode
  int noCentre = 0;        // of them, kept but covering no pixel centre of the image (the setup counts them
                           // rasterized, and its raster record rejects them or covers no pixel)
};

// Triangles l = 0..15 with vertex indices indices[3l..3l+2]. `screen` holds the part's vertices projected
// in advance by pipeline::transformAndProject (kNotProjected for those outside the view volume). A triangle
// with an index >= screen.size(), or with a vertex outside the view volume, is never dropped: setupTriangle
// decides.
// `reach` (1/256 pixel, raster::sampleReach): multisampled, a triangle covers no sample only when no pixel
// centre lies within reach of its box.
DroppedTriangles droppedTriangles16(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                    CullMode cull, int width, int height, int reach = 0);

// The same decision for one triangle, as setupTriangle makes it (from the inside flags of
// pipeline::transformAndProject) and its raster record (raster::tiled::setupRasterTriangle) make it, for a
// width × height image.
Drop droppedTriangle(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                     const std::uint8_t* inside, CullMode cull, int width, int height, int reach = 0);

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
