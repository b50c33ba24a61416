// The Renderer (include/phong/render.h): the only place that knows every stage (docs/architecture.md).
//
// Per frame, for each mesh part of each object:
//   1. vertex stage     object → world (lighting) and clip space                   pipeline/vertex_stage
//   2. per-vertex light Gouraud only: the model at each vertex                     render/triangle_setup
//   3. per triangle     facing and culling, flat colour at the centroid           render/triangle_setup
//   4. clipping         near, far and guard-band planes                           pipeline/clip
//   5. viewport         perspective divide, raster space, sub-pixel snapping       pipeline/viewport
//   6. rasterization    scanline (raster/scanline) or tiled (raster/tiled)         render/*_frame.cpp
//   7. per pixel        depth test LESS, then the pixel's colour (Phong: the model) render/shading
#include "phong/render.h"

#include <string>

#include "phong/error.h"
#include "phong/scene_io.h"
#include "render/frame.h"
#include "render/prepared_scene.h"
#include "render/surface_geometry.h"

namespace phong {

struct Renderer::Impl {
  Scene source;  // what the scene was prepared from (meshes shared): setCamera re-resolves its camera
  render::PreparedScene scene;
  std::unique_ptr<render::FrameRenderer> frame;
  bool tiled = false;
  Image image;
  RenderStats stats;
  SimdTarget simd = SimdTarget::Scalar;

  // One frame into `view` (the scene's image size) and the spans of `geometry` (checked), with fresh stats.
  void draw(const ImageView& view, const GeometryOutputs& geometry) {
    stats = RenderStats{};
    stats.simd = simd;
    stats.rasterizer = tiled ? Rasterizer::Tiled : Rasterizer::Scanline;
    frame->render(scene, view, stats, geometry);
  }

  // The image the Renderer owns, sized for the scene.
  ImageView ownImage() {
    const int w = scene.image.width, h = scene.image.height;
    if (image.width != w || image.height != h) image.resize(w, h);
    return image.view();
  }
};

Renderer::Renderer(const Scene& scene, const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->scene = render::prepareScene(scene);
  impl_->source = scene;
  if (options.rasterizer == Rasterizer::Scanline) {
    impl_->frame = render::makeScanlineRenderer();
  } else {
    impl_->simd = options.simd ? checkedSimdTarget(*options.simd, "simd") : defaultSimdTarget();
    impl_->frame = render::makeTiledRenderer(options.threads, impl_->simd);
    impl_->tiled = true;
  }
}

Renderer::~Renderer() = default;

void Renderer::setScene(const Scene& scene) {
  impl_->scene = render::prepareScene(scene);
  impl_->source = scene;
}

void Renderer::setCamera(const CameraSettings& camera) {
  Impl& r = *impl_;
  r.source.camera = camera;
  render::prepareCamera(r.source, r.scene);
}

void Renderer::update(const Scene& scene) {
  Impl& r = *impl_;
  if (scene == r.source) return;
  Scene sameCamera = scene;  // meshes shared: a copy of the small parts only
  sameCamera.camera = r.source.camera;
  if (sameCamera == r.source) {
    Scene cameraOnly;  // checkScene of the camera alone: the objects were checked when they were prepared
    cameraOnly.image = scene.image;
    cameraOnly.camera = scene.camera;
    checkScene(cameraOnly);
    setCamera(scene.camera);
    return;
  }
  checkScene(scene);
  setScene(scene);
}

const RenderStats& Renderer::stats() const { return impl_->stats; }
const CameraMatrices& Renderer::camera() const { return impl_->scene.camera; }
std::size_t Renderer::triangleCount() const { return impl_->scene.triangles; }

const Image& Renderer::render() { return render(GeometryOutputs{}); }

const Image& Renderer::render(const GeometryOutputs& geometry) {
  Impl& r = *impl_;
  render::checkGeometryOutputs(geometry, r.scene.image.width, r.scene.image.height);
  r.draw(r.ownImage(), geometry);
  return r.image;
}

void Renderer::renderInto(std::span<std::uint8_t> rgb, std::size_t rowBytes) { renderInto(rgb, rowBytes, {}); }

void Renderer::renderInto(std::span<std::uint8_t> rgb, std::size_t rowBytes, const GeometryOutputs& geometry) {
  Impl& r = *impl_;
  const int w = r.scene.image.width, h = r.scene.image.height;
  const std::size_t packed = static_cast<std::size_t>(w) * 3;
  if (rowBytes == 0) rowBytes = packed;
  if (rowBytes < packed)
    throw Error(ErrorCode::Usage, "", "renderInto",
                "rows of " + std::to_string(rowBytes) + " bytes cannot hold " + std::to_string(w) + " RGB8 pixels");
  const std::size_t needed = h > 0 ? rowBytes * static_cast<std::size_t>(h - 1) + packed : 0;
  if (rgb.size() < needed)
    throw Error(ErrorCode::Usage, "", "renderInto",
                "a buffer of " + std::to_string(rgb.size()) + " bytes is too small for " + std::to_string(w) + "x" +
                    std::to_string(h) + " RGB8 pixels (" + std::to_string(needed) + " bytes)");
  render::checkGeometryOutputs(geometry, w, h);
  r.draw(ImageView{rgb.data(), w, h, rowBytes}, geometry);
}

Image renderScene(const Scene& scene, RenderStats* stats, const RenderOptions& options) {
  Renderer renderer(scene, options);
  Image image = renderer.render();
  if (stats) *stats = renderer.stats();
  return image;
}

}  // namespace phong
