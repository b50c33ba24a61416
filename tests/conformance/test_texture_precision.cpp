// tests/conformance/test_texture_precision.cpp — how exactly phong and Mesa interpolate texture coordinates,
// measured against the exact mapping (issue 19).
//
// A NEAREST texture of 4096 × 1 texels, each texel its own index (r = low byte, g = high byte), drawn
// emission-only on the receding floor of the minified scenes (UVs 0..8 over 24 world units, so u·4096 runs
// to 32768 texels): each pixel then says which texel its interpolated u fell in. The exact u at the pixel
// centre comes from the ray through it (the camera's settings, in double) and the floor's plane. A pixel
// reads the exact texel unless its interpolated u is off by more than its distance to a texel boundary, so
// the rate of wrong texels is about twice the mean error in texels, and the signed error of the wrong
// ones shows a bias. The same with a 1 × 4096 texture for v.
// Expected answer (Mesa): a wrong texel on under 1% of the pixels, never more than one texel off.
// phong's numbers are printed, not asserted: its rasterizers interpolate over the vertices as snapped to
// 1/256 pixel, which displaces the UV field by up to 1/512 pixel (SnappedVerticesShiftTheUvField below
// isolates it; expected-differences.md §6 has the numbers). A fix turns them into Mesa's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "gl_reference.h"
#include "oracle_instance.h"
#include "phong/render.h"
#include "scenes.h"

using namespace phong;

namespace {

constexpr int kTexels = 4096;
constexpr float kSize = 24.0f, kRepeats = 8.0f;

std::shared_ptr<const Texture> indexTexture(bool alongU) {
  std::vector<std::uint32_t> texels(kTexels);
  for (int i = 0; i < kTexels; ++i) texels[i] = conformance::rgba(i & 0xff, i >> 8, 0);
  return std::make_shared<Texture>("index", alongU ? kTexels : 1, alongU ? 1 : kTexels, std::move(texels));
}

Scene floorScene(bool alongU, Interpolation interpolation) {
  Scene s = conformance::baseScene(160, 120);
  s.render.interpolation = interpolation;
  s.camera.position = {0.0f, 0.8f, 3.0f};
  s.camera.target = {0.0f, 0.0f, -3.0f};
  s.camera.near = 0.3f;
  s.camera.far = 40.0f;
  s.globalAmbient = glm::vec3(0.0f);
  s.lights = conformance::pixelExactScene(1, 1, 0).lights;  // one black light
  Material m = conformance::emissionOnly();
  m.emissionMap.texture = indexTexture(alongU);
  m.textureFilter = TextureFilter::Nearest;
  // In XZ after −90° about X: (x, y, 0) → (x, 0, −y); u = (x + 12)/24·8, v = (z + 12)/24·8.
  Transform t;
  t.rotateDegrees = {-90.0f, 0.0f, 0.0f};
  conformance::addObject(s, conformance::texturedQuad(kSize, kSize, {0.0f, 0.0f}, {kRepeats, kRepeats}),
                         conformance::addMaterial(s, m), t);
  return s;
}

struct Tally {
  long pixels = 0, wrong = 0, farOff = 0;
  double signedSum = 0.0;  // of (read − exact) texels over the wrong ones, with u or v measured from the centre
};

// Compares each pixel's texel with the exact one. The signed error is counted outward (away from the image's
// centre column for u, away from the camera for v), so a scale error shows as a mean of one sign.
Tally measure(const Scene& s, const Image& image, bool alongU) {
  const double W = s.image.width, H = s.image.height;
  const double tanHalf = std::tan(s.camera.fovy * M_PI / 360.0);
  const glm::dvec3 eye(s.camera.position), forward = glm::normalize(glm::dvec3(s.camera.target) - eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(s.camera.up))), up = glm::cross(right, forward);
  Tally t;
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const glm::dvec3 dir =
          forward + right * (((px / W) * 2 - 1) * tanHalf * (W / H)) + up * ((1 - (py / H) * 2) * tanHalf);
      if (dir.y >= 0) continue;
      const glm::dvec3 P = eye + dir * (-eye.y / dir.y);
      // Away from the quad's edges (silhouettes) by a margin.
      if (std::abs(P.x) >= 0.5 * kSize - 0.1 || std::abs(P.z) >= 0.5 * kSize - 0.1) continue;
      const double coordinate = alongU ? (P.x + 0.5 * kSize) / kSize * kRepeats : (P.z + 0.5 * kSize) / kSize * kRepeats;
      const double texel = coordinate * kTexels;  // unwrapped
      const std::uint8_t* p = image.pixel(x, y);
      const int read = p[0] | p[1] << 8;
      // The unwrapped texel nearest the exact one that has the index read.
      const double exactIndex = std::floor(texel);
      double d = std::fmod(read - std::fmod(exactIndex, kTexels) + 1.5 * kTexels, kTexels) - 0.5 * kTexels;
      ++t.pixels;
      if (d == 0) continue;
      ++t.wrong;
      t.farOff += std::abs(d) > 1;
      const double outward = alongU ? (coordinate < 0.5 * kRepeats ? -1.0 : 1.0) : 1.0;
      t.signedSum += outward * d;
    }
  return t;
}

