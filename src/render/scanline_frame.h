// The reference frame: the textbook scanline rasterizer (raster/scanline) fed one triangle at a time, a
// full-image depth buffer, and the pixel's colour computed as soon as it passes the depth test. Plain and
// single-threaded on purpose: it is what the fast renderer is checked against.
//
// Multisampling (render.samples = n > 1), as OpenGL 4.6 section 14.3.1 (Multisampling) describes it without
// sample shading: each pixel has n samples (raster/sample_pattern.h), each with its own depth and colour.
// Every triangle piece is walked once per sample position (the same exact walk and top-left rule, at the
// sample instead of the centre) and its depth tested LESS against that sample's depth; the piece is shaded
// once per pixel it touches — lazily, at the first of its samples there that passes — at the pixel centre,
// covered or not (ScanlineTriangle::atCentre extrapolates), and every sample that passes takes that colour's
// bytes. At the end each pixel is the resolve of its samples (render/resolve.h). RenderStats::fragments then
// counts covered samples and pixelsShaded the shadings. With one sample the frame is exactly the text's walk
// at the centres, as it always was.
//
// The frame loop is a template over an Observer so that the tools that explain pixels (src/explain) run
// exactly this code, not a copy of it: the renderer's observer does nothing and compiles away; explain and
// the AOVs watch the triangles, the fragments and the writes. An Observer provides
//   void triangle(std::size_t part, std::size_t t, const TriangleConstants& k);  // before its pieces
//   void fragment(int x, int y);                  // every covered pixel (multisampling: every covered sample)
//   void write(int x, int y, float z, const Varyings& v, const glm::vec3& N, const glm::vec3& color,
//              const raster::SpanState& span, const texture::Texels& k);  // a fragment that passed the
//              depth test, as written (multisampling: a piece shaded at the pixel centre, z and v there)
//   void sample(int x, int y, int s, float z, const std::uint8_t* rgb);  // multisampling only: sample s
//              of pixel (x, y) passed the depth test at depth z and took the bytes rgb of the latest
//              write() at that pixel
// (N: the unit world normal phong shading lit the pixel with, unused for flat and gouraud; k: the texels
// of the material's maps at the pixel, all 1 without maps).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>

#include "raster/sample_pattern.h"
#include "raster/scanline/scanline.h"
#include "render/prepared_scene.h"
#include "render/resolve.h"
#include "render/triangle_setup.h"

namespace phong::render {

struct NullObserver {
  void triangle(std::size_t, std::size_t, const TriangleConstants&) {}
  void fragment(int, int) {}
  void write(int, int, float, const pipeline::Varyings&, const glm::vec3&, const glm::vec3&,
             const raster::SpanState&, const texture::Texels&) {}
  void sample(int, int, int, float, const std::uint8_t*) {}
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
  std::vector<float> depth;  // per pixel, or per sample (pixel-major) when multisampling
  // Multisampling: each sample's colour bytes (pixel-major, 3 per sample), and per pixel the piece last
  // shaded there (a serial number, 0 = none this frame) with its bytes.
  std::vector<std::uint8_t> sampleColors;
  std::vector<std::uint32_t> shadedPiece;
  std::vector<std::uint8_t> shadedColors;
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

// A piece's colour at a pixel, by its shading mode: flat / Gouraud colour, or Phong's model at the pixel.
struct PieceShader {
  Shading shading = Shading::Phong;
  bool normalize = true;
  const ShadeContext* shade = nullptr;  // the front or, for two-sided back faces, the back material
  TriangleConstants tri;
  texture::UvPlanes uvPlanes;  // a textured piece's planes, for the texture's level of detail

  // The clamped colour at pixel (x, y) from the attributes v there; N (phong) and k (the maps' texels) as
  // the observers report them.
  glm::vec3 colorAt(int x, int y, const pipeline::Varyings& v, glm::vec3& N, texture::Texels& k) const {
    glm::vec3 color(0.0f);
    N = glm::vec3(0.0f);
    const bool textured = shade->maps.any();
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
    return color;
  }
};

// Receives the rasterizer's pixels (one sample, at the centres): the depth test, then the shading mode's
// colour.
template <class Observer>
struct PixelSink {
  const ImageView& image;
  std::vector<float>& depth;
  RenderStats& stats;
  Observer& observer;
  const PieceShader& shader;
  ColorSpace colorSpace = ColorSpace::Linear;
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
    glm::vec3 N;
    texture::Texels k;
    const glm::vec3 color = shader.colorAt(x, y, v, N, k);
    std::uint8_t* p = image.pixel(x, y);
    p[0] = outputByte(color.r, colorSpace);
    p[1] = outputByte(color.g, colorSpace);
    p[2] = outputByte(color.b, colorSpace);
    observer.write(x, y, z, v, N, color, span_, k);
  }
};

// Receives one sample position's walk of a piece (multisampling): the depth test of sample `s`, and the
// piece's colour at the pixel centre, shaded the first time one of its samples passes in that pixel.
template <class Observer>
struct SampleSink {
  int width = 0, samples = 1;
  ScanlineBuffers& buffers;
  RenderStats& stats;
  Observer& observer;
  const PieceShader& shader;
  ColorSpace colorSpace = ColorSpace::Linear;
  const raster::ScanlineTriangle* triangle = nullptr;  // the piece being walked
  std::uint32_t piece = 0;  // its serial number in the frame (from 1)
  int s = 0;                // the sample being walked

