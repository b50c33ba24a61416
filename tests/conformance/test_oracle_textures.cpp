// tests/conformance/test_oracle_textures.cpp — the GL oracle's texturing and multisampling checked on their
// own, before they judge phong's (issue 19, "Parity with OpenGL").
//
// Expected answers, none from phong's renderer: a quad drawn exactly 1:1 (one texel per pixel, pixel centres on
// texel centres) with an emission-only material and black lights must reproduce the texture's bytes, row 0 on
// top, in every filter (at texel centres bilinear weights vanish and λ = 0 is magnification), both colour
// spaces and all three shadings; outside [0, 1] each wrap mode must read the texel the formulas of OpenGL 4.6
// section 8.14.2.1 (Table 8.20) give, computed here; the background is written unencoded under srgb; and the
// maps enter the equation as the contract says (ka = kd with the diffuse map alone; Gouraud's P is scaled by
// kd, never ka). Within 1/255 of values computed here in double: bilinear weights and wrapping (linear and
// srgb), and the level of detail on a receding checkerboard under each oracle::Lod. Multisampling: Mesa's 4×
// sample positions, and one shading per pixel at its centre.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "gl_reference.h"
#include "oracle_instance.h"
#include "lighting/lighting.h"
#include "scenes.h"

using namespace phong;
using phong::oracle::Mode;

namespace {

using conformance::glReference;

struct Mismatch {
  long pixels = 0;
  int largest = 0;
  std::string first;  // "(x, y): got r g b, want r g b"
};

// Compares the image's pixels (border + i, border + j) with want(i, j), an RGBA8 texel.
template <typename Want>
Mismatch compareWith(const Image& image, int width, int height, int border, Want want) {
  Mismatch m;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const std::uint8_t* p = image.pixel(border + i, border + j);
      const std::uint32_t t = want(i, j);
      const int w[3] = {static_cast<int>(t & 0xff), static_cast<int>(t >> 8 & 0xff), static_cast<int>(t >> 16 & 0xff)};
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(p[k] - w[k]));
      if (d == 0) continue;
      if (m.pixels++ == 0)
        m.first = "(" + std::to_string(i) + ", " + std::to_string(j) + "): got " + std::to_string(p[0]) + " " +
                  std::to_string(p[1]) + " " + std::to_string(p[2]) + ", want " + std::to_string(w[0]) + " " +
                  std::to_string(w[1]) + " " + std::to_string(w[2]);
      m.largest = std::max(m.largest, d);
    }
  return m;
}

const char* filterName(TextureFilter f) {
  return f == TextureFilter::Trilinear ? "trilinear" : f == TextureFilter::Bilinear ? "bilinear" : "nearest";
}
const char* shadingName(Shading s) { return s == Shading::Flat ? "flat" : s == Shading::Gouraud ? "gouraud" : "phong"; }

// 1:1, every filter × colour space × shading: GL's image is the texture. 37 × 23 (neither a power of two,
// so every mip level below has an odd side) with a border of background around it.
TEST(GlReferenceTextures, OneToOneReproducesTheTexels) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int w = 37, h = 23, border = 3;
  const auto texture = conformance::noiseTexture(w, h, 7u);
  for (ColorSpace space : {ColorSpace::Linear, ColorSpace::Srgb})
    for (TextureFilter filter : {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear})
      for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = conformance::pixelExactScene(w, h, border);
        s.render.colorSpace = space;
        s.render.shading = shading;
        s.image.background = {0.2f, 0.4f, 0.6f};
        Material m = conformance::emissionOnly();
        m.emissionMap.texture = texture;
        m.textureFilter = filter;
        conformance::addObject(s, conformance::texturedQuad(w, h), conformance::addMaterial(s, m));
        const Image image = gl->render(s, Mode::Glsl);
        const std::string what = std::string(space == ColorSpace::Srgb ? "srgb " : "linear ") + filterName(filter) +
                                 " " + shadingName(shading);
        const Mismatch got = compareWith(image, w, h, border, [&](int i, int j) { return texture->levels(space)[0].at(i, j); });
        EXPECT_EQ(got.pixels, 0) << what << ": " << got.pixels << " pixels differ, by up to " << got.largest
                                 << "; first " << got.first;
        // The background, given in the output space, is written as given under srgb too.
        const std::uint8_t* corner = image.pixel(0, 0);
        EXPECT_EQ(corner[0], lighting::quantize(0.2f)) << what;
        EXPECT_EQ(corner[1], lighting::quantize(0.4f)) << what;
        EXPECT_EQ(corner[2], lighting::quantize(0.6f)) << what;
      }
}

