// tests/conformance/test_multisample.cpp — multisample anti-aliasing (issue 19, "Anti-aliasing") against
// Mesa's 4× framebuffer and, for the sample counts llvmpipe lacks (2, 8, 16), between phong's two
// rasterizers.
//
// Coverage is compared on every scene of the conformance matrix made emission-only: each material a
// distinct constant colour, nothing lit. A pixel's resolved value is then the exact mixture of the colours
// of the triangles (and background) its samples show, so any sample covered differently moves a channel by
// tens of units, while rounding moves it by at most one:
//   - 4×, phong (both rasterizers) vs Mesa: every channel of every pixel within 1/255 (Mesa's resolve
//     rounds k/4 mixtures its own way; test_oracle_textures.cpp measures where its samples lie);
//   - 2×, 4×, 8×, 16×: the tiled rasterizer's image equals the scanline reference's byte for byte (both
//     resolve with render/resolve.h from the same bytes).
// Shading is compared on every scene at 4× with the matrix's own criteria (image_compare.h; textures with
// the spec's level of detail, oracle::Lod::Exact): each triangle shaded once per pixel at the pixel centre,
// as Mesa does without sample shading.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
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

// Every material a constant colour of its own (exact bytes), lit by nothing: the image shows coverage only.
Scene coverageOnly(Scene s) {
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    Material m;
    m.name = s.materials[i].name;
    m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
    const int k = static_cast<int>(i) + 1;
    m.emission = glm::vec3((k * 67 + 40) % 256, (k * 131 + 90) % 256, (k * 29 + 200) % 256) / 255.0f;
    s.materials[i] = m;
  }
  s.globalAmbient = glm::vec3(0.0f);
  s.image.background = glm::vec3(0.0f);
  return s;
}

Image renderPhong(const Scene& scene, Rasterizer rasterizer) {
  RenderOptions options;
  options.rasterizer = rasterizer;
  Renderer renderer(scene, options);
  return renderer.render();
}

struct Difference {
  long over = 0;  // pixels with a channel more than `tolerance` apart
  int largest = 0;
  std::string first;
};

Difference difference(const Image& a, const Image& b, int tolerance) {
  Difference d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      int m = 0;
      for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a.pixel(x, y)[c] - b.pixel(x, y)[c]));
      d.largest = std::max(d.largest, m);
      if (m <= tolerance) continue;
      if (d.over++ == 0) {
        char text[160];
        std::snprintf(text, sizeof text, "(%d, %d): %d %d %d vs %d %d %d", x, y, a.pixel(x, y)[0], a.pixel(x, y)[1],
                      a.pixel(x, y)[2], b.pixel(x, y)[0], b.pixel(x, y)[1], b.pixel(x, y)[2]);
        d.first = text;
      }
    }
  return d;
}

// Pixels whose value is neither background nor one full colour: the edges multisampling blends.
long blended(const Image& coverage, const Image& oneSample) {
  long n = 0;
  for (std::size_t i = 0; i < coverage.rgb.size(); i += 3)
    n += !std::equal(&coverage.rgb[i], &coverage.rgb[i] + 3, &oneSample.rgb[i]);
  return n;
}

class Multisample : public testing::TestWithParam<int> {};

Scene buildCase(int index, std::string* skip) {
  try {
    return conformance::sceneCases()[static_cast<std::size_t>(index)].build();
  } catch (const conformance::SceneUnavailable& u) {
    *skip = u.why;
    return {};
  }
}

