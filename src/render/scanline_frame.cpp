// The reference frame: the textbook scanline rasterizer (raster/scanline) fed one triangle at a time, a
// full-image depth buffer, and the pixel's colour computed as soon as it passes the depth test. Plain and
// single-threaded on purpose: it is what the fast renderer is checked against.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "raster/scanline/scanline.h"
#include "render/frame.h"
#include "render/triangle_setup.h"

namespace phong::render {

namespace {

using pipeline::Varyings;

// Receives the rasterizer's pixels: the depth test, then the shading mode's colour.
struct PixelSink {
  Image& image;
  std::vector<float>& depth;
  RenderStats& stats;
  Shading shading = Shading::Phong;
  bool normalize = true;
  const ShadeContext* shade = nullptr;  // the front or, for two-sided back faces, the back material
  TriangleConstants tri;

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
        // N_X renormalised: the interpolated normal is shorter than unit between differing vertex normals
        // (render.normalize off keeps it as it is, to show the artefact).
        const float len = glm::length(v.nWorld);
        const glm::vec3 nWorld = !(len > 0.0f && std::isfinite(len)) ? tri.nGeometric
                                 : normalize                         ? v.nWorld / len
                                                                     : v.nWorld;
        color = shadePoint(*shade, v.pWorld, tri.normalSign * nWorld);
        break;
      }
    }
    std::uint8_t* p = image.pixel(x, y);
    p[0] = lighting::quantize(color.r);
    p[1] = lighting::quantize(color.g);
    p[2] = lighting::quantize(color.b);
  }
};

class ScanlineFrame final : public FrameRenderer {
 public:
  void render(const PreparedScene& scene, Image& image, RenderStats& stats) override {
    const int w = scene.image.width, h = scene.image.height;
    const std::uint8_t bg[3] = {lighting::quantize(scene.image.background.r),
                                lighting::quantize(scene.image.background.g),
                                lighting::quantize(scene.image.background.b)};
    for (std::size_t i = 0; i < image.rgb.size(); i += 3) std::copy(bg, bg + 3, &image.rgb[i]);
    depth_.assign(static_cast<std::size_t>(w) * h, 1.0f);  // the far plane: glClearDepth(1)
    const float guardBand = pipeline::guardBandFor(w, h);
    SetupStats setup;
    for (const PreparedPart& part : scene.parts) {
      const std::size_t n = part.mesh->positions.size();
      vertices_.resize(n);
      backColors_.resize(part.shading == Shading::Gouraud && scene.settings.twoSided ? n : 0);
      processVertices(scene, part, 0, n, vertices_, backColors_);
      const ShadeContext front = scene.shadeContext(part, false), back = scene.shadeContext(part, true);
      PixelSink sink{image, depth_, stats, part.shading, scene.settings.normalize, &front, {}};
      const std::size_t triangles = part.mesh->triangleCount();
      for (std::size_t t = 0; t < triangles; ++t)
        setupTriangle(scene, part, front, back, vertices_, backColors_, t, guardBand, setup,
                      [&](const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                          const TriangleConstants& k) {
                        sink.tri = k;
                        sink.shade = k.back ? &back : &front;
                        raster::rasterizeScanline(s0, s1, s2, scene.settings.interpolation, w, h, sink);
                      });
    }
    addSetupStats(setup, stats);
  }

 private:
  std::vector<float> depth_;
  std::vector<ClipVertex> vertices_;
  std::vector<glm::vec3> backColors_;
};

}  // namespace

std::unique_ptr<FrameRenderer> makeScanlineRenderer() { return std::make_unique<ScanlineFrame>(); }

}  // namespace phong::render