  void sample(int x, int y, float z) {
    ++stats.fragments;
    observer.fragment(x, y);
    const std::size_t p = static_cast<std::size_t>(y) * width + x, i = p * samples + s;
    if (!(z < buffers.depth[i])) return;  // GL_LESS, per sample
    buffers.depth[i] = z;
    std::uint8_t* rgb = &buffers.shadedColors[3 * p];
    if (buffers.shadedPiece[p] != piece) {  // the piece's first sample to pass here: shade at the centre
      buffers.shadedPiece[p] = piece;
      ++stats.pixelsShaded;
      const raster::CentreState c = triangle->atCentre(x, y);
      glm::vec3 N;
      texture::Texels k;
      const glm::vec3 color = shader.colorAt(x, y, c.v, N, k);
      rgb[0] = outputByte(color.r, colorSpace);
      rgb[1] = outputByte(color.g, colorSpace);
      rgb[2] = outputByte(color.b, colorSpace);
      observer.write(x, y, c.z, c.v, N, color, c.span, k);
    }
    std::copy(rgb, rgb + 3, &buffers.sampleColors[3 * i]);
    observer.sample(x, y, s, z, rgb);
  }
};

}  // namespace detail

// Draws one frame of `scene` into `image` (of the scene's image size), reporting to `observer`, with
// `samples` per pixel (0: the scene's render.samples).
template <class Observer>
void drawScanlineFrame(const PreparedScene& scene, const ImageView& image, ScanlineBuffers& buffers,
                       RenderStats& stats, Observer& observer, int samples = 0) {
  const int w = scene.image.width, h = scene.image.height;
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  const std::uint8_t bg[3] = {lighting::quantize(scene.image.background.r),
                              lighting::quantize(scene.image.background.g),
                              lighting::quantize(scene.image.background.b)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) std::copy(bg, bg + 3, image.pixel(x, y));
  const std::span<const raster::SampleOffset> pattern = raster::samplePattern(samples ? samples : scene.settings.samples);
  const int n = static_cast<int>(pattern.size());
  buffers.depth.assign(pixels * n, 1.0f);  // the far plane: glClearDepth(1)
  if (n > 1) {
    buffers.sampleColors.resize(pixels * n * 3);
    for (std::size_t i = 0; i < pixels * n; ++i) std::copy(bg, bg + 3, &buffers.sampleColors[3 * i]);
    buffers.shadedPiece.assign(pixels, 0);
    buffers.shadedColors.resize(pixels * 3);
  }
  const float guardBand = pipeline::guardBandFor(w, h);
  const ColorSpace colorSpace = scene.settings.colorSpace;
  SetupStats setup;
  std::uint32_t pieces = 0;
  for (std::size_t p = 0; p < scene.parts.size(); ++p) {
    const PreparedPart& part = scene.parts[p];
    const std::size_t count = part.mesh->positions.size();
    buffers.vertices.resize(count);
    buffers.backColors.resize(backColorCount(scene, part, count));
    processVertices(scene, part, 0, count, buffers.vertices, buffers.backColors);
    const ShadeContext front = scene.shadeContext(part, false), back = scene.shadeContext(part, true);
    detail::PieceShader shader{part.shading, scene.settings.normalize, &front, {}, {}};
    detail::PixelSink<Observer> pixelSink{image, buffers.depth, stats, observer, shader, colorSpace};
    detail::SampleSink<Observer> sampleSink{w, n, buffers, stats, observer, shader, colorSpace};
    const bool perspective = scene.settings.interpolation == Interpolation::Perspective;
    const std::size_t triangles = part.mesh->triangleCount();
    for (std::size_t t = 0; t < triangles; ++t) {
      bool announced = false;
      setupTriangle(scene, part, front, back, buffers.vertices, buffers.backColors, t, guardBand, setup,
                    [&](const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                        const TriangleConstants& k) {
                      if (!announced) observer.triangle(p, t, k);
                      announced = true;
                      shader.tri = k;
                      shader.shade = k.back ? &back : &front;
                      if (shader.shade->maps.any()) shader.uvPlanes = screenUvPlanes(s0, s1, s2, perspective);
                      const raster::ScanlineTriangle triangle(s0, s1, s2, scene.settings.interpolation);
                      if (n == 1) {
                        triangle.draw(w, h, pixelSink);
                        return;
                      }
                      sampleSink.triangle = &triangle;
                      sampleSink.piece = ++pieces;
                      for (sampleSink.s = 0; sampleSink.s < n; ++sampleSink.s)
                        triangle.drawSample(w, h, raster::kSampleUnit * pattern[sampleSink.s].x,
                                            raster::kSampleUnit * pattern[sampleSink.s].y, sampleSink);
                    });
    }
  }
  addSetupStats(setup, stats);
  if (n == 1) return;
  // The resolve: each pixel from its samples, in sample order.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* samples = &buffers.sampleColors[3 * n * (static_cast<std::size_t>(y) * w + x)];
      std::uint8_t* out = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) out[c] = resolveChannel(samples + c, 3, n, colorSpace);
    }
}

}  // namespace phong::render