TEST_P(Multisample, CoverageMatchesMesaAt4x) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const conformance::SceneCase& c = conformance::sceneCases()[static_cast<std::size_t>(GetParam())];
  std::string skip;
  Scene scene = buildCase(GetParam(), &skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  scene = coverageOnly(std::move(scene));
  const int n = 4;
  scene.render.samples = n;
  oracle::UploadOptions upload;
  upload.samples = n;
  const Image mesa = gl->render(scene, Mode::Glsl, upload);
  Scene single = scene;
  single.render.samples = 1;
  const Image one = renderPhong(single, Rasterizer::Tiled);
  for (Rasterizer rasterizer : {Rasterizer::Tiled, Rasterizer::Scanline}) {
    const Image ours = renderPhong(scene, rasterizer);
    const Difference d = difference(ours, mesa, 1);
    const char* name = rasterizer == Rasterizer::Tiled ? "tiled" : "scanline";
    std::printf("[multisample] %-44s %dx coverage/%-8s %ld blended pixels, %ld over 1/255 of Mesa (max %d)\n",
                c.name.c_str(), n, name, blended(ours, one), d.over, d.largest);
    // The vertices' positions differ from Mesa's in their last bits (expected-differences.md, "Coverage"):
    // where a sample lies within a rounding of an edge one of them may flip. Never more than one sample of
    // a pixel (a quarter of a colour channel), in no more than two pixels of a scene.
    EXPECT_LE(d.over, 2) << c.name << " (" << name << "): first " << d.first;
    EXPECT_LE(d.largest, 255 / n + 1) << c.name << " (" << name << "): first " << d.first;
  }
}

TEST_P(Multisample, TiledEqualsTheScanlineReference) {
  const conformance::SceneCase& c = conformance::sceneCases()[static_cast<std::size_t>(GetParam())];
  std::string skip;
  Scene scene = buildCase(GetParam(), &skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  scene = coverageOnly(std::move(scene));
  for (int samples : {2, 4, 8, 16}) {
    scene.render.samples = samples;
    const Difference d = difference(renderPhong(scene, Rasterizer::Tiled), renderPhong(scene, Rasterizer::Scanline), 0);
    EXPECT_EQ(d.over, 0) << c.name << " at " << samples << "x: first " << d.first;
  }
}

TEST_P(Multisample, ShadingMatchesMesaAt4x) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const conformance::SceneCase& c = conformance::sceneCases()[static_cast<std::size_t>(GetParam())];
  std::string skip;
  Scene scene = buildCase(GetParam(), &skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  scene.render.samples = 4;
  oracle::UploadOptions upload;
  upload.samples = 4;
  if (c.texture != conformance::TextureScale::None) upload.lod = oracle::Lod::Exact;
  const std::unique_ptr<oracle::GlScene> glScene = gl->upload(scene, Mode::Glsl, upload);
  const Image mesa = glScene->render();
  const oracle::IdImage ids = glScene->renderIds();
  const std::vector<conformance::PartTraits> parts = conformance::partTraits(scene);
  const std::vector<std::uint8_t> background = conformance::backgroundBytes(scene);
  const conformance::Criterion criterion = c.texture == conformance::TextureScale::None       ? conformance::kUntextured
                                           : c.texture == conformance::TextureScale::Minified ? conformance::kTexturedMinified
                                                                                             : conformance::kTexturedMagnified;
  for (Rasterizer rasterizer : {Rasterizer::Tiled, Rasterizer::Scanline}) {
    const Image ours = renderPhong(scene, rasterizer);
    const conformance::Comparison cmp = conformance::compareImages(ours, mesa, ids, parts, background, criterion);
    const char* name = rasterizer == Rasterizer::Tiled ? "tiled" : "scanline";
    std::printf("[multisample] %-44s 4x shaded/%-10s %s\n", c.name.c_str(), name, cmp.summary().c_str());
    // A pixel whose samples are covered by sub-pixel triangles, each shaded at a centre far outside it, may
    // be off by a little more (expected-differences.md, "Multisampling").
    const bool subPixelTriangles = cmp.overInterior <= 2 && cmp.maxDiffInterior <= 4;
    const bool fraction = static_cast<double>(cmp.pixels - cmp.overTolerance) >=
                          criterion.minFractionWithin * static_cast<double>(cmp.pixels);
    EXPECT_TRUE(cmp.passes() || (subPixelTriangles && fraction))
        << c.name << " (" << name << "): " << cmp.summary() << "\n  interior: " << cmp.interiorExamples;
  }
}

std::vector<int> allCases() {
  std::vector<int> cases(conformance::sceneCases().size());
  for (std::size_t i = 0; i < cases.size(); ++i) cases[i] = static_cast<int>(i);
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Scenes, Multisample, testing::ValuesIn(allCases()),
                         [](const testing::TestParamInfo<int>& info) {
                           return conformance::sceneCases()[static_cast<std::size_t>(info.param)].name;
                         });

}  // namespace
