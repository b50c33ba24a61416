// The renderer: the only place that knows every stage (include/phong/render.h, docs/architecture.md).
//
// Per frame, for each mesh part of each object:
//   1. vertex stage     object → world (lighting) and clip (rasterization) space      pipeline/vertex_stage
//   2. per-vertex light Gouraud only: the model at each vertex                       render/shading
//   3. per triangle     facing and culling, flat colour at the centroid             pipeline/viewport
//   4. clipping         near, far and guard-band planes                             pipeline/clip
//   5. viewport         perspective divide, raster space, sub-pixel snapping         pipeline/viewport
//   6. rasterization    the scanline algorithm                                      raster/scanline
//   7. per pixel        depth test LESS, then the pixel's colour (Phong: the model) render/shading
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "phong/error.h"
#include "phong/render.h"
#include "pipeline/clip.h"
#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"
#include "raster/scanline/scanline.h"
#include "render/shading.h"

namespace phong {

namespace {

using pipeline::ClipVertex;
using pipeline::ScreenVertex;
using pipeline::Varyings;

// A mesh part ready to draw: its normals chosen by the object's normal mode, its settings resolved.
struct PreparedPart {
  std::shared_ptr<const Mesh> mesh;
  std::vector<glm::vec3> normalsObject;
  glm::mat4 worldFromObject{1.0f};
  lighting::SurfaceMaterial material;
  lighting::SurfaceMaterial backMaterial;  // two-sided lighting's back faces
  Shading shading = Shading::Phong;
  LightingModel lighting = LightingModel::Phong;
};

std::vector<glm::vec3> chooseNormals(const Mesh& mesh, NormalMode mode, const std::string& where,
                                     const std::string& sceneFile, const std::string& objectName) {
  if (mode == NormalMode::File && !mesh.hasNormals())
    throw Error(ErrorCode::InvalidValue, sceneFile, where,
                "normals \"file\" requested but " + objectName + " has no normals (use auto, average, area or angle)");
  return resolveVertexNormals(mesh, mode);
}

// What a pixel needs from its triangle, besides the interpolated varyings.
struct TriangleConstants {
  glm::vec3 flatColor{0.0f};  // flat: the colour at the centroid
  glm::vec3 nGeometric{0.0f, 0.0f, 1.0f};  // world, unit: a fallback where interpolated normals cancel
};

// Receives the rasterizer's pixels: the depth test, then the shading mode's colour.
struct PixelSink {
  Image& image;
  std::vector<float>& depth;
  RenderStats& stats;
  const render::ShadeContext* shade;  // the front or, for two-sided back faces, the back material
  Shading shading;
  TriangleConstants tri;
  float normalSign = 1.0f;  // −1 for back faces under two-sided lighting: they are lit with −N

  bool test(int x, int y, float z) {
    ++stats.fragments;
    return z < depth[static_cast<std::size_t>(y) * image.width + x];  // GL_LESS
  }

  void write(int x, int y, float z, const Varyings& v) {
    ++stats.pixelsShaded;
    depth[static_cast<std::size_t>(y) * image.width + x] = z;
    glm::vec3 color(0.0f);
    switch (shading) {
      case Shading::Flat: color = tri.flatColor; break;
      case Shading::Gouraud: color = v.color; break;
      case Shading::Phong: {
        // N_X renormalised: the interpolated normal is shorter than unit between differing vertex normals.
        const float len = glm::length(v.nWorld);
        const glm::vec3 nWorld = len > 0.0f && std::isfinite(len) ? v.nWorld / len : tri.nGeometric;
        color = render::shadePoint(*shade, v.pWorld, normalSign * nWorld);
        break;
      }
    }
    std::uint8_t* p = image.pixel(x, y);
    p[0] = lighting::quantize(color.r);
    p[1] = lighting::quantize(color.g);
    p[2] = lighting::quantize(color.b);
  }
};

}  // namespace

std::vector<glm::vec3> resolveVertexNormals(const Mesh& mesh, NormalMode mode) {
  switch (mode) {
    case NormalMode::Auto:
      return mesh.hasNormals() ? mesh.normals : generateVertexNormals(mesh, NormalWeighting::Average);
    case NormalMode::File: return mesh.hasNormals() ? mesh.normals : std::vector<glm::vec3>{};
    case NormalMode::Average: return generateVertexNormals(mesh, NormalWeighting::Average);
    case NormalMode::Area: return generateVertexNormals(mesh, NormalWeighting::Area);
    case NormalMode::Angle: return generateVertexNormals(mesh, NormalWeighting::Angle);
  }
  return {};
}

struct Renderer::Impl {
  ImageSettings imageSettings;
  RenderSettings settings;
  CameraMatrices camera;
  glm::vec3 Ga{0.2f};
  std::vector<lighting::LightSource> lights;
  std::vector<PreparedPart> parts;
  std::size_t triangles = 0;

