// tests/conformance/test_conformance.cpp — every scene of the matrix (scenes.cpp), drawn by phong::Renderer and by
// Mesa (tests/oracle), compared pixel by pixel.
//
// Expected answer for every scene and mode: at least 99.9% of the pixels within 2/255 on every channel of
// Mesa's image and every other pixel an edge pixel (image_compare.h). Scenes with a discontinuity of the
// equation itself may have a few interior pixels beyond that, on the discontinuity; expected-differences.md
// lists them with their measured counts. Each scene prints one line:
//   [conformance] NAME MODE: max M (interior I) mean A PSNR P dB, over tolerance ...
// Textured scenes (issue 19, SceneCase::texture) are drawn by Mesa with the spec's exact level of detail
// (oracle::Lod::Exact, the rule phong implements; test_oracle_textures.cpp checks it in double) and held to
// their own criterion (image_compare.h): magnified and 1:1 within 1/255, minified within 2/255 on 99% of the
// pixels. Minified scenes are also compared with Mesa's own level of detail (quad differences, approximate
// log₂), printed as "mesa-lod" and recorded, not asserted: expected-differences.md gives the numbers.
// Set PHONG_CONFORMANCE_WRITE_ALL=1 to keep the images of passing scenes too.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "gl_reference.h"
#include "oracle_instance.h"
#include "image_compare.h"
#include "lighting/lighting.h"
#include "phong/render.h"
#include "scenes.h"

using namespace phong;
using phong::oracle::Mode;

