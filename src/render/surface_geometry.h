// The geometry of the visible surface at a pixel — window and view depth, the object and triangle ids, the
// normal the pixel was lit with (phong/render.h's GeometryOutputs, phong/aov.h's AovBuffers): one definition,
// which renderAovs, the scanline frame and the tiled frame's geometry pass all use, so that their values
// agree to the bit.
//
// Every value comes from what the reference's scanline walk (raster/scanline/scanline.h) interpolates at the
// pixel centre. The scanline frame and renderAovs have that from the walk itself. The tiled frame
// interpolates with planes of its own (render/tiled/attribute_planes.h); its geometry pass hands the pieces
// it shows, as the shared setup emitted them (PieceRecord), to a GeometryBatch, which walks them as the
// reference does (BasicScanlineTriangle::coveredRow and atCovered: draw()'s arithmetic at the pixels the tiled
// frame found them visible at). All of it is compiled once, for the baseline, not in the fast path's
// per-target objects: the walk's arithmetic inlined into an FMA target could be contracted and round
// differently.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "phong/render.h"
#include "pipeline/viewport.h"
#include "raster/scanline/scanline.h"
#include "render/prepared_scene.h"
#include "render/triangle_setup.h"

namespace phong::render {

// One pixel's values of GeometryOutputs.
struct SurfaceGeometry {
  float windowDepth = 1.0f, viewDepth = 0.0f;
  std::uint32_t objectId = kNoId, triangleId = kNoId;
  glm::vec3 normal{0.0f};
};

// At a pixel where the walk interpolated the window depth z and the world position and normal of triangle t
// of `part`, which the setup gave the constants k (render/triangle_setup.h). The normal is the one the pixel is lit
// with: Phong's N_X as phongPixelNormal makes it (render.normalize), Gouraud's interpolated vertex normal
// renormalised, flat's face normal; each with the back-face sign of two-sided lighting (left 0 unless
// `normal`). Not inline: one compiled copy for every caller.
SurfaceGeometry surfaceGeometry(const PreparedScene& scene, const PreparedPart& part, std::size_t t,
                                const TriangleConstants& k, float z, const glm::vec3& pWorld, const glm::vec3& nWorld,
                                bool normal = true);

// The part of the Varyings the geometry needs, for the reference's walk of them alone (raster/scanline.h's
// BasicScanlineTriangle): the world position and normal, with the Varyings' operations, component by
// component — so each gets exactly the arithmetic it gets in the walk of all of them.
struct SurfaceVaryings {
  glm::vec3 pWorld{0.0f}, nWorld{0.0f};