// OpenGL 4.6 section 8.14.2.1, Table 8.20, for an integer texel coordinate i of a side of `size` texels
// (NEAREST: i = ⌊u·size⌋). mirror(a) = a for a ≥ 0, −(1 + a) otherwise.
int wrapTexel(TextureWrap wrap, int i, int size) {
  auto mod = [](int a, int n) { return ((a % n) + n) % n; };
  switch (wrap) {
    case TextureWrap::Repeat: return mod(i, size);
    case TextureWrap::Clamp: return std::clamp(i, 0, size - 1);
    case TextureWrap::Mirror: {
      const int a = mod(i, 2 * size) - size;
      return (size - 1) - (a >= 0 ? a : -(1 + a));
    }
  }
  return 0;
}

// UVs from −1 to 2 over 3 × 3 copies of the texture, 1:1 with NEAREST: each wrap mode reads the texel the
// spec's formula gives. The texture's sides (11 × 6) are odd and even.
TEST(GlReferenceTextures, WrapModesReadTheSpecsTexels) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int tw = 11, th = 6, w = 3 * tw, h = 3 * th;
  const auto texture = conformance::noiseTexture(tw, th, 3u);
  const MipLevel& level = texture->levels(ColorSpace::Linear)[0];
  for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
    Scene s = conformance::pixelExactScene(w, h, 0);
    Material m = conformance::emissionOnly();
    m.emissionMap.texture = texture;
    m.textureFilter = TextureFilter::Nearest;
    m.textureWrap = wrap;
    conformance::addObject(s, conformance::texturedQuad(w, h, {-1.0f, -1.0f}, {2.0f, 2.0f}),
                           conformance::addMaterial(s, m));
    const Image image = gl->render(s, Mode::Glsl);
    const Mismatch got = compareWith(image, w, h, 0, [&](int x, int y) {
      return level.at(wrapTexel(wrap, x - tw, tw), wrapTexel(wrap, y - th, th));
    });
    EXPECT_EQ(got.pixels, 0) << "wrap " << static_cast<int>(wrap) << ": " << got.pixels << " pixels differ, first "
                             << got.first;
  }
}

