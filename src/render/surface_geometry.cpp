// The geometry of the visible surface at a pixel (surface_geometry.h).
#include "render/surface_geometry.h"

#include <algorithm>
#include <limits>
#include <string>
#include <type_traits>

#include "phong/error.h"
#include "render/scanline_frame.h"
#include "render/view_depth.h"

namespace phong::render {

namespace {

// surfaceGeometry's normal, for the batch's loop too.
glm::vec3 surfaceNormal(const PreparedScene& scene, const PreparedPart& part, const TriangleConstants& k,
                        const glm::vec3& nWorld) {
  switch (part.shading) {
    case Shading::Phong: return phongPixelNormal(nWorld, scene.settings.normalize, k);
    // Gouraud lights the vertices, not the pixel: its normal is the interpolated one, renormalised (the
    // setup leaves it no face normal: where the vertex normals cancel, (0, 0, 1) with the sign).
    case Shading::Gouraud: return phongPixelNormal(nWorld, true, k);
    case Shading::Flat: return k.normalSign * k.nGeometric;  // flatPoint's normal
  }
  return glm::vec3(0.0f);
}

}  // namespace

SurfaceGeometry surfaceGeometry(const PreparedScene& scene, const PreparedPart& part, std::size_t t,
                                const TriangleConstants& k, float z, const glm::vec3& pWorld, const glm::vec3& nWorld,
                                bool normal) {
  SurfaceGeometry g;
  g.windowDepth = z;
  g.viewDepth = static_cast<float>(viewDepthOf(scene.camera, pWorld));
  g.objectId = static_cast<std::uint32_t>(part.object);
  g.triangleId = part.firstTriangle + static_cast<std::uint32_t>(t);
  if (normal) g.normal = surfaceNormal(scene, part, k, nWorld);
  return g;
}

void checkGeometryOutputs(const GeometryOutputs& out, int width, int height) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  auto check = [&](std::size_t size, const char* name) {
    if (size == 0 || size == pixels) return;
    throw Error(ErrorCode::Usage, "", std::string("GeometryOutputs::") + name,
                "a span of " + std::to_string(size) + " elements for a " + std::to_string(width) + "x" +
                    std::to_string(height) + " image (" + std::to_string(pixels) + " pixels, or empty)");
  };
  check(out.viewDepth.size(), "viewDepth");
  check(out.objectId.size(), "objectId");
  check(out.triangleId.size(), "triangleId");
  check(out.normal.size(), "normal");
  check(out.windowDepth.size(), "windowDepth");
}

void GeometryBatch::begin(const PreparedScene& scene, const GeometryOutputs& out, bool normal) {
  scene_ = &scene;
  viewDepths_ = out.viewDepth.empty() ? nullptr : out.viewDepth.data();
  windowDepths_ = out.windowDepth.empty() ? nullptr : out.windowDepth.data();
  objectIds_ = out.objectId.empty() ? nullptr : out.objectId.data();
  triangleIds_ = out.triangleId.empty() ? nullptr : out.triangleId.data();
  normals_ = normal && !out.normal.empty() ? out.normal.data() : nullptr;
  width_ = static_cast<std::size_t>(scene.image.width);
}

void GeometryBatch::add(const PreparedPart& part, std::size_t t, const std::int32_t X[3], const std::int32_t Y[3],
                        const float* record, int x0, int x1, int y0, int y1, const VisiblePixels& visible) {
  if (normals_)
    walk<true>(part, t, X, Y, record, x0, x1, y0, y1, visible);
  else
    walk<false>(part, t, X, Y, record, x0, x1, y0, y1, visible);
}

template <bool kNormal>
void GeometryBatch::walk(const PreparedPart& part, std::size_t t, const std::int32_t X[3], const std::int32_t Y[3],
                         const float* record, int x0, int x1, int y0, int y1, const VisiblePixels& visible) {
  // The walk of the position alone when no normal is wanted: its components get the same arithmetic.
  using V = std::conditional_t<kNormal, SurfaceVaryings, PositionVaryings>;
  using Walk = raster::BasicScanlineTriangle<V>;
  pipeline::ScreenVertex s[3];  // only what the walk of V reads
  for (int i = 0; i < 3; ++i) {
    const float* v = record + PieceRecord::kVertexFloats * i;
    s[i].X = X[i];
    s[i].Y = Y[i];
    s[i].x = static_cast<float>(static_cast<double>(s[i].X) / pipeline::kSubpixelScale);  // as pipeline::screenVertex
    s[i].y = static_cast<float>(static_cast<double>(s[i].Y) / pipeline::kSubpixelScale);
    s[i].z = v[0];
    s[i].invW = v[1];
    s[i].v.pWorld = glm::vec3(v[2], v[3], v[4]);
    if constexpr (kNormal)
      s[i].v.nWorld = glm::vec3(record[PieceRecord::kNormals + 3 * i], record[PieceRecord::kNormals + 3 * i + 1],
                                record[PieceRecord::kNormals + 3 * i + 2]);
  }
  TriangleConstants k{};
  if constexpr (kNormal) {
    k.nGeometric = glm::vec3(record[PieceRecord::kNormals + 9], record[PieceRecord::kNormals + 10],
                             record[PieceRecord::kNormals + 11]);
    k.normalSign = record[PieceRecord::kNormalSign];
  }
  const std::uint32_t objectId = static_cast<std::uint32_t>(part.object);
  const std::uint32_t triangleId = part.firstTriangle + static_cast<std::uint32_t>(t);
  const Walk walk(s[0], s[1], s[2], scene_->settings.interpolation);  // as drawScanlineFrame makes it
  for (int y = y0; y < y1; ++y) {
    const std::uint32_t* ids =
        visible.ids ? visible.ids + static_cast<std::size_t>(y - visible.y0) * visible.stride - visible.x0 : nullptr;
    int x = x0;
    if (ids)
      while (x < x1 && ids[x] != visible.id) ++x;
    if (x == x1) continue;
    const typename Walk::CoveredRow ends = walk.coveredRow(y);  // the walk's edges at the row, once
    const std::size_t first = static_cast<std::size_t>(y) * width_;
    for (; x < x1; ++x) {
      if (ids && ids[x] != visible.id) continue;
      float z;
      V v;
      Walk::atCovered(ends, x, z, v);
      const std::size_t i = first + static_cast<std::size_t>(x);
      if (viewDepths_) viewDepths_[i] = static_cast<float>(viewDepthOf(scene_->camera, v.pWorld));
      if (windowDepths_) windowDepths_[i] = z;
      if (objectIds_) objectIds_[i] = objectId;
      if (triangleIds_) triangleIds_[i] = triangleId;
      if constexpr (kNormal) normals_[i] = surfaceNormal(*scene_, part, k, v.nWorld);
    }
  }
}

}  // namespace phong::render
