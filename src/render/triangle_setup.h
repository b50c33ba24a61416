// Everything between the vertex stage and the rasterizer, shared by the scanline and the tiled renderer so
// that both draw exactly the same triangles: per-vertex lighting (Gouraud), facing and culling, two-sided
// selection, the flat colour, clipping, the viewport transform and the snapped-area check.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "pipeline/clip.h"
#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"
#include "render/prepared_scene.h"
#include "render/shading.h"

namespace phong::render {

using pipeline::ClipVertex;
using pipeline::ScreenVertex;

// What a pixel needs from its triangle, besides the interpolated varyings.
struct TriangleConstants {
  glm::vec3 flatColor{0.0f};               // flat: the colour at the centroid, clamped (with maps: P)
  glm::vec3 flatSecondary{0.0f};           // flat with maps: S at the centroid
  glm::vec3 nGeometric{0.0f, 0.0f, 1.0f};  // world, unit: a fallback where interpolated normals cancel
  glm::vec3 faceCross{0.0f};               // world: (b − a) × (c − a), nGeometric before normalising
  float normalSign = 1.0f;                 // −1 for back faces under two-sided lighting: lit with −N
  bool back = false;                       // lit from behind with the back material
  bool clipped = false;                    // cut by a clip plane: the pieces' vertices are the polygon's
};

// The vertex stage for vertices [begin, end) of a part: clip and world space, texture coordinates for a
// textured part, and (when `light`) for Gouraud the model at each vertex, clamped, also for the back side
// under two-sided lighting, as OpenGL computes both colours per vertex and lets the facing choose. With
// maps the vertex keeps the primary and secondary colours (shading.h, SeparateColors): `color` and
// `secondary`, and backColors holds the back primaries in [0, n) and the back secondaries in [n, 2n).
// `vertices` and `backColors` are sized by the caller (backColorCount).
inline std::size_t backColorCount(const PreparedScene& scene, const PreparedPart& part, std::size_t n) {
  if (part.shading != Shading::Gouraud || !scene.settings.twoSided) return 0;
  return part.textured() ? 2 * n : n;
}

inline void processVertices(const PreparedScene& scene, const PreparedPart& part, std::size_t begin,
                            std::size_t end, std::span<ClipVertex> vertices, std::span<glm::vec3> backColors,
                            bool light = true) {
  const Mesh& mesh = *part.mesh;
  pipeline::transformVertices(std::span(mesh.positions).subspan(begin, end - begin),
                              std::span(part.normalsObject).subspan(begin, end - begin), part.worldFromObject,
                              scene.camera.clipFromWorld, vertices.subspan(begin, end - begin));
  const bool textured = part.textured();
  // The coordinates whenever the mesh has them: the textured shading reads them, the uv AOV shows them.
  if (mesh.hasUvs())
    for (std::size_t i = begin; i < end; ++i) vertices[i].v.uv = mesh.uvs[i];
  if (!light || part.shading != Shading::Gouraud) return;
  const ShadeContext front = scene.shadeContext(part, false);
  for (std::size_t i = begin; i < end; ++i) {
    if (!textured) {
      vertices[i].v.color = shadePoint(front, vertices[i].v.pWorld, vertices[i].v.nWorld);
      continue;
    }
    const SeparateColors c = separateColorsAt(front, vertices[i].v.pWorld, vertices[i].v.nWorld);
    vertices[i].v.color = c.primary;
    vertices[i].v.secondary = c.secondary;
  }
  if (!scene.settings.twoSided) return;
  const ShadeContext back = scene.shadeContext(part, true);
  const std::size_t n = vertices.size();
  for (std::size_t i = begin; i < end; ++i) {
    if (!textured) {
      backColors[i] = shadePoint(back, vertices[i].v.pWorld, -vertices[i].v.nWorld);
      continue;
    }
    const SeparateColors c = separateColorsAt(back, vertices[i].v.pWorld, -vertices[i].v.nWorld);
    backColors[i] = c.primary;
    backColors[n + i] = c.secondary;
  }
}

// Why the setup drops a triangle at once, or Kept.
enum class Drop {
  Kept,
  Degenerate,     // zero snapped area
  Culled,         // by the cull mode
  NoPixelCentre,  // covers no pixel centre of the image: none in its bounding box, or (render/tiled/
                  // triangle_cull.cpp) none of the few there (counted rasterized, as emitPiece does)
};

// The decision by facing (+1 front, −1 back, 0 for zero area): Degenerate, Culled by the cull mode, or Kept.
// Every path that drops triangles decides here (setupTriangle, the tiled renderer's first look in
// render/tiled/triangle_cull.cpp; its AVX-512 form is tested against this).
inline Drop facingDecision(int facing, CullMode cull) {
  if (facing == 0) return Drop::Degenerate;
  const bool culled = (cull == CullMode::Back && facing < 0) || (cull == CullMode::Front && facing > 0);
  return culled ? Drop::Culled : Drop::Kept;
}

// Per-triangle counters, summed into RenderStats.
struct SetupStats {
  std::uint64_t in = 0, culled = 0, clippedAway = 0, clipped = 0, degenerate = 0, rasterized = 0;
};

// Front faces have negative area in raster space (y down). A piece whose snapped area is zero or has the
// other sign is a sliver that snapping collapsed: it covers no pixel centre consistently, drop it.
template <class Emit>
inline void emitPiece(const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2, int facing,
                      const TriangleConstants& k, SetupStats& stats, Emit& emit) {
  const std::int64_t area2 = pipeline::signedArea2(s0, s1, s2);
  if (area2 != 0 && (area2 < 0) == (facing > 0)) {
    ++stats.rasterized;
    emit(s0, s1, s2, k);
  } else {
    ++stats.degenerate;
  }
}

// setupTriangle's clipping path: a triangle with a vertex outside the view volume, clipped (copies: the
// back colours of two-sided Gouraud, when given, replace the front ones), then each triangle of the clipped
// polygon's fan in raster space. Kept out of line: it is rare, and its polygon would weigh on the common
// path's stack frame.
template <class Emit>
[[gnu::noinline]] void setupClippedTriangle(const ClipVertex& va, const ClipVertex& vb, const ClipVertex& vc,
                                            const glm::vec3* backColors, const glm::vec3* backSecondaries, std::uint32_t i0, std::uint32_t i1,
                                            std::uint32_t i2, float guardBand, int w, int h, int facing,
                                            TriangleConstants k, SetupStats& stats, Emit& emit) {
  ClipVertex a = va, b = vb, c = vc;
  if (backColors) {
    a.v.color = backColors[i0];
    b.v.color = backColors[i1];
    c.v.color = backColors[i2];
  }
  if (backSecondaries) {
    a.v.secondary = backSecondaries[i0];
    b.v.secondary = backSecondaries[i1];
    c.v.secondary = backSecondaries[i2];
  }
  pipeline::ClippedPolygon polygon;
  const pipeline::ClipResult clip = pipeline::clipTriangle(a, b, c, guardBand, polygon);
  if (clip == pipeline::ClipResult::Outside) {
    ++stats.clippedAway;
    return;
  }
  if (clip == pipeline::ClipResult::Clipped) {
    ++stats.clipped;
    k.clipped = true;
  }
  const ScreenVertex s0 = pipeline::toScreen(polygon.v[0], w, h);
  ScreenVertex s1 = pipeline::toScreen(polygon.v[1], w, h);
  for (int i = 2; i < polygon.count; ++i) {
    const ScreenVertex s2 = pipeline::toScreen(polygon.v[i], w, h);
    emitPiece(s0, s1, s2, facing, k, stats, emit);
    s1 = s2;
  }
}

// Sets up triangle t of a part and calls emit(s0, s1, s2, constants) for each piece of it to rasterize
// (one, or the fan of its clipped polygon), in order. Optional: vertices projected in advance
// (pipeline::transformAndProject), the flat colours {front, back} computed in advance, and
// unitFaceNormal = false for a caller that normalises faceCross itself (then nGeometric is left at its
// default).
template <class Emit>
void setupTriangle(const PreparedScene& scene, const PreparedPart& part, const ShadeContext& front,
                   const ShadeContext& back, std::span<const ClipVertex> vertices,
                   std::span<const glm::vec3> backColors, std::size_t t, float guardBand, SetupStats& stats,
                   Emit&& emit, std::span<const pipeline::ScreenPosition> screen = {},
                   std::span<const std::uint8_t> inside = {}, const glm::vec3* flatColors = nullptr,
                   bool unitFaceNormal = true) {
  ++stats.in;
  const std::vector<std::uint32_t>& indices = part.mesh->indices;
  const std::uint32_t i0 = indices[3 * t], i1 = indices[3 * t + 1], i2 = indices[3 * t + 2];
  if (i0 >= vertices.size() || i1 >= vertices.size() || i2 >= vertices.size()) {
    ++stats.degenerate;
    return;
  }
  const ClipVertex &va = vertices[i0], &vb = vertices[i1], &vc = vertices[i2];

  // Facing and culling, decided once for the whole triangle. A triangle inside the clip volume (drawn
  // without clipping, the common case) faces by the sign of its snapped window-space area, as OpenGL
  // defines facing (OpenGL 2.1 section 3.5.1, equation 3.6) and as llvmpipe computes it on its fixed-point
  // coordinates; one that needs clipping by the sign of det[x y w] of its clip-space vertices, which is the
  // sign of its window-space area wherever it is visible. Vertices projected in advance
  // (pipeline::transformAndProject) are used as they are: the same values.
  const int w = scene.image.width, h = scene.image.height;
  const bool projected = !screen.empty();
  const bool allInside = projected ? (inside[i0] && inside[i1] && inside[i2])
                                   : (pipeline::insideClipVolume(va.pClip, guardBand) &&
                                      pipeline::insideClipVolume(vb.pClip, guardBand) &&
                                      pipeline::insideClipVolume(vc.pClip, guardBand));
  pipeline::ScreenPosition p0{}, p1{}, p2{};
  int facing;
  if (allInside) {
    p0 = projected ? screen[i0] : pipeline::project(va.pClip, w, h);
    p1 = projected ? screen[i1] : pipeline::project(vb.pClip, w, h);
    p2 = projected ? screen[i2] : pipeline::project(vc.pClip, w, h);
    facing = pipeline::snappedFacing(p0, p1, p2);
  } else {
    facing = pipeline::clipSpaceFacing(va.pClip, vb.pClip, vc.pClip);
  }
  switch (facingDecision(facing, scene.settings.cull)) {
    case Drop::Degenerate: ++stats.degenerate; return;
    case Drop::Culled: ++stats.culled; return;
    default: break;
  }

  // Two-sided lighting: a back face is lit from its other side, with the back material.
  TriangleConstants k;
  k.back = scene.settings.twoSided && facing < 0;
  k.normalSign = k.back ? -1.0f : 1.0f;
  const bool backColorsUsed = k.back && part.shading == Shading::Gouraud;
  // With maps the back secondaries follow the primaries (processVertices).
  const glm::vec3* backSecondaries =
      backColorsUsed && backColors.size() == 2 * vertices.size() ? backColors.data() + vertices.size() : nullptr;
  // Gouraud colours are per vertex: no use for the face normal.
  if (part.shading != Shading::Gouraud) {
    k.faceCross = glm::cross(vb.v.pWorld - va.v.pWorld, vc.v.pWorld - va.v.pWorld);
    if (unitFaceNormal || (part.shading == Shading::Flat && !flatColors))
      k.nGeometric = faceNormalWorld(va.v.pWorld, vb.v.pWorld, vc.v.pWorld);
  }
  if (part.shading == Shading::Flat && flatColors) {
    k.flatColor = flatColors[k.back ? 1 : 0];  // computed in advance: {front, back}
  } else if (part.shading == Shading::Flat) {
    const FlatPoint f = flatPoint(va.v.pWorld, vb.v.pWorld, vc.v.pWorld, k.normalSign);
    const ShadeContext& c = k.back ? back : front;
    if (c.maps.any()) {
      const SeparateColors colors = separateColorsAt(c, f.pWorld, f.nWorld);
      k.flatColor = colors.primary;
      k.flatSecondary = colors.secondary;
    } else {
      k.flatColor = shadePoint(c, f.pWorld, f.nWorld);
    }
  }

  // A triangle inside the view volume: no clipping.
  if (allInside) {
    ScreenVertex s0 = pipeline::screenVertex(p0, va.v), s1 = pipeline::screenVertex(p1, vb.v),
                 s2 = pipeline::screenVertex(p2, vc.v);
    if (backColorsUsed) {
      s0.v.color = backColors[i0];
      s1.v.color = backColors[i1];
      s2.v.color = backColors[i2];
    }
    if (backSecondaries) {
      s0.v.secondary = backSecondaries[i0];
      s1.v.secondary = backSecondaries[i1];
      s2.v.secondary = backSecondaries[i2];
    }
    return emitPiece(s0, s1, s2, facing, k, stats, emit);
  }
  setupClippedTriangle(va, vb, vc, backColorsUsed ? backColors.data() : nullptr, backSecondaries, i0, i1, i2, guardBand,
                       w, h, facing, k, stats, emit);
}

inline void addSetupStats(const SetupStats& s, RenderStats& r) {
  r.trianglesIn += s.in;
  r.trianglesCulled += s.culled;
  r.trianglesClippedAway += s.clippedAway;
  r.trianglesClipped += s.clipped;
  r.trianglesDegenerate += s.degenerate;
  r.trianglesRasterized += s.rasterized;
}

}  // namespace phong::render