// Bilinear filtering and its addressing, magnified 4× on aligned texels over UVs −0.5..1.5 (pixel centres at
// texel fractions 1/8, 3/8, 5/8, 7/8): OpenGL 4.6 section 8.14.2.1, i0 = ⌊u·w − ½⌋, α = frac(u·w − ½),
// both neighbours wrapped by Table 8.20, the four texels weighted in double here. Trilinear magnified is the
// same (λ < 0: the magnification filter). Mesa weighs with 8-bit fractions, exact at these positions; its
// fixed-point rounding of the sum may differ from the exact rounding by 1. Under srgb the texels are decoded
// before filtering and the sum encoded when written (sections 8.24 and 17.3.7), both by the exact formulas
// here: Mesa's decoding table and encoding approximation may differ from them by 1 as well.
double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linearToSrgb(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

TEST(GlReferenceTextures, BilinearWeightsAndWrapMagnified) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int tw = 16, th = 12, scale = 4, w = 2 * tw * scale, h = 2 * th * scale;
  const auto texture = conformance::noiseTexture(tw, th, 5u);
  const MipLevel& level = texture->levels(ColorSpace::Linear)[0];
  for (ColorSpace space : {ColorSpace::Linear, ColorSpace::Srgb})
  for (TextureFilter filter : {TextureFilter::Bilinear, TextureFilter::Trilinear})
    for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror}) {
      Scene s = conformance::pixelExactScene(w, h, 0);
      s.render.colorSpace = space;
      const bool srgb = space == ColorSpace::Srgb;
      Material m = conformance::emissionOnly();
      m.emissionMap.texture = texture;
      m.textureFilter = filter;
      m.textureWrap = wrap;
      conformance::addObject(s, conformance::texturedQuad(w, h, {-0.5f, -0.5f}, {1.5f, 1.5f}),
                             conformance::addMaterial(s, m));
      const Image image = gl->render(s, Mode::Glsl);
      int largest = 0;
      long offByOne = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double u = -0.5 + 2.0 * (x + 0.5) / w, v = -0.5 + 2.0 * (y + 0.5) / h;
          const double us = u * tw - 0.5, vs = v * th - 0.5;
          const int i0 = static_cast<int>(std::floor(us)), j0 = static_cast<int>(std::floor(vs));
          const double a = us - i0, b = vs - j0;
          for (int k = 0; k < 3; ++k) {
            auto t = [&](int i, int j) {
              const double c = (level.at(wrapTexel(wrap, i, tw), wrapTexel(wrap, j, th)) >> (8 * k) & 0xff) / 255.0;
              return srgb ? srgbToLinear(c) : c;
            };
            const double sum = (1 - a) * (1 - b) * t(i0, j0) + a * (1 - b) * t(i0 + 1, j0) +
                               (1 - a) * b * t(i0, j0 + 1) + a * b * t(i0 + 1, j0 + 1);
            const double want = 255.0 * (srgb ? linearToSrgb(sum) : sum);
            const int d = static_cast<int>(std::abs(image.pixel(x, y)[k] - std::lround(want)));
            largest = std::max(largest, d);
            offByOne += d == 1;
          }
        }
      EXPECT_LE(largest, 1) << (srgb ? "srgb " : "linear ") << filterName(filter) << " wrap " << static_cast<int>(wrap);
      std::printf("[oracle] bilinear weights %s %s wrap %d: max %d, %ld of %d channels off by 1\n",
                  srgb ? "srgb" : "linear", filterName(filter), static_cast<int>(wrap), largest, offByOne, 3 * w * h);
    }
}

// The maps in the equation, 1:1 with NEAREST and only the global ambient light (Ga = 1, Ma = 1, Md = Ms = 0,
// lights black): Phong shading gives Ga·Ma·ka, Gouraud and flat give kd·P with P = Ga·Ma = 1.
//   diffuse map alone             ka = kd: every shading shows the diffuse map;
//   diffuse and ambient maps      Phong shows the ambient map, Gouraud and flat the diffuse map.
TEST(GlReferenceTextures, AmbientMapFollowsTheContract) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int w = 16, h = 12;
  const auto diffuse = conformance::noiseTexture(w, h, 11u), ambient = conformance::noiseTexture(w, h, 12u);
  for (bool withAmbientMap : {false, true})
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      Scene s = conformance::pixelExactScene(w, h, 0);
      s.render.shading = shading;
      s.globalAmbient = glm::vec3(1.0f);
      Material m = conformance::emissionOnly(glm::vec3(0.0f));
      m.ambient = glm::vec3(1.0f);
      m.diffuseMap.texture = diffuse;
      if (withAmbientMap) m.ambientMap.texture = ambient;
      m.textureFilter = TextureFilter::Nearest;
      conformance::addObject(s, conformance::texturedQuad(w, h), conformance::addMaterial(s, m));
      const Image image = gl->render(s, Mode::Glsl);
      const Texture& shown = withAmbientMap && shading == Shading::Phong ? *ambient : *diffuse;
      const Mismatch got = compareWith(image, w, h, 0, [&](int i, int j) {
        return shown.levels(ColorSpace::Linear)[0].at(i, j);
      });
      EXPECT_EQ(got.pixels, 0) << shadingName(shading) << (withAmbientMap ? " with" : " without")
                               << " an ambient map: first " << got.first;
    }
}