  // Reused across frames.
  Image image;
  std::vector<float> depth;
  std::vector<ClipVertex> clipVertices;
  std::vector<glm::vec3> backColors;  // Gouraud with two-sided lighting: each vertex's back-face colour
  RenderStats stats;

  void drawPart(const PreparedPart& part);
};

Renderer::Renderer(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.imageSettings = scene.image;
  r.settings = scene.render;
  r.camera = resolveCamera(scene);
  r.Ga = scene.globalAmbient;
  for (const Light& light : resolveLights(scene, r.camera)) r.lights.push_back(lighting::prepareLight(light));

  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& object = scene.objects[o];
    for (const MeshPart& meshPart : object.parts) {
      PreparedPart part;
      part.mesh = meshPart.mesh;
      part.worldFromObject = object.transform.worldFromObject();
      // Blame the key that asked for the normals: the object's own, or render.normals.
      const std::string objectPath = object.where.empty() ? "objects[" + std::to_string(o) + "]" : object.where;
      const std::string where = object.normals ? objectPath + ".normals" : "render.normals (" + objectPath + ")";
      part.normalsObject =
          chooseNormals(*meshPart.mesh, object.normals.value_or(scene.render.normals), where,
                        scene.sourcePath, object.name);
      const int m = meshPart.material;
      const int materialCount = static_cast<int>(scene.materials.size());
      part.material =
          lighting::prepareMaterial(m >= 0 && m < materialCount ? scene.materials[m] : defaultMaterial());
      const int back = object.backMaterial.value_or(-1);
      part.backMaterial = back >= 0 && back < materialCount ? lighting::prepareMaterial(scene.materials[back])
                                                            : part.material;
      part.shading = object.shading.value_or(scene.render.shading);
      part.lighting = object.lighting.value_or(scene.render.lighting);
      r.triangles += meshPart.mesh->triangleCount();
      r.parts.push_back(std::move(part));
    }
  }
}

Renderer::~Renderer() = default;

const RenderStats& Renderer::stats() const { return impl_->stats; }
const CameraMatrices& Renderer::camera() const { return impl_->camera; }
std::size_t Renderer::triangleCount() const { return impl_->triangles; }

const Image& Renderer::render() {
  Impl& r = *impl_;
  const int w = r.imageSettings.width, h = r.imageSettings.height;
  if (r.image.width != w || r.image.height != h) r.image.resize(w, h);
  const std::uint8_t bg[3] = {lighting::quantize(r.imageSettings.background.r),
                              lighting::quantize(r.imageSettings.background.g),
                              lighting::quantize(r.imageSettings.background.b)};
  for (std::size_t i = 0; i < r.image.rgb.size(); i += 3) {
    r.image.rgb[i] = bg[0];
    r.image.rgb[i + 1] = bg[1];
    r.image.rgb[i + 2] = bg[2];
  }
  r.depth.assign(static_cast<std::size_t>(w) * h, 1.0f);  // the far plane: GL's glClearDepth(1)
  r.stats = RenderStats{};
  for (const PreparedPart& part : r.parts) r.drawPart(part);
  return r.image;
}