  SurfaceVaryings() = default;
  SurfaceVaryings(const glm::vec3& p, const glm::vec3& n) : pWorld(p), nWorld(n) {}
  explicit SurfaceVaryings(const pipeline::Varyings& v) : pWorld(v.pWorld), nWorld(v.nWorld) {}
};
inline SurfaceVaryings operator+(const SurfaceVaryings& a, const SurfaceVaryings& b) {
  return {a.pWorld + b.pWorld, a.nWorld + b.nWorld};
}
inline SurfaceVaryings operator-(const SurfaceVaryings& a, const SurfaceVaryings& b) {
  return {a.pWorld - b.pWorld, a.nWorld - b.nWorld};
}
inline SurfaceVaryings operator*(const SurfaceVaryings& a, float s) { return {a.pWorld * s, a.nWorld * s}; }

// Throws phong::Error (Usage) unless every span of `out` is empty or holds width × height elements.
void checkGeometryOutputs(const GeometryOutputs& out, int width, int height);

// Whether `out` wants more than the ids (those need no interpolation).
inline bool wantsSurface(const GeometryOutputs& out) {
  return !out.viewDepth.empty() || !out.normal.empty() || !out.windowDepth.empty();
}

// Pixel i of the outputs that are wanted: g, or the background's values.
inline void writeGeometry(const GeometryOutputs& out, std::size_t i, const SurfaceGeometry& g) {
  if (!out.viewDepth.empty()) out.viewDepth[i] = g.viewDepth;
  if (!out.objectId.empty()) out.objectId[i] = g.objectId;
  if (!out.triangleId.empty()) out.triangleId[i] = g.triangleId;
  if (!out.normal.empty()) out.normal[i] = g.normal;
  if (!out.windowDepth.empty()) out.windowDepth[i] = g.windowDepth;
}
// Pixels [i, i + n) of the outputs that are wanted: the background's values.
inline void writeBackground(const GeometryOutputs& out, std::size_t i, std::size_t n) {
  auto fill = [&](auto span, auto value) {
    if (!span.empty()) std::fill(span.begin() + i, span.begin() + i + n, value);
  };
  fill(out.viewDepth, std::numeric_limits<float>::infinity());
  fill(out.objectId, kNoId);
  fill(out.triangleId, kNoId);
  fill(out.normal, glm::vec3(0.0f));
  fill(out.windowDepth, 1.0f);
}
inline void clearGeometry(const GeometryOutputs& out, std::size_t pixels) { writeBackground(out, 0, pixels); }

// What the reference's walk of a piece needs besides its snapped positions, as the tiled setup keeps it for
// each piece of a frame that wants more than the ids (floats, in the order of the three snapped vertices
// given with it): per vertex window depth, 1/w and world position; then, when the normal is wanted, per
// vertex the world normal, and the setup's face normal and back-face sign (TriangleConstants).
struct PieceRecord {
  static constexpr int kVertexFloats = 5;  // z, 1/w, pWorld
  static constexpr int kNormals = 3 * kVertexFloats;  // nWorld × 3, nGeometric, normalSign
  static constexpr int kNormalSign = kNormals + 12;
  static int floats(bool normal) { return normal ? kNormalSign + 1 : kNormals; }
  // Writes the record of the piece (s0, s1, s2) set up with constants k.
  static void write(const pipeline::ScreenVertex* const s[3], const TriangleConstants& k, bool normal, float* out) {
    for (int i = 0; i < 3; ++i) {
      float* v = out + kVertexFloats * i;
      v[0] = s[i]->z;
      v[1] = s[i]->invW;
      for (int c = 0; c < 3; ++c) v[2 + c] = s[i]->v.pWorld[c];
      if (!normal) continue;
      for (int c = 0; c < 3; ++c) out[kNormals + 3 * i + c] = s[i]->v.nWorld[c];
    }
    if (!normal) return;
    for (int c = 0; c < 3; ++c) out[kNormals + 9 + c] = k.nGeometric[c];
    out[kNormalSign] = k.normalSign;
  }
};

// Which pixels a piece is to write: those whose entry in `ids` is `id` — pixel (x, y) at
// ids[(y − y0)·stride + x − x0] — or, with ids null, every pixel of the rectangle.
struct VisiblePixels {
  const std::uint32_t* ids = nullptr;
  std::size_t stride = 0;
  int x0 = 0, y0 = 0;
  std::uint32_t id = 0;
};

// The world position alone, for a walk without normals: the same operations on it as SurfaceVaryings'.
struct PositionVaryings {
  glm::vec3 pWorld{0.0f};

  PositionVaryings() = default;
  explicit PositionVaryings(const glm::vec3& p) : pWorld(p) {}
  explicit PositionVaryings(const pipeline::Varyings& v) : pWorld(v.pWorld) {}
};
inline PositionVaryings operator+(const PositionVaryings& a, const PositionVaryings& b) {
  return PositionVaryings(a.pWorld + b.pWorld);
}
inline PositionVaryings operator-(const PositionVaryings& a, const PositionVaryings& b) {
  return PositionVaryings(a.pWorld - b.pWorld);
}
inline PositionVaryings operator*(const PositionVaryings& a, float s) { return PositionVaryings(a.pWorld * s); }

// The reference's walk of the pieces a tile shows, at the tile's visible pixels (the tiled frame's geometry
// pass): each piece walked as it is added, row by row — each row's span ends computed once — and its pixels
// written as they are found. The values are the walk's (draw()'s, by its own functions) and surfaceGeometry's.
// The pixels of a piece and of the pieces after it do not wait on each other: nothing is read back from
// memory between them (queuing the rows and runs in vectors, as a first version did, cost more in stores
// and reloads than it won; docs/performance.md, "Geometry beside the colours").
class GeometryBatch {
 public:
  // Starts a batch of pieces of `scene`, for `out` (normal: the normals are wanted).
  void begin(const PreparedScene& scene, const GeometryOutputs& out, bool normal);
  // The piece of triangle t of `part` whose snapped vertices are (X[i], Y[i]), with the PieceRecord `record`
  // of those vertices in that order: its pixels in the rectangle [x0, x1) × [y0, y1) that `visible` keeps
  // (which it must cover), written.
  void add(const PreparedPart& part, std::size_t t, const std::int32_t X[3], const std::int32_t Y[3],
           const float* record, int x0, int x1, int y0, int y1, const VisiblePixels& visible);
  // Ends the batch (every pixel added is written by then).
  void finish() {}

 private:
  template <bool kNormal>
  void walk(const PreparedPart& part, std::size_t t, const std::int32_t X[3], const std::int32_t Y[3],
            const float* record, int x0, int x1, int y0, int y1, const VisiblePixels& visible);

  const PreparedScene* scene_ = nullptr;
  float* viewDepths_ = nullptr;  // the outputs wanted (null: not)
  float* windowDepths_ = nullptr;
  std::uint32_t* objectIds_ = nullptr;
  std::uint32_t* triangleIds_ = nullptr;
  glm::vec3* normals_ = nullptr;
  std::size_t width_ = 0;
};

}  // namespace phong::render