// The specular map scales the specular term alone, and the secondary colour is added after the diffuse map
// in Gouraud: a head-on directional light with Ls = 1, Ms = 1, shininess 0 (f = 1 where N·L > 0) and black
// diffuse gives ks everywhere, in every shading; with Md = 1 as well the pixel is clamp(kd + ks).
TEST(GlReferenceTextures, SpecularMapScalesTheSpecularTerm) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int w = 16, h = 12;
  const auto diffuse = conformance::noiseTexture(w, h, 21u), specular = conformance::noiseTexture(w, h, 22u);
  for (bool withDiffuse : {false, true})
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      Scene s = conformance::pixelExactScene(w, h, 0);
      s.render.shading = shading;
      s.lights[0].direction = {0.0f, 0.0f, -1.0f};
      s.lights[0].specular = glm::vec3(1.0f);
      s.lights[0].diffuse = glm::vec3(1.0f);
      Material m = conformance::emissionOnly(glm::vec3(0.0f));
      m.specular = glm::vec3(1.0f);
      m.shininess = 0.0f;
      if (withDiffuse) {
        m.diffuse = glm::vec3(1.0f);
        m.diffuseMap.texture = diffuse;
      }
      m.specularMap.texture = specular;
      m.textureFilter = TextureFilter::Nearest;
      conformance::addObject(s, conformance::texturedQuad(w, h), conformance::addMaterial(s, m));
      const Image image = gl->render(s, Mode::Glsl);
      const Mismatch got = compareWith(image, w, h, 0, [&](int i, int j) {
        const std::uint32_t ks = specular->levels(ColorSpace::Linear)[0].at(i, j);
        if (!withDiffuse) return ks;
        const std::uint32_t kd = diffuse->levels(ColorSpace::Linear)[0].at(i, j);
        auto sum = [&](int shift) { return std::min(255, static_cast<int>((ks >> shift & 0xff) + (kd >> shift & 0xff))); };
        return conformance::rgba(sum(0), sum(8), sum(16));
      });
      EXPECT_EQ(got.pixels, 0) << shadingName(shading) << (withDiffuse ? " with" : " without")
                               << " a diffuse map: first " << got.first;
    }
}

// ---- minification: Mesa's level of detail against the spec's, in double --------------------------------

// The texel value of one channel under LINEAR within one level, wrap repeat (section 8.14.2.1).
double bilinear(const MipLevel& level, double u, double v, int channel) {
  const double us = u * level.width - 0.5, vs = v * level.height - 0.5;
  const double fi = std::floor(us), fj = std::floor(vs);
  const double a = us - fi, b = vs - fj;
  const int i0 = static_cast<int>(fi), j0 = static_cast<int>(fj);
  auto t = [&](int i, int j) {
    const int x = wrapTexel(TextureWrap::Repeat, i, level.width), y = wrapTexel(TextureWrap::Repeat, j, level.height);
    return static_cast<double>(level.at(x, y) >> (8 * channel) & 0xff);
  };
  return (1 - a) * (1 - b) * t(i0, j0) + a * (1 - b) * t(i0 + 1, j0) + (1 - a) * b * t(i0, j0 + 1) +
         a * b * t(i0 + 1, j0 + 1);
}

// llvmpipe's log₂ for the level of detail (gallivm's lp_build_fast_log2): x = m·2^e with m in [1, 2) gives
// e + (m − 1), exact at powers of two and up to 0.086 low between them; applied to ρ², then halved.
double mesaLambda(double rho) {
  int e = 0;
  const double m = 2.0 * std::frexp(rho * rho, &e);  // rho² = m·2^(e − 1)
  return 0.5 * ((e - 1) + (m - 1.0));
}

