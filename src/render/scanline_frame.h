// The reference frame: the textbook scanline rasterizer (raster/scanline) fed one triangle at a time, a
// full-image depth buffer, and the pixel's colour computed as soon as it passes the depth test. Plain and
// single-threaded on purpose: it is what the fast renderer is checked against.
//
// The frame loop is a template over an Observer so that the tools that explain pixels (src/explain) run
// exactly this code, not a copy of it: the renderer's observer does nothing and compiles away; explain and
// the AOVs watch the triangles, the fragments and the writes. An Observer provides
//   void triangle(std::size_t part, std::size_t t, const TriangleConstants& k);  // before its pieces
//   void fragment(int x, int y);                                                 // every covered pixel
//   void write(int x, int y, float z, const Varyings& v, const glm::vec3& N, const glm::vec3& color,
//              const raster::SpanState& span, const texture::Texels& k);  // a fragment that passed the
//              depth test, as written
// (N: the unit world normal phong shading lit the pixel with, unused for flat and gouraud; k: the texels
// of the material's maps at the pixel, all 1 without maps).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>

#include "raster/scanline/scanline.h"
#include "render/prepared_scene.h"
#include "render/triangle_setup.h"

namespace phong::render {

struct NullObserver {
  void triangle(std::size_t, std::size_t, const TriangleConstants&) {}
  void fragment(int, int) {}
  void write(int, int, float, const pipeline::Varyings&, const glm::vec3&, const glm::vec3&,
             const raster::SpanState&, const texture::Texels&) {}
};

// Phong shading's normal at a pixel: N_X renormalised (the interpolated normal is shorter than unit between
// differing vertex normals), or as interpolated when render.normalize is off; where the interpolated
// normals cancel, the face normal. Then the back-face sign of two-sided lighting.
inline glm::vec3 phongPixelNormal(const glm::vec3& nInterpolated, bool normalize, const TriangleConstants& k) {
  const float len2 = glm::dot(nInterpolated, nInterpolated);
  const glm::vec3 n = !normalizable(len2) ? k.nGeometric
                      : normalize         ? nInterpolated / std::sqrt(len2)
                                          : nInterpolated;
  return k.normalSign * n;
}

// Buffers kept across frames.
struct ScanlineBuffers {
  std::vector<float> depth;
  std::vector<pipeline::ClipVertex> vertices;
  std::vector<glm::vec3> backColors;
};

// The planes of u/w, v/w and 1/w (1 under screen interpolation) of a piece, in pixels.
inline texture::UvPlanes screenUvPlanes(const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                                        bool perspective) {
  const glm::vec2 positions[3] = {{s0.x, s0.y}, {s1.x, s1.y}, {s2.x, s2.y}};
  const float invW[3] = {perspective ? s0.invW : 1.0f, perspective ? s1.invW : 1.0f, perspective ? s2.invW : 1.0f};
  const glm::vec2 uv[3] = {s0.v.uv, s1.v.uv, s2.v.uv};
  return texture::uvPlanes(positions, invW, uv);
}

namespace detail {

// Receives the rasterizer's pixels: the depth test, then the shading mode's colour.
template <class Observer>
struct PixelSink {
  const ImageView& image;
  std::vector<float>& depth;
  RenderStats& stats;
  Observer& observer;
  Shading shading = Shading::Phong;
  bool normalize = true;
  const ShadeContext* shade = nullptr;  // the front or, for two-sided back faces, the back material
  ColorSpace colorSpace = ColorSpace::Linear;
  TriangleConstants tri;
  texture::UvPlanes uvPlanes;  // a textured piece's planes, for the texture's level of detail
  raster::SpanState span_{};  // the walk's state at the pixel being written (explaining observers only)

  bool test(int x, int y, float z) {
    ++stats.fragments;
    observer.fragment(x, y);
    return z < depth[static_cast<std::size_t>(y) * image.width + x];  // GL_LESS
  }

  void span(const raster::SpanState& state)
    requires(!std::is_same_v<Observer, NullObserver>)
  {
    span_ = state;
  }

  void write(int x, int y, float z, const pipeline::Varyings& v) {
    ++stats.pixelsShaded;
    depth[static_cast<std::size_t>(y) * image.width + x] = z;
    glm::vec3 color(0.0f), N(0.0f);
    const bool textured = shade->maps.any();
    texture::Texels k;
    if (textured)
      k = texture::sampleMaps(shade->maps, v.uv, texture::derivativesAt(uvPlanes, float(x) + 0.5f, float(y) + 0.5f));
    switch (shading) {
      case Shading::Flat: color = textured ? modulateSeparate(*shade, k, tri.flatColor, tri.flatSecondary) : tri.flatColor; break;
      case Shading::Gouraud: color = textured ? modulateSeparate(*shade, k, v.color, v.secondary) : v.color; break;
      case Shading::Phong:
        N = phongPixelNormal(v.nWorld, normalize, tri);
        color = textured ? shadePoint(*shade, v.pWorld, N, k) : shadePoint(*shade, v.pWorld, N);
        break;
    }
    std::uint8_t* p = image.pixel(x, y);
    p[0] = outputByte(color.r, colorSpace);
    p[1] = outputByte(color.g, colorSpace);
    p[2] = outputByte(color.b, colorSpace);
    observer.write(x, y, z, v, N, color, span_, k);
  }
};

}  // namespace detail

// Draws one frame of `scene` into `image` (of the scene's image size), reporting to `observer`.
template <class Observer>
void drawScanlineFrame(const PreparedScene& scene, const ImageView& image, ScanlineBuffers& buffers,
                       RenderStats& stats, Observer& observer) {
  const int w = scene.image.width, h = scene.image.height;
  const std::uint8_t bg[3] = {lighting::quantize(scene.image.background.r),
                              lighting::quantize(scene.image.background.g),
                              lighting::quantize(scene.image.background.b)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) std::copy(bg, bg + 3, image.pixel(x, y));
  buffers.depth.assign(static_cast<std::size_t>(w) * h, 1.0f);  // the far plane: glClearDepth(1)
  const float guardBand = pipeline::guardBandFor(w, h);
  SetupStats setup;
  for (std::size_t p = 0; p < scene.parts.size(); ++p) {
    const PreparedPart& part = scene.parts[p];
    const std::size_t n = part.mesh->positions.size();
    buffers.vertices.resize(n);
    buffers.backColors.resize(backColorCount(scene, part, n));
    processVertices(scene, part, 0, n, buffers.vertices, buffers.backColors);
    const ShadeContext front = scene.shadeContext(part, false), back = scene.shadeContext(part, true);
    detail::PixelSink<Observer> sink{image,   buffers.depth, stats, observer, part.shading, scene.settings.normalize,
                                     &front,  scene.settings.colorSpace, {}, {}};
    const bool perspective = scene.settings.interpolation == Interpolation::Perspective;
    const std::size_t triangles = part.mesh->triangleCount();
    for (std::size_t t = 0; t < triangles; ++t) {
      bool announced = false;
      setupTriangle(scene, part, front, back, buffers.vertices, buffers.backColors, t, guardBand, setup,
                    [&](const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                        const TriangleConstants& k) {
                      if (!announced) observer.triangle(p, t, k);
                      announced = true;
                      sink.tri = k;
                      sink.shade = k.back ? &back : &front;
                      if (sink.shade->maps.any()) sink.uvPlanes = screenUvPlanes(s0, s1, s2, perspective);
                      raster::rasterizeScanline(s0, s1, s2, scene.settings.interpolation, w, h, sink);
                    });
    }
  }
  addSetupStats(setup, stats);
}

}  // namespace phong::render
