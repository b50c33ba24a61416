// tests/conformance/test_lighting_models.cpp — the lighting models beyond Phong, Blinn-Phong and Lambert against
// Mesa: Oren–Nayar, Cook–Torrance, Minnaert and toon (scenes.cpp, lightingModelCases), each in flat, Gouraud and
// Phong shading under a point, a directional and a spot light, with non-default parameters. Mesa draws them
// with the oracle's own GLSL (tests/oracle/gl_reference.cpp, written from the papers' formulas); both of
// phong's rasterizers (scanline reference, tiled default) must be within 1/255 on every channel of every
// interior pixel (edge pixels as image_compare.h classifies them, and at least 99.9% of all pixels).
//
// Toon's bands are steps: where a pixel's n·N·L (or its highlight's max(R·E, 0)^Msh against the threshold) lies
// within a last bit of an edge, either band is right, and the two evaluations may pick different ones. Those
// pixels are found from Mesa alone: rendered twice with every edge moved by ±kToonNudge
// (UploadOptions::toonEdgeNudge), a pixel whose colour differs between the two lies within kToonNudge of an
// edge (for Gouraud and flat, a vertex or a face does, and its whole triangle's pixels move). Only those are
// left out, and they must be few (kMaxToonExcluded of the covered pixels); everywhere else the images
// must agree as for the other models.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gl_reference.h"
#include "image_compare.h"
#include "lighting/lighting.h"
#include "oracle_instance.h"
#include "phong/lighting_models.h"
#include "phong/render.h"
#include "scenes.h"

using namespace phong;
using phong::oracle::Mode;

namespace {

using conformance::glReference;

// Far beyond the two pipelines' last-bit differences in n·N·L and (R·E)^Msh (float, ~1e-6 relative), far
// below a band's width (1/n).
constexpr float kToonNudge = 1e-4f;
constexpr double kMaxToonExcluded = 0.01;

// The models' criterion: within 1/255, interior pixels all of them.
constexpr conformance::Criterion kModelCriterion{1, conformance::kMinFractionWithin, true};

bool isToon(LightingModel model) { return lightingModelInfo(model).name == "toon"; }

struct EdgeMask {
  std::vector<unsigned char> excluded;  // per pixel: 1 where a toon edge lies within kToonNudge
  long count = 0;
};

// Where Mesa's toon image changes when its edges move by ±kToonNudge; asserts that the unmoved image agrees
// with both elsewhere (the nudge moves nothing but the edges).
EdgeMask toonEdges(oracle::GlReference& gl, const Scene& scene, Mode mode, const Image& mesa,
                   const oracle::UploadOptions& options) {
  oracle::UploadOptions brighter = options, darker = options;
  brighter.toonEdgeNudge = kToonNudge;
  darker.toonEdgeNudge = -kToonNudge;
  const Image a = gl.render(scene, mode, brighter), b = gl.render(scene, mode, darker);
  EdgeMask mask;
  const std::size_t pixels = static_cast<std::size_t>(mesa.width) * mesa.height;
  mask.excluded.assign(pixels, 0);
  long disagree = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    bool differs = false, unmovedDiffers = false;
    for (int c = 0; c < 3; ++c) {
      differs = differs || a.rgb[3 * i + c] != b.rgb[3 * i + c];
      unmovedDiffers = unmovedDiffers || a.rgb[3 * i + c] != mesa.rgb[3 * i + c];
    }
    if (differs) {
      mask.excluded[i] = 1;
      ++mask.count;
    } else if (unmovedDiffers) {
      ++disagree;
    }
  }
  EXPECT_EQ(disagree, 0) << "the nudged toon images differ from the unmoved one away from the band edges";
  return mask;
}

// `image` with the excluded pixels replaced by `reference`'s: they then compare equal and count as within.
Image masked(const Image& image, const Image& reference, const EdgeMask& mask) {
  Image out = image;
  for (std::size_t i = 0; i < mask.excluded.size(); ++i)
    if (mask.excluded[i])
      for (int c = 0; c < 3; ++c) out.rgb[3 * i + c] = reference.rgb[3 * i + c];
  return out;
}

class LightingModelConformance : public testing::TestWithParam<int> {};