// A receding floor (24 × 24 world units, its UVs repeated 48 times: 0.5 world units per copy of a 32 × 32
// checker of 4-texel squares, whose levels 0 to 2 keep the full contrast and level 3 is grey: the value
// moves by up to 220/255 per level of λ) drawn emission-only with LINEAR_MIPMAP_LINEAR, seen from 0.8
// above it. The expected value at each pixel centre: the ray from the camera's settings, its hit on y = 0,
// the UV there, the scale factor of OpenGL 4.6 section 8.14.1 from the exact derivatives (central
// differences of the exact mapping, 10⁻³ pixel apart), ρ = max(‖∂(u·w, v·h)/∂x‖, ‖∂(u·w, v·h)/∂y‖); λ ≤ 0:
// level 0 with LINEAR, else the levels ⌊λ⌋ and ⌊λ⌋ + 1 (clamped to the last) weighted by frac(λ).
// Mesa differs from that in two ways, each worth about as much here: its derivatives are differences across
// the 2×2 quad (one pixel apart, not at the centre), and its log₂ is mesaLambda's. Modelled both ways — ρ
// from the differences of the exact UVs of the pixel's quad neighbours in its own row and column, and λ =
// mesaLambda(ρ) — the expected value meets Mesa's image within 1/255 on 99.9% of the pixels and 2/255 on all;
// with λ = log₂ρ of the same quad differences it meets Lod::QuadDerivatives' image as well, and the exact
// value meets Lod::Exact's. Mesa's own LOD against the spec's exact one is only printed (measured: 89.8%
// within 2/255, up to 8/255): the level of detail phong computes is the exact one.
TEST(GlReferenceTextures, MinifiedLevelOfDetailAgainstTheSpec) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  Scene s = conformance::baseScene(160, 120);
  s.camera.position = {0.0f, 0.8f, 3.0f};
  s.camera.target = {0.0f, 0.0f, -3.0f};
  s.camera.near = 0.3f;
  s.camera.far = 40.0f;
  s.globalAmbient = glm::vec3(0.0f);
  s.lights = conformance::pixelExactScene(1, 1, 0).lights;  // one black light
  const float size = 24.0f, repeats = 48.0f;
  const auto texture = conformance::checkerTexture(32, 32, 4, conformance::rgba(240, 230, 210),
                                                   conformance::rgba(20, 50, 90));
  Material m = conformance::emissionOnly();
  m.emissionMap.texture = texture;
  m.textureFilter = TextureFilter::Trilinear;
  // The quad lies in XZ after −90° about X: (x, y, 0) → (x, 0, −y), so u = (x + 12)/24·48, v = (z + 12)/24·48.
  Transform t;
  t.rotateDegrees = {-90.0f, 0.0f, 0.0f};
  conformance::addObject(s, conformance::texturedQuad(size, size, {0.0f, 0.0f}, {repeats, repeats}),
                         conformance::addMaterial(s, m), t);
  const Image mesaLod = gl->render(s, Mode::Glsl);
  oracle::UploadOptions options;
  options.lod = oracle::Lod::QuadDerivatives;
  const Image quadLod = gl->render(s, Mode::Glsl, options);
  options.lod = oracle::Lod::Exact;
  const Image exactLod = gl->render(s, Mode::Glsl, options);
  const std::vector<MipLevel>& levels = texture->levels(ColorSpace::Linear);

  const double W = s.image.width, H = s.image.height;
  const double tanHalf = std::tan(s.camera.fovy * M_PI / 360.0);
  const glm::dvec3 eye(s.camera.position), forward = glm::normalize(glm::dvec3(s.camera.target) - eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(s.camera.up))), up = glm::cross(right, forward);
  // The UV at raster position (px, py) (pixel units, y down), if the ray hits the floor within its bounds.
  auto uvAt = [&](double px, double py, glm::dvec2& uv) {
    const glm::dvec3 dir = forward + right * (((px / W) * 2 - 1) * tanHalf * (W / H)) + up * ((1 - (py / H) * 2) * tanHalf);
    if (dir.y >= 0) return false;
    const glm::dvec3 P = eye + dir * (-eye.y / dir.y);
    if (std::abs(P.x) >= 0.5 * size || std::abs(P.z) >= 0.5 * size) return false;
    uv = {(P.x + 0.5 * size) / size * repeats, (P.z + 0.5 * size) / size * repeats};
    return true;
  };
  auto trilinear = [&](glm::dvec2 uv, double lambda, int k) {
    const glm::dvec2 inCopy = uv - glm::floor(uv);
    if (lambda <= 0) return bilinear(levels[0], inCopy.x, inCopy.y, k);
    const int q = static_cast<int>(levels.size()) - 1;
    const int d1 = std::min(static_cast<int>(std::floor(lambda)), q), d2 = std::min(d1 + 1, q);
    const double f = lambda - std::floor(lambda);
    return (1 - f) * bilinear(levels[d1], inCopy.x, inCopy.y, k) + f * bilinear(levels[d2], inCopy.x, inCopy.y, k);
  };
  struct Tally {
    long within1 = 0, within2 = 0;
    int largest = 0;
    void add(int d) {
      within1 += d <= 1;
      within2 += d <= 2;
      largest = std::max(largest, d);
    }
  } mesaVsSpec, mesaVsModel, quadVsModel, quadVsSpec, exactVsSpec;
  long compared = 0;
  const double e = 1e-3;
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      // Pixels whose neighbours one pixel away miss the floor are at its far edge, where Mesa's quads hold
      // helper pixels off the triangle: not compared.
      glm::dvec2 uv, n, ux0, ux1, uy0, uy1;
      if (!uvAt(px, py, uv) || !uvAt(px - 1, py, n) || !uvAt(px + 1, py, n) || !uvAt(px, py - 1, n) ||
          !uvAt(px, py + 1, n) || !uvAt(px - e, py, ux0) || !uvAt(px + e, py, ux1) || !uvAt(px, py - e, uy0) ||
          !uvAt(px, py + e, uy1))
        continue;
      const glm::dvec2 texels(levels[0].width, levels[0].height);
      const double rho = std::max(glm::length((ux1 - ux0) / (2 * e) * texels), glm::length((uy1 - uy0) / (2 * e) * texels));
      // The quad's differences: GL's quads pair window rows 2k, 2k + 1 counted from the bottom, which for an
      // even image height are the image's rows 2k, 2k + 1 from the top as well.
      const int x0 = x & ~1, y0 = y & ~1;
      glm::dvec2 q00, q10, q01;
      uvAt(x0 + 0.5, py, q00);
      uvAt(x0 + 1.5, py, q10);
      uvAt(px, y0 + 0.5, n);
      uvAt(px, y0 + 1.5, q01);
      const double rhoQuad = std::max(glm::length((q10 - q00) * texels), glm::length((q01 - n) * texels));
      ++compared;
      int dSpec = 0, dModel = 0, dQuadModel = 0, dQuadSpec = 0, dExactSpec = 0;
      for (int k = 0; k < 3; ++k) {
        const long spec = std::lround(trilinear(uv, std::log2(rho), k));
        const long model = std::lround(trilinear(uv, mesaLambda(rhoQuad), k));
        const long quad = std::lround(trilinear(uv, std::log2(rhoQuad), k));
        const int mesa = mesaLod.pixel(x, y)[k], byQuad = quadLod.pixel(x, y)[k], exactly = exactLod.pixel(x, y)[k];
        dSpec = std::max(dSpec, static_cast<int>(std::abs(mesa - spec)));
        dModel = std::max(dModel, static_cast<int>(std::abs(mesa - model)));
        dQuadModel = std::max(dQuadModel, static_cast<int>(std::abs(byQuad - quad)));
        dQuadSpec = std::max(dQuadSpec, static_cast<int>(std::abs(byQuad - spec)));
        dExactSpec = std::max(dExactSpec, static_cast<int>(std::abs(exactly - spec)));
      }
      mesaVsSpec.add(dSpec);
      mesaVsModel.add(dModel);
      quadVsModel.add(dQuadModel);
      quadVsSpec.add(dQuadSpec);
      exactVsSpec.add(dExactSpec);
    }
  auto report = [&](const char* what, const Tally& t) {
    std::printf("[oracle] receding floor, %-46s %ld pixels, within 1: %6.2f%%, within 2: %6.2f%%, max %d\n", what,
                compared, 100.0 * t.within1 / compared, 100.0 * t.within2 / compared, t.largest);
  };
  report("Lod::Mesa vs the spec's:", mesaVsSpec);
  report("Lod::Mesa vs quad differences, Mesa's log2:", mesaVsModel);
  report("Lod::QuadDerivatives vs the spec's:", quadVsSpec);
  report("Lod::QuadDerivatives vs quad differences, log2:", quadVsModel);
  report("Lod::Exact vs the spec's:", exactVsSpec);
  EXPECT_GT(compared, 6000);
  EXPECT_GE(static_cast<double>(mesaVsModel.within1), 0.999 * compared);
  EXPECT_EQ(mesaVsModel.within2, compared);
  EXPECT_GE(static_cast<double>(quadVsModel.within1), 0.999 * compared);
  EXPECT_EQ(quadVsModel.within2, compared);
  EXPECT_GE(static_cast<double>(exactVsSpec.within1), 0.999 * compared);
  EXPECT_EQ(exactVsSpec.within2, compared);
}