void report(const char* who, const char* what, const Tally& t) {
  std::printf("[uv precision] %-14s %-18s %ld pixels, wrong texel on %.3f%%, more than one off %ld, mean signed "
              "(outward) error of the wrong ones %+.2f texels\n",
              who, what, t.pixels, 100.0 * t.wrong / std::max(1L, t.pixels), t.farOff,
              t.wrong ? t.signedSum / t.wrong : 0.0);
}

TEST(TexturePrecision, InterpolatedUvOnARecedingFloor) {
  std::string why;
  oracle::GlReference* gl = conformance::glReference(&why);
  for (Interpolation interpolation : {Interpolation::Perspective}) {
    for (bool alongU : {true, false}) {
      const Scene s = floorScene(alongU, interpolation);
      const char* what = alongU ? "u (4096 x 1)" : "v (1 x 4096)";
      for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
        RenderOptions options;
        options.rasterizer = rasterizer;
        const Tally ours = measure(s, renderScene(s, nullptr, options), alongU);
        const std::string who = std::string("phong ") + (rasterizer == Rasterizer::Scanline ? "scanline" : "tiled");
        report(who.c_str(), what, ours);
        EXPECT_GT(ours.pixels, 6000);
      }
      if (!gl) continue;
      const Tally mesa = measure(s, gl->render(s, oracle::Mode::Glsl), alongU);
      report("mesa", what, mesa);
      EXPECT_LT(static_cast<double>(mesa.wrong), 0.01 * mesa.pixels) << what;
      EXPECT_EQ(mesa.farOff, 0) << what;
    }
  }
  if (!gl) GTEST_FAIL() << "phong measured; no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
}

// The cause, isolated: a quad drawn 1:1 (orthographic, one world unit per pixel), 128 × 8 pixels, its UVs
// 0..0.7 across a 4096 × 1 index texture (22.4 texels per pixel), moved right by δ pixels. With δ on the
// 1/256-pixel grid both phong and Mesa read the exact texel u = 0.7·(x + ½ − δ)/128 everywhere but where
// the centre is within rounding of a texel boundary; with δ = 0.4/256 phong's vertices snap back to the
// grid and its UV field moves with them by 0.4/256 pixel, 0.035 texels, while Mesa's does not. (Every fifth
// column's centre lies 0.035 texels from a boundary then, 22.4·5 being whole: measured 172 (scanline) and
// 200 (tiled) of 1008 pixels.)
TEST(TexturePrecision, SnappedVerticesShiftTheUvField) {
  std::string why;
  oracle::GlReference* gl = conformance::glReference(&why);
  const int w = 128, h = 8;
  for (double delta : {0.0, 1.0 / 256.0, 0.4 / 256.0}) {
    Scene s = conformance::pixelExactScene(w, h, 0);
    Material m = conformance::emissionOnly();
    m.emissionMap.texture = indexTexture(true);
    m.textureFilter = TextureFilter::Nearest;
    Transform t;
    t.translate = {static_cast<float>(delta), 0.0f, 0.0f};
    conformance::addObject(s, conformance::texturedQuad(w, h, {0.0f, 0.0f}, {0.7f, 1.0f}), conformance::addMaterial(s, m),
                           t);
    auto wrongTexels = [&](const Image& image) {
      long wrong = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 1; x < w - 1; ++x) {  // the quad's first and last columns: its edges moved by δ
          const double texel = 0.7 * (x + 0.5 - delta) / w * kTexels;
          if (std::abs(texel - std::round(texel)) < 1e-3) continue;  // within rounding of a boundary
          const std::uint8_t* p = image.pixel(x, y);
          wrong += (p[0] | p[1] << 8) != static_cast<int>(std::floor(texel));
        }
      return wrong;
    };
    for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
      RenderOptions renderOptions;
      renderOptions.rasterizer = rasterizer;
      const long ours = wrongTexels(renderScene(s, nullptr, renderOptions));
      const char* who = rasterizer == Rasterizer::Scanline ? "phong scanline" : "phong tiled";
      std::printf("[uv precision] quad moved by %.4f px: %-14s reads the wrong texel on %ld of %d pixels\n", delta, who,
                  ours, h * (w - 2));
      if (delta * 256.0 == std::round(delta * 256.0)) {
        EXPECT_EQ(ours, 0) << who << " on the grid, where snapping moves nothing: delta " << delta;
      }
    }
    if (!gl) continue;
    const long mesa = wrongTexels(gl->render(s, oracle::Mode::Glsl));
    std::printf("[uv precision] quad moved by %.4f px: %-14s reads the wrong texel on %ld of %d pixels\n", delta, "mesa",
                mesa, h * (w - 2));
    EXPECT_EQ(mesa, 0) << "delta " << delta;
  }
  if (!gl) GTEST_FAIL() << "phong measured; no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
}

}  // namespace
