// Per-term images (include/phong/aov.h): the colour terms add up to the beauty image before clamping; the
// geometric buffers hold what analytic geometry says (depth, normals, ids, coverage); the file forms
// hold the exact values.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "phong/aov.h"
#include "phong/error.h"
#include "phong/lighting_models.h"
#include "phong/render.h"
#include "phong/scene_io.h"

#include "lighting/lighting.h"

using namespace phong;
namespace fs = std::filesystem;

namespace {

const RenderOptions kScanline{Rasterizer::Scanline, 1, std::nullopt};

Scene demoAt(int w, int h) {
  Scene s = demoScene();
  s.image.width = w;
  s.image.height = h;
  return s;
}

Scene withShading(Scene s, Shading shading) {
  s.render.shading = shading;
  for (Object& o : s.objects) o.shading.reset();
  return s;
}

std::vector<std::uint8_t> slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Over the covered pixels: emission + ambient + diffuse + specular, quantised, against the beauty image
// (within 1 unit each, asserted); how many pixels are covered and how many match exactly.
struct TermsSum {
  std::size_t covered = 0, exact = 0;
};
TermsSum checkTermsAddUp(const AovBuffers& b, const Image& beauty) {
  TermsSum t;
  for (std::size_t i = 0; i < b.covered.size(); ++i) {
    if (!b.covered[i]) continue;
    ++t.covered;
    const glm::vec3 sum = b.emission[i] + b.ambient[i] + b.diffuse[i] + b.specular[i];
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      const int q = lighting::quantize(sum[c]);
      EXPECT_LE(std::abs(q - beauty.rgb[3 * i + c]), 1) << i;
      same = same && q == beauty.rgb[3 * i + c];
    }
    t.exact += same;
  }
  return t;
}

}  // namespace

// emission + ambient + diffuse + specular, clamped and quantised, is the beauty image (Phong and flat:
// the terms of one evaluation; within 1 unit where float summation order rounds differently).
TEST(Aov, ColourTermsAddUpToTheBeautyImage) {
  for (Shading shading : {Shading::Phong, Shading::Flat}) {
    SCOPED_TRACE(int(shading));
    const Scene s = withShading(demoAt(192, 108), shading);
    const Image beauty = renderScene(s, nullptr, kScanline);
    const AovBuffers b = renderAovs(s);
    for (std::size_t i = 0; i < b.covered.size(); ++i)
      if (!b.covered[i]) EXPECT_EQ(b.diffuse[i], glm::vec3(0.0f));
    const TermsSum t = checkTermsAddUp(b, beauty);
    EXPECT_GT(t.covered, b.covered.size() / 3);
    EXPECT_GE(t.exact, t.covered * 999 / 1000);
  }
}

// The same for every lighting model of the list, each material given parameters other than the defaults
// (so that the terms are the model's as the material sets it): the terms add up to the model's image, a
// model without a specular weight has a zero specular image, and the models' images differ from Phong's.
TEST(Aov, ColourTermsAddUpToTheBeautyImageForEveryModel) {
  Scene base = withShading(demoAt(128, 72), Shading::Phong);
  for (Object& o : base.objects) o.lighting.reset();
  for (Material& m : base.materials)
    for (const LightingModelParameter& p : lightingModelParameters())
      m.parameters[std::string(p.name)] = p.integer ? std::round(0.5f * (p.min + p.max)) : p.min + 0.6f * (p.max - p.min);
  base.render.lighting = LightingModel::Phong;
  const Image phong = renderScene(base, nullptr, kScanline);
  for (const LightingModelInfo& model : lightingModels()) {
    SCOPED_TRACE(std::string(model.name));
    Scene s = base;
    s.render.lighting = model.model;
    const Image beauty = renderScene(s, nullptr, kScanline);
    const AovBuffers b = renderAovs(s);
    const auto [covered, exact] = checkTermsAddUp(b, beauty);
    std::size_t lit = 0, specular = 0;
    for (std::size_t i = 0; i < b.covered.size(); ++i) {
      if (!b.covered[i]) continue;
      lit += b.diffuse[i] != glm::vec3(0.0f);
      specular += b.specular[i] != glm::vec3(0.0f);
    }
    EXPECT_GT(covered, b.covered.size() / 3);
    EXPECT_GE(exact, covered * 999 / 1000);
    EXPECT_GT(lit, covered / 2);
    if (model.specular == "0")
      EXPECT_EQ(specular, 0u);
    else
      EXPECT_GT(specular, 0u);
    if (model.model != LightingModel::Phong) {
      EXPECT_NE(beauty.rgb, phong.rgb);
    }
  }
}