// ---- multisampling (issue 19, "Anti-aliasing"): what Mesa's 4× framebuffer does ---------------------------

// The standard 4× pattern (Direct3D 11's D3D11_STANDARD_MULTISAMPLE_PATTERN, Vulkan's standard sample
// locations), offsets from the pixel centre in 1/16 pixel with y down.
constexpr int kStandard4x[4][2] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};

// A white square (emission only, on black) turned by 17° and drawn 1:1, 4× multisampled. Expected value of
// each pixel: 255 times the fraction of its four samples inside the square — computed here in double — at
// the standard positions taken in GL's window coordinates, y up (glGetMultisamplefv's positions are
// relative to the pixel's lower-left corner, OpenGL 4.6 section 14.3.1): Mesa's resolve meets that within
// 1/255 (its rounding of k/4) everywhere. In the image (row 0 on top, y down) the pattern is therefore
// mirrored: (−2, +6), (6, +2), (−6, −2), (2, −6); the offsets as Direct3D and Vulkan give them in their
// y-down framebuffers do not match. A renderer whose images are to equal Mesa's uses the mirrored ones.
TEST(GlReferenceMultisample, FourSamplesAtTheStandardPositions) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int w = 64, h = 48;
  Scene s = conformance::pixelExactScene(w, h, 0);
  s.image.background = glm::vec3(0.0f);
  Mesh square = conformance::texturedQuad(40.0f, 40.0f);
  const double angle = 17.0 * M_PI / 180.0, c = std::cos(angle), sn = std::sin(angle);
  for (glm::vec3& p : square.positions) p = glm::vec3(c * p.x - sn * p.y, sn * p.x + c * p.y, 0.0f);
  conformance::addObject(s, std::move(square), conformance::addMaterial(s, conformance::emissionOnly()));
  oracle::UploadOptions options;
  options.samples = 4;
  const Image image = gl->render(s, Mode::Glsl, options);
  // Inside the square: the world point (x, y) = (px − w/2, h/2 − py) rotated back by −17° lies in ±20.
  auto inside = [&](double px, double py) {
    const double x = px - w / 2.0, y = h / 2.0 - py;
    const double u = c * x + sn * y, v = -sn * x + c * y;
    return std::abs(u) < 20.0 && std::abs(v) < 20.0;
  };
  long mismatchDown = 0, mismatchUp = 0, partial = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int down = 0, up = 0;
      for (const auto& o : kStandard4x) {
        down += inside(x + 0.5 + o[0] / 16.0, y + 0.5 + o[1] / 16.0);
        up += inside(x + 0.5 + o[0] / 16.0, y + 0.5 - o[1] / 16.0);
      }
      partial += up % 4 != 0;
      const int got = image.pixel(x, y)[0];
      mismatchDown += std::abs(got - 255.0 * down / 4.0) > 1.0;
      mismatchUp += std::abs(got - 255.0 * up / 4.0) > 1.0;
    }
  std::printf("[oracle] 4x: %ld partly covered pixels; off the pattern with y up (GL's window space) %ld, with y "
              "down (in the image) %ld\n",
              partial, mismatchUp, mismatchDown);
  EXPECT_GT(partial, 80);
  EXPECT_EQ(mismatchUp, 0);
  EXPECT_GT(mismatchDown, 0);
}

