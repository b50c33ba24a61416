// tests/conformance/test_multisample_scanline.cpp — both rasterizers' multisampling (render.samples = 4,
// issue 19, "Anti-aliasing") against Mesa's 4× framebuffer on the oracle's own two squares (the matrix of
// scenes at 4×: test_multisample.cpp).
//
// Expected answers: the oracle's own 4× images, which test_oracle_textures.cpp checks against values computed
// in double (GlReferenceMultisample: the sample positions, one shading per pixel at its centre). On the two
// squares of those tests — coverage alone, and a ramp texture whose colour at an edge pixel's centre is
// extrapolated — every pixel within 1/255 (the rounding of k/4 in the resolve).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "gl_reference.h"
#include "image_compare.h"
#include "lighting/lighting.h"
#include "oracle_instance.h"
#include "phong/render.h"
#include "scenes.h"

using namespace phong;
using phong::oracle::Mode;

namespace {

using conformance::glReference;

Image draw(const Scene& s, Rasterizer r) { return renderScene(s, nullptr, RenderOptions{r, 1, std::nullopt}); }

int largestDifference(const Image& a, const Image& b, long* over1 = nullptr) {
  int largest = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a.rgb[i + c] - b.rgb[i + c]));
    if (over1 && d > 1) ++*over1;
    largest = std::max(largest, d);
  }
  return largest;
}

// A square of side 2·half turned by 17°, drawn 1:1 on black with `m`.
Scene turnedSquare(double half, const Material& m, glm::vec2 uvMin = {0.0f, 0.0f}, glm::vec2 uvMax = {1.0f, 1.0f}) {
  Scene s = conformance::pixelExactScene(64, 48, 0);
  s.image.background = glm::vec3(0.0f);
  Mesh square = conformance::texturedQuad(static_cast<float>(2 * half), static_cast<float>(2 * half), uvMin, uvMax);
  const double angle = 17.0 * M_PI / 180.0, c = std::cos(angle), sn = std::sin(angle);
  for (glm::vec3& p : square.positions) p = glm::vec3(c * p.x - sn * p.y, sn * p.x + c * p.y, 0.0f);
  conformance::addObject(s, std::move(square), conformance::addMaterial(s, m));
  s.render.samples = 4;
  return s;
}

}  // namespace

TEST(Multisample, SquaresMatchMesa) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  oracle::UploadOptions options;
  options.samples = 4;

  const Scene white = turnedSquare(20.0, conformance::emissionOnly());
  const Image mesa = gl->render(white, Mode::Glsl, options);
  Scene one = white;
  one.render.samples = 1;
  std::vector<std::uint32_t> ramp(256 * 256);
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) ramp[j * 256 + i] = conformance::rgba(i, j, 0);
  Material m = conformance::emissionOnly();
  m.emissionMap.texture = std::make_shared<Texture>("ramps", 256, 256, std::move(ramp));
  m.textureFilter = TextureFilter::Bilinear;
  m.textureWrap = TextureWrap::Clamp;
  const Scene ramped = turnedSquare(6.0, m, {0.25f, 0.25f}, {0.75f, 0.75f});
  const Image mesaRamped = gl->render(ramped, Mode::Glsl, options);
  for (Rasterizer r : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    const char* name = r == Rasterizer::Scanline ? "scanline" : "tiled";
    const Image ours = draw(white, r);
    EXPECT_GT(largestDifference(ours, draw(one, r)), 100) << name;  // the edges really are blended
    EXPECT_LE(largestDifference(ours, mesa), 1) << name;
    const int largest = largestDifference(draw(ramped, r), mesaRamped);
    std::printf("[multisample] ramp square 4x, %s vs Mesa: max %d\n", name, largest);
    EXPECT_LE(largest, 1) << name;
  }
}