// Gouraud interpolates the clamped vertex colours; in a dim scene nothing clamps and the interpolated
// terms add up to the beauty image too.
TEST(Aov, GouraudTermsAddUpWhereNothingClamps) {
  Scene s = withShading(demoAt(160, 90), Shading::Gouraud);
  for (Light& l : s.lights) l.diffuse *= 0.3f, l.specular *= 0.3f;
  const Image beauty = renderScene(s, nullptr, kScanline);
  const AovBuffers b = renderAovs(s);
  for (std::size_t i = 0; i < b.covered.size(); ++i) {
    if (!b.covered[i]) continue;
    const glm::vec3 sum = b.emission[i] + b.ambient[i] + b.diffuse[i] + b.specular[i];
    for (int c = 0; c < 3; ++c) {
      ASSERT_LT(sum[c], 1.0f) << "the scene must not clamp";
      ASSERT_LE(std::abs(lighting::quantize(sum[c]) - beauty.rgb[3 * i + c]), 1) << i;
    }
  }
}

// Each term alone: a light with only an ambient colour and no global ambient gives emission and ambient,
// and zero diffuse and specular.
TEST(Aov, EachTermAlone) {
  const Scene s = parseScene(R"({
    "image": {"width": 40, "height": 30},
    "globalAmbient": [0, 0, 0],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "ambient": [0.25, 0.5, 1], "diffuse": [0, 0, 0],
                "specular": [0, 0, 0]}],
    "materials": {"m": {"ambient": [0.4, 0.4, 0.4], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                        "shininess": 8, "emission": [0.125, 0.25, 0.375]}},
    "objects": [{"mesh": {"primitive": "sphere"}, "material": "m"}]})",
                             "t.json");
  const AovBuffers b = renderAovs(s);
  int covered = 0;
  for (std::size_t i = 0; i < b.covered.size(); ++i) {
    if (!b.covered[i]) continue;
    ++covered;
    EXPECT_EQ(b.emission[i], glm::vec3(0.125f, 0.25f, 0.375f));
    EXPECT_NEAR(b.ambient[i].x, 0.1f, 1e-6);  // att·La·Ma with att = 1
    EXPECT_NEAR(b.ambient[i].y, 0.2f, 1e-6);
    EXPECT_NEAR(b.ambient[i].z, 0.4f, 1e-6);
    EXPECT_EQ(b.diffuse[i], glm::vec3(0.0f));
    EXPECT_EQ(b.specular[i], glm::vec3(0.0f));
  }
  EXPECT_GT(covered, 100);
}

// A plane facing the camera: depth is OpenGL's window z at its distance, the normal is the plane's, the
// object id is the object's, coverage is 1 everywhere on it (no seam, no overlap between its triangles).
TEST(Aov, GeometryOfAPlane) {
  const Scene s = parseScene(R"({
    "image": {"width": 64, "height": 48},
    "camera": {"position": [0, 4, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovy": 60, "near": 0.5, "far": 20},
    "objects": [{"mesh": {"primitive": "cube", "size": 0.2}, "transform": {"translate": [5, 0, 0]}},
                {"mesh": {"primitive": "plane", "size": 20, "subdivisions": 7}}]})",
                             "p.json");
  const AovBuffers b = renderAovs(s);
  const double n = 0.5, f = 20, d = 4;
  const double z = 0.5 * ((f + n) / (f - n) - 2 * f * n / ((f - n) * d)) + 0.5;
  std::set<std::uint32_t> triangles;
  for (std::size_t i = 0; i < b.covered.size(); ++i) {
    ASSERT_TRUE(b.covered[i]) << "the plane fills the view";
    EXPECT_NEAR(b.depth[i], z, 1e-5);
    EXPECT_NEAR(b.normal[i].y, 1.0f, 1e-6);
    EXPECT_EQ(b.objectId[i], 1u);
    EXPECT_EQ(b.coverage[i], 1u) << "pixel " << i;
    ASSERT_LT(b.triangleId[i], 2u * 7 * 7);
    triangles.insert(b.triangleId[i]);
  }
  EXPECT_GT(triangles.size(), 10u);
}