void Renderer::Impl::drawPart(const PreparedPart& part) {
  const Mesh& mesh = *part.mesh;
  const int w = imageSettings.width, h = imageSettings.height;
  const float guardBand = pipeline::guardBandFor(w, h);

  render::ShadeContext shade;
  shade.lights = lights;
  shade.material = part.material;
  shade.Ga = Ga;
  shade.model = part.lighting;
  shade.viewer = settings.viewer;
  shade.eyeWorld = camera.eyeWorld;
  shade.backwardWorld = camera.backwardWorld;

  // 1. The vertex stage.
  pipeline::transformVertices(mesh.positions, part.normalsObject, part.worldFromObject, camera.clipFromWorld,
                              clipVertices);

  render::ShadeContext shadeBack = shade;
  shadeBack.material = part.backMaterial;

  // 2. Gouraud: the model at every vertex, clamped (and with two-sided lighting also for the back side, as
  //    OpenGL computes both colours per vertex and lets the facing choose).
  if (part.shading == Shading::Gouraud) {
    for (ClipVertex& v : clipVertices) v.v.color = render::shadePoint(shade, v.v.pWorld, v.v.nWorld);
    if (settings.twoSided) {
      backColors.resize(clipVertices.size());
      for (std::size_t i = 0; i < clipVertices.size(); ++i)
        backColors[i] = render::shadePoint(shadeBack, clipVertices[i].v.pWorld, -clipVertices[i].v.nWorld);
    }
  }

  PixelSink sink{image, depth, stats, &shade, part.shading, {}};
  pipeline::ClippedPolygon polygon;
  const std::size_t vertexCount = clipVertices.size();
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    ++stats.trianglesIn;
    const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    if (i0 >= vertexCount || i1 >= vertexCount || i2 >= vertexCount) {
      ++stats.trianglesDegenerate;
      continue;
    }
    ClipVertex a = clipVertices[i0], b = clipVertices[i1], c = clipVertices[i2];

    // 3. Facing and culling, decided once for the whole triangle.
    const int facing = pipeline::clipSpaceFacing(a.pClip, b.pClip, c.pClip);
    if (facing == 0) {
      ++stats.trianglesDegenerate;
      continue;
    }
    if ((settings.cull == CullMode::Back && facing < 0) || (settings.cull == CullMode::Front && facing > 0)) {
      ++stats.trianglesCulled;
      continue;
    }
    // Two-sided lighting: a back face is lit from its other side, with the back material.
    const bool litFromBehind = settings.twoSided && facing < 0;
    sink.shade = litFromBehind ? &shadeBack : &shade;
    sink.normalSign = litFromBehind ? -1.0f : 1.0f;
    if (litFromBehind && part.shading == Shading::Gouraud) {
      a.v.color = backColors[i0];
      b.v.color = backColors[i1];
      c.v.color = backColors[i2];
    }
    const glm::vec3 n = glm::cross(b.v.pWorld - a.v.pWorld, c.v.pWorld - a.v.pWorld);
    const float nLen = glm::length(n);
    sink.tri.nGeometric = nLen > 0.0f ? n / nLen : glm::vec3(0.0f, 0.0f, 1.0f);
    if (part.shading == Shading::Flat) {
      const glm::vec3 centroid = (a.v.pWorld + b.v.pWorld + c.v.pWorld) / 3.0f;
      sink.tri.flatColor = render::shadePoint(*sink.shade, centroid, sink.normalSign * sink.tri.nGeometric);
    }

    // 4. Clipping.
    const pipeline::ClipResult clip = pipeline::clipTriangle(a, b, c, guardBand, polygon);
    if (clip == pipeline::ClipResult::Outside) {
      ++stats.trianglesClippedAway;
      continue;
    }
    if (clip == pipeline::ClipResult::Clipped) ++stats.trianglesClipped;

    // 5.–7. Each triangle of the clipped polygon's fan, in raster space.
    const ScreenVertex s0 = pipeline::toScreen(polygon.v[0], w, h);
    ScreenVertex s1 = pipeline::toScreen(polygon.v[1], w, h);
    for (int i = 2; i < polygon.count; ++i) {
      const ScreenVertex s2 = pipeline::toScreen(polygon.v[i], w, h);
      // Front faces have negative area in raster space (y down). A piece whose snapped area is zero or has
      // the other sign is a sliver that snapping collapsed: it covers no pixel centre consistently, drop it.
      const std::int64_t area2 = pipeline::signedArea2(s0, s1, s2);
      if (area2 != 0 && (area2 < 0) == (facing > 0)) {
        ++stats.trianglesRasterized;
        raster::rasterizeScanline(s0, s1, s2, settings.interpolation, w, h, sink);
      } else {
        ++stats.trianglesDegenerate;
      }
      s1 = s2;
    }
  }
}

Image renderScene(const Scene& scene, RenderStats* stats) {
  Renderer renderer(scene);
  Image image = renderer.render();
  if (stats) *stats = renderer.stats();
  return image;
}

}  // namespace phong