namespace {

using conformance::glReference;

struct Param {
  int caseIndex;
  Mode mode;
};

std::vector<Param> allParams() {
  std::vector<Param> params;
  const auto& cases = conformance::sceneCases();
  for (int i = 0; i < static_cast<int>(cases.size()); ++i) {
    params.push_back({i, Mode::Glsl});
    if (cases[i].fixedFunction) params.push_back({i, Mode::FixedFunction});
  }
  return params;
}

std::string paramName(const testing::TestParamInfo<Param>& info) {
  return conformance::sceneCases()[info.param.caseIndex].name +
         (info.param.mode == Mode::Glsl ? "__glsl" : "__fixed_function");
}

conformance::Criterion criterionOf(conformance::TextureScale scale) {
  switch (scale) {
    case conformance::TextureScale::None: return conformance::kUntextured;
    case conformance::TextureScale::Magnified:
    case conformance::TextureScale::OneToOne: return conformance::kTexturedMagnified;
    case conformance::TextureScale::Minified: return conformance::kTexturedMinified;
  }
  return conformance::kUntextured;
}

class Conformance : public testing::TestWithParam<Param> {};

TEST_P(Conformance, MatchesMesa) {
  const conformance::SceneCase& c = conformance::sceneCases()[GetParam().caseIndex];
  const Mode mode = GetParam().mode;
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;

  Scene scene;
  try {
    scene = c.build();
  } catch (const conformance::SceneUnavailable& u) {
    GTEST_SKIP() << u.why;
  }
  std::string unsupported;
  ASSERT_TRUE(oracle::supports(scene, mode, &unsupported)) << "the scene table says so, but: " << unsupported;

  oracle::UploadOptions upload;
  if (c.texture != conformance::TextureScale::None) upload.lod = oracle::Lod::Exact;
  const std::unique_ptr<oracle::GlScene> glScene = gl->upload(scene, mode, upload);
  const Image mesa = glScene->render();
  const Image mesaOwnLod = c.texture == conformance::TextureScale::Minified ? gl->render(scene, mode) : Image{};
  const oracle::IdImage ids = glScene->renderIds();
  // The oracle must really draw something: most scenes cover a large part of the image.
  long covered = 0;
  for (std::uint32_t p : ids.part) covered += p != 0;
  EXPECT_GT(covered, static_cast<long>(ids.part.size()) / 20) << "Mesa drew almost nothing: is the oracle broken?";

  const std::vector<conformance::PartTraits> parts = conformance::partTraits(scene);
  const std::vector<std::uint8_t> background = conformance::backgroundBytes(scene);

  // Both of phong's rasterizers: the scanline reference and the tiled default.
  for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    const char* rname = rasterizer == Rasterizer::Scanline ? "scanline" : "tiled";
    RenderOptions options;
    options.rasterizer = rasterizer;
    Renderer renderer(scene, options);
    const Image ours = renderer.render();
    const conformance::Comparison cmp =
        conformance::compareImages(ours, mesa, ids, parts, background, criterionOf(c.texture));
    const std::string label = std::string(oracle::modeName(mode)) + "/" + rname;
    std::printf("[conformance] %-44s %-24s %s\n", c.name.c_str(), label.c_str(), cmp.summary().c_str());
    if (cmp.overInterior > 0)
      std::printf("[conformance] %-44s %-24s interior: %s\n", c.name.c_str(), label.c_str(), cmp.interiorExamples.c_str());
    RecordProperty(std::string(rname) + "_max", cmp.maxDiff);
    RecordProperty(std::string(rname) + "_max_interior", cmp.maxDiffInterior);
    RecordProperty(std::string(rname) + "_mean", std::to_string(cmp.meanDiff));
    RecordProperty(std::string(rname) + "_psnr", std::to_string(cmp.psnr));
    RecordProperty(std::string(rname) + "_over_tolerance", static_cast<int>(cmp.overTolerance));
    RecordProperty(std::string(rname) + "_over_interior", static_cast<int>(cmp.overInterior));

    // A documented deviation of Mesa's fixed function (expected-differences.md): it must not grow.
    const bool knownDeviation = mode == Mode::FixedFunction && !c.knownFixedFunctionDeviation.empty();
    const bool pass = knownDeviation ? cmp.maxDiff <= c.knownDeviationMaxDiff : cmp.passes();
    if (knownDeviation)
      std::printf("[conformance] %-44s %-24s known Mesa deviation (max allowed %d): %s\n", c.name.c_str(),
                  label.c_str(), c.knownDeviationMaxDiff, c.knownFixedFunctionDeviation.c_str());
    const char* writeAll = std::getenv("PHONG_CONFORMANCE_WRITE_ALL");
    std::string where;
    if (!pass || (writeAll && *writeAll && std::string(writeAll) != "0"))
      where = conformance::writeFailureImages(
          std::string(PHONG_CONFORMANCE_OUT) + "/" + c.name + "_" + oracle::modeName(mode) + "_" + rname, ours,
          mesa, cmp);
    EXPECT_TRUE(pass) << c.name << " (" << label << ", Mesa " << gl->description() << "): " << cmp.summary()
                      << "\n  interior: " << cmp.interiorExamples << "\n  images: " << where;
    if (!mesaOwnLod.rgb.empty()) {
      const conformance::Comparison own = conformance::compareImages(ours, mesaOwnLod, ids, parts, background,
                                                                     criterionOf(c.texture));
      std::printf("[conformance] %-44s %-24s mesa-lod: %s\n", c.name.c_str(), label.c_str(), own.summary().c_str());
      RecordProperty(std::string(rname) + "_mesa_lod_max", own.maxDiff);
      RecordProperty(std::string(rname) + "_mesa_lod_over_tolerance", static_cast<int>(own.overTolerance));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Conformance, testing::ValuesIn(allParams()), paramName);

// The oracle's own limits, so a scene marked for fixed function cannot silently fall back.
TEST(GlReferenceLimits, FixedFunctionDrawsOnlyWhatItHas) {
  Scene s = conformance::baseScene();
  conformance::addObject(s, makeSphere(1.0f, 8, 4), 0);
  s.render.shading = Shading::Gouraud;
  s.render.lighting = LightingModel::BlinnPhong;
  EXPECT_TRUE(oracle::supports(s, Mode::FixedFunction));
  s.render.lighting = LightingModel::Phong;
  EXPECT_FALSE(oracle::supports(s, Mode::FixedFunction));  // R·E is not in fixed function
  s.render.lighting = LightingModel::Lambert;
  EXPECT_TRUE(oracle::supports(s, Mode::FixedFunction));
  s.render.interpolation = Interpolation::Screen;
  EXPECT_FALSE(oracle::supports(s, Mode::FixedFunction));
  s.render.interpolation = Interpolation::Perspective;
  s.lights.resize(9);
  EXPECT_FALSE(oracle::supports(s, Mode::FixedFunction));
  EXPECT_TRUE(oracle::supports(s, Mode::Glsl));
  s.lights.resize(oracle::kMaxGlslLights + 1);
  EXPECT_FALSE(oracle::supports(s, Mode::Glsl));
}

// bench/ times llvmpipe with the GLSL program specialised for the scene (light count, kinds, model and
// viewer compiled in); it must draw what the general program draws. Every scene of the matrix (spot,
// directional and point lights, all three models, local and infinite viewer, two-sided): within 1/255 on
// every channel of every pixel.
TEST(GlReferenceLimits, SpecializedProgramDrawsTheGeneralProgramsImage) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  int compared = 0;
  for (const conformance::SceneCase& c : conformance::sceneCases()) {
    Scene scene;
    try {
      scene = c.build();
    } catch (const conformance::SceneUnavailable&) {
      continue;  // a mesh file this machine lacks: MatchesMesa reports it
    }
    ++compared;
    const Image general = gl->render(scene, Mode::Glsl);
    const Image specialized = gl->render(scene, Mode::GlslSpecialized);
    ASSERT_EQ(general.rgb.size(), specialized.rgb.size()) << c.name;
    int maxDiff = 0;
    for (std::size_t i = 0; i < general.rgb.size(); ++i)
      maxDiff = std::max(maxDiff, std::abs(int(general.rgb[i]) - int(specialized.rgb[i])));
    EXPECT_LE(maxDiff, 1) << c.name;
  }
  EXPECT_GT(compared, 50);
}

// The GL reference draws the background where there is nothing, with row 0 at the top: a sphere in the upper
// half of the image appears in the upper rows.
TEST(GlReferenceLimits, RowZeroIsTheTop) {
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  Scene s = conformance::baseScene();
  s.camera.position = {0, 0, 5};
  conformance::addObject(s, makeSphere(0.5f, 16, 8), 0, [] {
    Transform t;
    t.translate = {0.0f, 1.0f, 0.0f};
    return t;
  }());
  const oracle::IdImage ids = gl->upload(s, Mode::Glsl)->renderIds();
  long upper = 0, lower = 0;
  for (int y = 0; y < ids.height; ++y)
    for (int x = 0; x < ids.width; ++x) (y < ids.height / 2 ? upper : lower) += ids.partAt(x, y) != 0;
  EXPECT_GT(upper, 200);
  EXPECT_EQ(lower, 0);
}

}  // namespace
