// The two ways to draw a prepared scene into an image: the scanline reference and the tiled renderer.
// They share everything but rasterization (render/triangle_setup.h, render/shading.h).
#pragma once

#include <memory>

#include "phong/image.h"
#include "phong/render.h"
#include "phong/simd.h"
#include "render/prepared_scene.h"

namespace phong::render {

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Draws one frame into `image` (of the scene's image size) and fills `stats`; writes the geometry of its
  // visible surface into the spans of `geometry` that are not empty (each of the image's size: the Renderer
  // checks), by render/surface_geometry.h.
  virtual void render(const PreparedScene& scene, const ImageView& image, RenderStats& stats,
                      const GeometryOutputs& geometry) = 0;
};

std::unique_ptr<FrameRenderer> makeScanlineRenderer();
// The tiled renderer compiled for `target`, which this build must carry (render/tiled_dispatch.cpp).
std::unique_ptr<FrameRenderer> makeTiledRenderer(int threads, SimdTarget target);

}  // namespace phong::render