// A closed sphere with back faces culled is covered once; without culling its back shows through the
// coverage count (2), and the normal is the sphere's radial direction.
TEST(Aov, CoverageOfAClosedMesh) {
  Scene s = parseScene(R"({"image": {"width": 64, "height": 64},
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0]},
    "objects": [{"mesh": {"primitive": "sphere", "segments": 48, "rings": 24}}]})",
                       "s.json");
  AovBuffers b = renderAovs(s);
  int inside = 0;
  for (std::size_t i = 0; i < b.covered.size(); ++i) {
    EXPECT_EQ(b.coverage[i], b.covered[i] ? 1u : 0u) << i;
    inside += b.covered[i];
  }
  EXPECT_GT(inside, 500);
  // The normal of phong shading at a pixel of a sphere about the origin points away from the centre
  // (within the polygonal approximation's error).
  const AovBuffers withP = b;
  s.render.cull = CullMode::None;
  b = renderAovs(s);
  int twice = 0;
  for (std::size_t i = 0; i < b.covered.size(); ++i) twice += b.coverage[i] == 2;
  EXPECT_GE(twice, inside * 95 / 100);
  EXPECT_NEAR(glm::length(withP.normal[32 * 64 + 32]), 1.0f, 1e-5);
  EXPECT_GT(withP.normal[32 * 64 + 32].z, 0.99f);  // the centre pixel faces the camera
}

TEST(Aov, FileForms) {
  const Scene s = demoAt(48, 27);
  const AovBuffers b = renderAovs(s);
  const fs::path dir = fs::temp_directory_path() / ("phong-aov-" + std::to_string(::getpid()));
  fs::create_directories(dir);

  // PFM: header, then rows bottom to top, little-endian floats.
  writeAov((dir / "d.pfm").string(), b, Aov::Diffuse);
  const std::vector<std::uint8_t> pfm = slurp(dir / "d.pfm");
  const std::string header = "PF\n48 27\n-1.0\n";
  ASSERT_EQ(pfm.size(), header.size() + 48 * 27 * 12);
  EXPECT_EQ(std::string(pfm.begin(), pfm.begin() + header.size()), header);
  for (int y = 0; y < 27; ++y)
    for (int x = 0; x < 48; ++x) {
      float v[3];
      std::memcpy(v, &pfm[header.size() + ((26 - y) * 48 + x) * 12], 12);
      ASSERT_EQ(v[1], b.diffuse[y * 48 + x].y);
    }
  writeAov((dir / "z.pfm").string(), b, Aov::Depth);
  EXPECT_EQ(slurp(dir / "z.pfm").size(), std::string("Pf\n48 27\n-1.0\n").size() + 48 * 27 * 4);

  // u32: magic, size, ids.
  writeAov((dir / "t.u32").string(), b, Aov::TriangleId);
  const std::vector<std::uint8_t> raw = slurp(dir / "t.u32");
  ASSERT_EQ(raw.size(), 16u + 48 * 27 * 4);
  EXPECT_EQ(std::string(raw.begin(), raw.begin() + 8), "PHONGU32");
  std::uint32_t w, h, id;
  std::memcpy(&w, &raw[8], 4);
  std::memcpy(&h, &raw[12], 4);
  EXPECT_EQ(w, 48u);
  EXPECT_EQ(h, 27u);
  for (std::size_t i = 0; i < 48 * 27; ++i) {
    std::memcpy(&id, &raw[16 + 4 * i], 4);
    ASSERT_EQ(id, b.triangleId[i]);
  }

  // PNG: the 8-bit picture; background black.
  writeAov((dir / "n.png").string(), b, Aov::Normal);
  const Image n = readPng((dir / "n.png").string());
  EXPECT_EQ(n.rgb, aovImage(b, Aov::Normal).rgb);
  for (std::size_t i = 0; i < b.covered.size(); ++i) {
    if (!b.covered[i]) {
      ASSERT_EQ(n.rgb[3 * i] + n.rgb[3 * i + 1] + n.rgb[3 * i + 2], 0);
    }
  }

  // Bad forms are errors naming the file, and write nothing.
  EXPECT_THROW(writeAov((dir / "x.jpg").string(), b, Aov::Diffuse), Error);
  EXPECT_THROW(writeAov((dir / "x.u32").string(), b, Aov::Diffuse), Error);
  EXPECT_FALSE(fs::exists(dir / "x.jpg"));
  EXPECT_FALSE(fs::exists(dir / "x.u32"));
  fs::remove_all(dir);
}

