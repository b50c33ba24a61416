// tests/conformance/test_oracle_textures.cpp — the GL oracle's texturing checked on its own, before it judges
// phong's (issue 19, "Parity with OpenGL").
//
// Expected answers, none from phong's renderer: a quad drawn exactly 1:1 (one texel per pixel, pixel centres on
// texel centres) with an emission-only material and black lights must reproduce the texture's bytes, row 0 on
// top, in every filter (at texel centres bilinear weights vanish and λ = 0 is magnification), both colour
// spaces and all three shadings; outside [0, 1] each wrap mode must read the texel the formulas of OpenGL 4.6
// section 8.14.2.1 (Table 8.20) give, computed here; the background is written unencoded under srgb; and the
// maps enter the equation as the contract says (ka = kd with the diffuse map alone; Gouraud's P is scaled by
// kd, never ka).
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "gl_reference.h"
#include "lighting/lighting.h"
#include "scenes.h"

using namespace phong;
using phong::oracle::Mode;

namespace {

oracle::GlReference* glReference(std::string* why) {
  static std::string reason;
  static std::unique_ptr<oracle::GlReference> ref = oracle::GlReference::create(&reason);
  *why = reason;
  return ref.get();
}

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
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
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
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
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

// The maps in the equation, 1:1 with NEAREST and only the global ambient light (Ga = 1, Ma = 1, Md = Ms = 0,
// lights black): Phong shading gives Ga·Ma·ka, Gouraud and flat give kd·P with P = Ga·Ma = 1.
//   diffuse map alone             ka = kd: every shading shows the diffuse map;
//   diffuse and ambient maps      Phong shows the ambient map, Gouraud and flat the diffuse map.
TEST(GlReferenceTextures, AmbientMapFollowsTheContract) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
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
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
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

// A textured material on a mesh without texture coordinates is an error naming the object, as in phong.
TEST(GlReferenceTextures, MapWithoutUvsIsAnError) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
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
