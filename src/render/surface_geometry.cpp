// The geometry of the visible surface at a pixel (surface_geometry.h).
#include "render/surface_geometry.h"

#include <algorithm>
#include <limits>
#include <string>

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
  out_ = &out;
  normal_ = normal;
  pieces_.clear();
  rows_.clear();
  runs_.clear();
}

void GeometryBatch::add(const PreparedPart& part, std::size_t t, const std::int32_t X[3], const std::int32_t Y[3],
                        const float* record, int x0, int x1, int y0, int y1, const VisiblePixels& visible) {
  pipeline::ScreenVertex s[3];
  for (int i = 0; i < 3; ++i) {
    const float* v = record + PieceRecord::kVertexFloats * i;
    s[i].X = X[i];
    s[i].Y = Y[i];
    s[i].x = static_cast<float>(static_cast<double>(s[i].X) / pipeline::kSubpixelScale);  // as pipeline::screenVertex
    s[i].y = static_cast<float>(static_cast<double>(s[i].Y) / pipeline::kSubpixelScale);
    s[i].z = v[0];
    s[i].invW = v[1];
    s[i].v = pipeline::Varyings{{v[2], v[3], v[4]}, glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)};
    if (normal_)
      s[i].v.nWorld = glm::vec3(record[PieceRecord::kNormals + 3 * i], record[PieceRecord::kNormals + 3 * i + 1],
                                record[PieceRecord::kNormals + 3 * i + 2]);
  }
  Piece piece{&part, t, TriangleConstants{}};
  if (normal_) {
    piece.k.nGeometric = glm::vec3(record[PieceRecord::kNormals + 9], record[PieceRecord::kNormals + 10],
                                   record[PieceRecord::kNormals + 11]);
    piece.k.normalSign = record[PieceRecord::kNormalSign];
  }
  const auto pieceIndex = static_cast<std::uint32_t>(pieces_.size());
  pieces_.push_back(piece);
  const Walk walk(s[0], s[1], s[2], scene_->settings.interpolation);  // as drawScanlineFrame makes it
  for (int y = y0; y < y1; ++y) {
    const std::uint32_t* ids =
        visible.ids ? visible.ids + static_cast<std::size_t>(y - visible.y0) * visible.stride - visible.x0 : nullptr;
    int x = x0;
    if (ids)
      while (x < x1 && ids[x] != visible.id) ++x;
    if (x == x1) continue;
    const auto row = static_cast<std::uint32_t>(rows_.size());
    rows_.push_back({walk.coveredRow(y), y, pieceIndex});  // the walk's edges at the row, once
    while (x < x1) {  // the row's runs of the piece's pixels
      int end = x + 1;
      if (ids)
        while (end < x1 && ids[end] == visible.id) ++end;
      else
        end = x1;
      runs_.push_back({x, end, row});
      x = end;
      if (ids)
        while (x < x1 && ids[x] != visible.id) ++x;
    }
  }
}

void GeometryBatch::finish() {
  // surfaceGeometry's values, written as writeGeometry would, in one loop without calls: the
  // outputs' pointers and the choice of what to write are the loop's constants.
  const GeometryOutputs& out = *out_;
  const std::size_t width = static_cast<std::size_t>(scene_->image.width);
  float* const viewDepths = out.viewDepth.empty() ? nullptr : out.viewDepth.data();
  float* const windowDepths = out.windowDepth.empty() ? nullptr : out.windowDepth.data();
  std::uint32_t* const objectIds = out.objectId.empty() ? nullptr : out.objectId.data();
  std::uint32_t* const triangleIds = out.triangleId.empty() ? nullptr : out.triangleId.data();
  glm::vec3* const normals = out.normal.empty() ? nullptr : out.normal.data();
  for (const Run& run : runs_) {
    const Row& row = rows_[run.row];
    const Piece& piece = pieces_[row.piece];
    const std::uint32_t objectId = static_cast<std::uint32_t>(piece.part->object);
    const std::uint32_t triangleId = piece.part->firstTriangle + static_cast<std::uint32_t>(piece.t);
    const std::size_t first = static_cast<std::size_t>(row.y) * width;
    for (int x = run.x0; x < run.x1; ++x) {
      float z;
      SurfaceVaryings v;
      Walk::atCovered(row.ends, x, z, v);
      const std::size_t i = first + static_cast<std::size_t>(x);
      if (viewDepths) viewDepths[i] = static_cast<float>(viewDepthOf(scene_->camera, v.pWorld));
      if (windowDepths) windowDepths[i] = z;
      if (objectIds) objectIds[i] = objectId;
      if (triangleIds) triangleIds[i] = triangleId;
      if (normals) normals[i] = surfaceNormal(*scene_, *piece.part, piece.k, v.nWorld);
    }
  }
}

}  // namespace phong::render