// Asked for the geometry alone (what `phong render --aov depth=… --aov normal=…` asks for), renderAovs draws
// the reference frame with its GeometryOutputs instead of evaluating every term: the same buffers bit for
// bit, so the same files, in every form, whatever the shading, culling and sample count.
TEST(Aov, TheGeometryAloneIsWhatEveryTermGives) {
  const Aov geometry[] = {Aov::Depth, Aov::Normal, Aov::ObjectId, Aov::TriangleId};
  const fs::path dir = fs::temp_directory_path() / ("phong-aov-geometry-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
    for (int variant = 0; variant < 3; ++variant) {
      Scene s = withShading(demoAt(96, 54), shading);
      if (variant == 1) {
        s.render.cull = CullMode::None;
        s.render.twoSided = true;
      }
      if (variant == 2) s.render.samples = 4;
      SCOPED_TRACE(testing::Message() << "shading " << int(shading) << " variant " << variant);
      const AovBuffers all = renderAovs(s);
      for (std::size_t k = 1; k <= 4; ++k) {
        const AovBuffers alone = renderAovs(s, std::span(geometry, k));
        EXPECT_EQ(0, std::memcmp(alone.depth.data(), all.depth.data(), all.depth.size() * 4));
        EXPECT_EQ(0, std::memcmp(alone.viewDepth.data(), all.viewDepth.data(), all.viewDepth.size() * 4));
        EXPECT_EQ(0, std::memcmp(alone.normal.data(), all.normal.data(), all.normal.size() * 12));
        EXPECT_EQ(alone.objectId, all.objectId);
        EXPECT_EQ(alone.triangleId, all.triangleId);
        EXPECT_EQ(alone.covered, all.covered);
        EXPECT_TRUE(alone.diffuse.empty()) << "the terms were not evaluated";
      }
      const AovBuffers alone = renderAovs(s, geometry);
      for (Aov a : geometry)
        for (const char* ext : {".png", ".pfm", ".u32"}) {
          if (!aovFormProblem(a, ext).empty()) continue;
          const fs::path x = dir / (std::string("all") + ext), y = dir / (std::string("alone") + ext);
          writeAov(x.string(), all, a);
          writeAov(y.string(), alone, a);
          EXPECT_EQ(slurp(x), slurp(y)) << aovName(a) << ext;
        }
    }
  // Any other AOV among them: every buffer, as renderAovs(scene).
  const Aov mixed[] = {Aov::Depth, Aov::Specular};
  EXPECT_FALSE(renderAovs(demoAt(32, 18), mixed).specular.empty());
  fs::remove_all(dir);
}

TEST(Aov, Names) {
  for (Aov a : {Aov::Ambient, Aov::Diffuse, Aov::Specular, Aov::Emission, Aov::Normal, Aov::Depth,
                Aov::ObjectId, Aov::TriangleId, Aov::Coverage})
    EXPECT_EQ(aovFromName(aovName(a)), a);
  EXPECT_FALSE(aovFromName("diffuse "));
  EXPECT_FALSE(aovFromName("beauty"));
}