// Shading once per pixel at its centre, even where the centre lies outside the primitive: a square of 12
// pixels turned by 17°, its u and v running 0.25..0.75 across it over a 256 × 256 texture whose texel (i, j)
// has r = i, g = j (bilinear, so r = 256·u − ½ and g = 256·v − ½ exactly), 10.7 texels per pixel. An edge pixel with k of 4 samples covered
// must resolve to k/4 of r at its centre's u (extrapolated past the edge); shaded at the centroid of its
// covered samples instead (GLSL's `centroid`), it would be off by more than 1/255 on about a third of them.
TEST(GlReferenceMultisample, ShadedOnceAtThePixelCentre) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const int w = 64, h = 48;
  Scene s = conformance::pixelExactScene(w, h, 0);
  s.image.background = glm::vec3(0.0f);
  const double half = 6.0;
  Mesh square = conformance::texturedQuad(2 * half, 2 * half, {0.25f, 0.25f}, {0.75f, 0.75f});
  const double angle = 17.0 * M_PI / 180.0, c = std::cos(angle), sn = std::sin(angle);
  for (glm::vec3& p : square.positions) p = glm::vec3(c * p.x - sn * p.y, sn * p.x + c * p.y, 0.0f);
  std::vector<std::uint32_t> ramp(256 * 256);
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) ramp[j * 256 + i] = conformance::rgba(i, j, 0);
  Material m = conformance::emissionOnly();
  m.emissionMap.texture = std::make_shared<Texture>("ramps", 256, 256, std::move(ramp));
  m.textureFilter = TextureFilter::Bilinear;
  m.textureWrap = TextureWrap::Clamp;
  conformance::addObject(s, std::move(square), conformance::addMaterial(s, m));
  oracle::UploadOptions options;
  options.samples = 4;
  const Image image = gl->render(s, Mode::Glsl, options);
  long edge = 0, off = 0, offCentroid = 0;
  int largest = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto local = [&](double px, double py, double& u, double& v) {
        const double X = px - w / 2.0, Y = h / 2.0 - py;
        u = c * X + sn * Y;
        v = -sn * X + c * Y;
      };
      int k = 0;
      double uCovered = 0.0, vCovered = 0.0;
      for (const auto& o : kStandard4x) {
        double u, v;
        local(x + 0.5 + o[0] / 16.0, y + 0.5 - o[1] / 16.0, u, v);  // y up: see the test above
        const bool in = std::abs(u) < half && std::abs(v) < half;
        k += in;
        uCovered += in ? u : 0.0;
        vCovered += in ? v : 0.0;
      }
      if (k == 0) continue;
      double u, v;
      local(x + 0.5, y + 0.5, u, v);
      // The texture coordinate at local (u, v): across 0.25..0.75, with v = 0.25 at the top (local +v).
      auto ramp = [&](double at) { return 256.0 * (0.25 + 0.5 * (at + half) / (2 * half)) - 0.5; };
      auto channelOff = [&](double uAt, double vAt) {
        const std::uint8_t* p = image.pixel(x, y);
        return std::max(std::abs(p[0] - std::lround(k / 4.0 * ramp(uAt))),
                        std::abs(p[1] - std::lround(k / 4.0 * ramp(-vAt))));
      };
      const int d = static_cast<int>(channelOff(u, v));
      edge += k < 4;
      off += d > 1;
      offCentroid += k < 4 && channelOff(uCovered / k, vCovered / k) > 1;
      largest = std::max(largest, d);
    }
  std::printf("[oracle] 4x, shaded at the centre: %ld edge pixels, %ld off by more than 1 (max %d); at the covered "
              "samples' centroid %ld would be\n",
              edge, off, largest, offCentroid);
  EXPECT_GT(edge, 30);
  EXPECT_EQ(off, 0);
  EXPECT_GT(offCentroid, edge / 4);
}

// A textured material on a mesh without texture coordinates is an error naming the object, as in phong.
TEST(GlReferenceTextures, MapWithoutUvsIsAnError) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  Scene s = conformance::pixelExactScene(8, 8, 0);
  Material m = conformance::emissionOnly();
  m.emissionMap.texture = conformance::noiseTexture(4, 4, 1u);
  Mesh quad = conformance::texturedQuad(8, 8);
  quad.uvs.clear();
  conformance::addObject(s, std::move(quad), conformance::addMaterial(s, m));
  EXPECT_THROW(gl->upload(s, Mode::Glsl), std::exception);
  EXPECT_FALSE(oracle::supports(s, Mode::FixedFunction));
}

}  // namespace
