// tests/conformance/test_multisample.cpp — the scanline reference's multisampling (render.samples = 4, issue 19,
// "Anti-aliasing") against Mesa's 4× framebuffer (llvmpipe has 4 samples only).
//
// Expected answers: the oracle's own 4× images, which test_oracle_textures.cpp checks against values computed
// in double (GlReferenceMultisample: the sample positions, one shading per pixel at its centre). On the two
// squares of those tests — coverage alone, and a ramp texture whose colour at an edge pixel's centre is
// extrapolated — every pixel within 1/255 (the rounding of k/4 in the resolve); on every untextured scene of
// the matrix, the conformance criterion (image_compare.h) with the single-sampled coverage image to find the
// edges.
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

Image scanline(const Scene& s) { return renderScene(s, nullptr, RenderOptions{Rasterizer::Scanline, 1, std::nullopt}); }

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

TEST(ScanlineMultisample, SquaresMatchMesa) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
  oracle::UploadOptions options;
  options.samples = 4;

  const Scene white = turnedSquare(20.0, conformance::emissionOnly());
  const Image ours = scanline(white), mesa = gl->render(white, Mode::Glsl, options);
  Scene one = white;
  one.render.samples = 1;
  EXPECT_GT(largestDifference(ours, scanline(one)), 100);  // the edges really are blended
  EXPECT_LE(largestDifference(ours, mesa), 1);

  std::vector<std::uint32_t> ramp(256 * 256);
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) ramp[j * 256 + i] = conformance::rgba(i, j, 0);
  Material m = conformance::emissionOnly();
  m.emissionMap.texture = std::make_shared<Texture>("ramps", 256, 256, std::move(ramp));
  m.textureFilter = TextureFilter::Bilinear;
  m.textureWrap = TextureWrap::Clamp;
  const Scene ramped = turnedSquare(6.0, m, {0.25f, 0.25f}, {0.75f, 0.75f});
  long over = 0;
  const int largest = largestDifference(scanline(ramped), gl->render(ramped, Mode::Glsl, options), &over);
  std::printf("[multisample] ramp square 4x, scanline vs Mesa: max %d\n", largest);
  EXPECT_LE(largest, 1);
}

// Every untextured scene of the matrix at 4 samples: phong's scanline reference against Mesa, by the
// conformance criterion, except that a pixel whose samples are covered by sub-pixel triangles, each shaded at
// a centre far outside it, may be off by a little more (expected-differences.md, "Multisampling").
// Not the srgb scenes: the oracle resolves with FRAMEBUFFER_SRGB disabled, averaging the stored (encoded)
// bytes, where phong averages in linear light (render/resolve.h; GL's resolve with FRAMEBUFFER_SRGB
// enabled), so their silhouettes differ by design of the oracle, not of phong.
TEST(ScanlineMultisample, ScenesMatchMesa) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_SKIP() << "no OpenGL reference: " << why;
  int compared = 0;
  for (const conformance::SceneCase& c : conformance::sceneCases()) {
    if (c.texture != conformance::TextureScale::None) continue;
    Scene scene;
    try {
      scene = c.build();
    } catch (const conformance::SceneUnavailable&) {
      continue;  // a mesh file this machine lacks: Conformance.MatchesMesa reports it
    }
    if (!oracle::supports(scene, Mode::Glsl) || scene.render.colorSpace == ColorSpace::Srgb) continue;
    scene.render.samples = 4;
    oracle::UploadOptions options;
    options.samples = 4;
    const std::unique_ptr<oracle::GlScene> glScene = gl->upload(scene, Mode::Glsl, options);
    const Image mesa = glScene->render();
    const oracle::IdImage ids = glScene->renderIds();
    std::vector<conformance::PartTraits> parts;
    for (const Object& object : scene.objects)
      for (std::size_t p = 0; p < object.parts.size(); ++p) {
        conformance::PartTraits traits;
        traits.flat = object.shading.value_or(scene.render.shading) == Shading::Flat;
        parts.push_back(traits);
      }
    const std::vector<std::uint8_t> background = {lighting::quantize(scene.image.background.r),
                                                  lighting::quantize(scene.image.background.g),
                                                  lighting::quantize(scene.image.background.b)};
    const Image ours = scanline(scene);
    const conformance::Comparison cmp = conformance::compareImages(ours, mesa, ids, parts, background);
    std::printf("[multisample] %-44s 4x scanline: %s\n", c.name.c_str(), cmp.summary().c_str());
    const bool subPixelTriangles = cmp.overInterior <= 2 && cmp.maxDiffInterior <= 4;
    const bool fraction = static_cast<double>(cmp.pixels - cmp.overTolerance) >=
                          conformance::kMinFractionWithin * static_cast<double>(cmp.pixels);
    EXPECT_TRUE(cmp.passes() || (subPixelTriangles && fraction))
        << c.name << ": " << cmp.summary() << "\n  interior: " << cmp.interiorExamples;
    ++compared;
  }
  EXPECT_GT(compared, 20);
}