TEST_P(LightingModelConformance, MatchesMesaWithinOne) {
  const conformance::ModelCase& c = conformance::lightingModelCases()[GetParam()];
  std::string why;
  oracle::GlReference* gl = glReference(&why);
  if (!gl) GTEST_FAIL() << "no OpenGL reference (Mesa llvmpipe through EGL; make deps installs it): " << why;
  const Scene scene = c.build();
  ASSERT_EQ(scene.render.lighting, c.model);
  std::string unsupported;
  ASSERT_TRUE(oracle::supports(scene, Mode::Glsl, &unsupported)) << unsupported;

  oracle::UploadOptions upload;
  if (c.textured) upload.lod = oracle::Lod::Exact;  // as the textured cases of test_conformance.cpp
  const std::unique_ptr<oracle::GlScene> glScene = gl->upload(scene, Mode::Glsl, upload);
  const Image mesa = glScene->render();
  const oracle::IdImage ids = glScene->renderIds();
  long covered = 0;
  for (std::uint32_t p : ids.part) covered += p != 0;
  ASSERT_GT(covered, static_cast<long>(ids.part.size()) / 20) << "Mesa drew almost nothing: is the oracle broken?";

  EdgeMask mask;
  mask.excluded.assign(ids.part.size(), 0);
  if (isToon(c.model)) {
    mask = toonEdges(*gl, scene, Mode::Glsl, mesa, upload);
    std::printf("[models] %-40s toon edges: %ld of %ld covered pixels left out\n", c.name.c_str(), mask.count,
                covered);
    RecordProperty("toon_edge_pixels", static_cast<int>(mask.count));
    EXPECT_LE(static_cast<double>(mask.count), kMaxToonExcluded * static_cast<double>(covered))
        << "too many pixels on a toon band's edge: " << mask.count << " of " << covered;
  }

  const std::vector<conformance::PartTraits> parts = conformance::partTraits(scene);
  const std::vector<std::uint8_t> background = conformance::backgroundBytes(scene);
  for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
    const char* rname = rasterizer == Rasterizer::Scanline ? "scanline" : "tiled";
    RenderOptions options;
    options.rasterizer = rasterizer;
    const Image ours = masked(Renderer(scene, options).render(), mesa, mask);
    const conformance::Comparison cmp =
        conformance::compareImages(ours, mesa, ids, parts, background, kModelCriterion);
    std::printf("[models] %-40s glsl/%-10s %s\n", c.name.c_str(), rname, cmp.summary().c_str());
    RecordProperty(std::string(rname) + "_max_interior", cmp.maxDiffInterior);
    RecordProperty(std::string(rname) + "_over_tolerance", static_cast<int>(cmp.overTolerance));
    std::string where;
    if (!cmp.passes())
      where = conformance::writeFailureImages(
          std::string(PHONG_CONFORMANCE_OUT) + "/" + c.name + "_glsl_" + rname, ours, mesa, cmp);
    EXPECT_TRUE(cmp.passes()) << c.name << " (" << rname << ", Mesa " << gl->description() << "): "
                              << cmp.summary() << "\n  interior: " << cmp.interiorExamples
                              << "\n  images: " << where;
  }

  // The bench's specialised program (the model, lights and viewer compiled in) draws the same image.
  const Image specialized = gl->render(scene, Mode::GlslSpecialized, upload);
  const Image maskedSpecialized = masked(specialized, mesa, mask);
  int maxDiff = 0;
  for (std::size_t i = 0; i < mesa.rgb.size(); ++i)
    maxDiff = std::max(maxDiff, std::abs(int(mesa.rgb[i]) - int(maskedSpecialized.rgb[i])));
  EXPECT_LE(maxDiff, 1) << c.name << ": the specialised program differs from the general one";
}

INSTANTIATE_TEST_SUITE_P(Models, LightingModelConformance,
                         testing::Range(0, static_cast<int>(conformance::lightingModelCases().size())),
                         [](const testing::TestParamInfo<int>& info) {
                           return conformance::lightingModelCases()[info.param].name;
                         });

// Every model of the list has a case here and GLSL in the oracle: a model added to phong/lighting_models.h
// without either fails this test by name.
TEST(LightingModelOracle, EveryModelIsCoveredAndSupported) {
  for (const LightingModelInfo& info : lightingModels()) {
    Scene s = conformance::baseScene();
    conformance::addObject(s, makeSphere(1.0f, 8, 4), 0);
    s.render.lighting = info.model;
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      s.render.shading = shading;
      std::string why;
      EXPECT_TRUE(oracle::supports(s, Mode::Glsl, &why)) << info.name << ": " << why;
      EXPECT_TRUE(oracle::supports(s, Mode::GlslSpecialized, &why)) << info.name << ": " << why;
    }
    const std::string_view name = info.name;
    if (name == "phong" || name == "blinn-phong" || name == "lambert") continue;  // scenes.cpp's main matrix
    int cases = 0;
    for (const conformance::ModelCase& c : conformance::lightingModelCases()) cases += c.model == info.model;
    EXPECT_EQ(cases, 12) << info.name << ": every shading mode × point, directional and spot light, and textured";
  }
}

// Fixed function has Blinn-Phong and Lambert only; it says so by the model's name.
TEST(LightingModelOracle, FixedFunctionNamesTheModelItLacks) {
  Scene s = conformance::baseScene();
  conformance::addObject(s, makeSphere(1.0f, 8, 4), 0);
  s.render.shading = Shading::Gouraud;
  for (const LightingModelInfo& info : lightingModels()) {
    s.render.lighting = info.model;
    std::string why;
    const bool has = info.name == "blinn-phong" || info.name == "lambert";
    EXPECT_EQ(oracle::supports(s, Mode::FixedFunction, &why), has) << info.name;
    if (!has) {
      EXPECT_NE(why.find(std::string(info.name)), std::string::npos) << why;
      // upload() refuses it with the same words.
      std::string whyGl;
      oracle::GlReference* gl = glReference(&whyGl);
      if (!gl) continue;
      std::string err;
      try {
        gl->upload(s, Mode::FixedFunction);
      } catch (const std::runtime_error& e) {
        err = e.what();
      }
      EXPECT_NE(err.find(std::string(info.name)), std::string::npos) << "upload: " << err;
    }
  }
}

}  // namespace
