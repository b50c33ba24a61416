// tests/conformance/test_pytorch3d_cow.cpp — phong against PyTorch3D's textured-cow goldens (issue 19,
// "Parity with OpenGL"; ../shared/data/reference/pytorch3d).
//
// The goldens are PyTorch3D's `TestRenderMeshes.test_texture_map` images: Keenan Crane's spot cow with its
// texture, 512 × 512, FoVPerspectiveCameras (fov 60°) from look_at_view_transform(2.7, 0, 180) ("front")
// and (2.7, 0, 0) ("back"), one PointLights at (0, 0, ∓2) with PyTorch3D's defaults (ambient 0.5, diffuse
// 0.3, specular 0.2), Materials() (all 1, shininess 64), a white background. The scene here says the same
// in phong's terms, as ../shared/data/reference/pytorch3d-sphere/README.md derives term by term for the
// sphere goldens (Ga = 0, phong lighting, local viewer, area-weighted normals, no culling, screen-space
// interpolation as those goldens were made with); the texture modulates the ambient and diffuse terms alone,
// as PyTorch3D's does (ka = kd, no specular map). PyTorch3D samples without mipmaps and clamps: bilinear,
// clamp to edge.
//
// Expected answer. PyTorch3D samples with grid_sample(align_corners=True): u = 0 and 1 are the centres of the
// first and last texels (texel coordinate u·(W − 1)), half a texel from OpenGL's u·W − ½. Drawn with the UVs
// as the file has them, phong differs along every sharp edge of the texture (measured: 4.9% (front) and
// 4.5% (back) of the interior pixels over 2/255, up to 48/255); with the UVs moved into PyTorch3D's
// convention (u' = (u·(W − 1) + ½)/W, the same for v), it matches: on 99.9% of the interior pixels within
// 2/255, and everywhere within PyTorch3D's own test tolerance (atol 0.05, 12/255). The goldens were written
// with truncation (`(rgb * 255).astype(uint8)`), phong rounds: half the pixels are +1 for that alone. With
// perspective-correct UVs instead of screen-space ones the shifted scene is off on 108 (front) and 80 (back)
// interior pixels rather than 1 and 8: the goldens interpolate affinely.
// Interior: not within one pixel of the golden's background (silhouettes are PyTorch3D's soft blend).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "phong/mesh_io.h"
#include "phong/render.h"
#include "phong/texture.h"
#include "scenes.h"

#ifndef PHONG_SHARED_DATA
#define PHONG_SHARED_DATA "../shared/data"
#endif

using namespace phong;

namespace {

const std::string kDir = std::string(PHONG_SHARED_DATA) + "/reference/pytorch3d/";

struct Agreement {
  long interior = 0, over2 = 0, over12 = 0;
  int largest = 0;
};

Agreement compareWithGolden(const Image& ours, const MipLevel& golden) {
  Agreement a;
  auto background = [&](int x, int y) {
    x = std::clamp(x, 0, golden.width - 1);
    y = std::clamp(y, 0, golden.height - 1);
    return (golden.at(x, y) & 0xffffffu) == 0xffffffu;
  };
  for (int y = 0; y < golden.height; ++y)
    for (int x = 0; x < golden.width; ++x) {
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) edge = edge || background(x + dx, y + dy);
      if (edge) continue;
      ++a.interior;
      int d = 0;
      for (int k = 0; k < 3; ++k)
        d = std::max(d, std::abs(static_cast<int>(ours.pixel(x, y)[k]) -
                                 static_cast<int>(golden.at(x, y) >> (8 * k) & 0xff)));
      a.over2 += d > 2;
      a.over12 += d > 12;
      a.largest = std::max(a.largest, d);
    }
  return a;
}

Scene cowScene(const Mesh& cow, const std::shared_ptr<const Texture>& texture, bool front) {
  const float side = front ? -1.0f : 1.0f;
  Scene s = conformance::baseScene(512, 512);
  s.image.background = glm::vec3(1.0f);
  s.camera.position = {0.0f, 0.0f, side * 2.7f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.fovy = 60.0f;
  s.camera.near = 0.5f;
  s.camera.far = 100.0f;
  s.render.shading = Shading::Phong;
  s.render.lighting = LightingModel::Phong;
  s.render.interpolation = Interpolation::Screen;
  s.render.viewer = Viewer::Local;
  s.render.cull = CullMode::None;
  s.render.normals = NormalMode::Area;
  s.globalAmbient = glm::vec3(0.0f);
  Light light;
  light.type = LightType::Point;
  light.position = {0.0f, 0.0f, side * 2.0f};
  light.ambient = glm::vec3(0.5f);
  light.diffuse = glm::vec3(0.3f);
  light.specular = glm::vec3(0.2f);
  s.lights = {light};
  Material m;
  m.name = "pytorch3d default";
  m.ambient = m.diffuse = m.specular = glm::vec3(1.0f);
  m.emission = glm::vec3(0.0f);
  m.shininess = 64.0f;
  m.diffuseMap.texture = texture;
  m.textureFilter = TextureFilter::Bilinear;
  m.textureWrap = TextureWrap::Clamp;
  conformance::addObject(s, cow, conformance::addMaterial(s, m));
  return s;
}

TEST(PyTorch3DCow, MatchesTheGoldensInPyTorch3DsTexelConvention) {
  if (!std::filesystem::exists(kDir + "cow.obj")) GTEST_SKIP() << "shared test data not present: " << kDir;
  const MeshFile file = loadMeshFile(kDir + "cow.obj");
  ASSERT_EQ(file.meshes.size(), 1u);
  const Mesh& cow = file.meshes[0];
  if (!cow.hasUvs()) GTEST_SKIP() << "this build's OBJ reader gives cow.obj no texture coordinates (vt)";
  const auto texture = loadTexture(kDir + "cow_texture.png");
  const double W = texture->width(), H = texture->height();
  Mesh aligned = cow;  // PyTorch3D's align_corners=True, in OpenGL's convention
  for (glm::vec2& uv : aligned.uvs)
    uv = {static_cast<float>((uv.x * (W - 1) + 0.5) / W), static_cast<float>((uv.y * (H - 1) + 0.5) / H)};

  for (bool front : {true, false}) {
    const auto golden = loadTexture(kDir + (front ? "test_texture_map_front_MeshRasterizer.png"
                                                  : "test_texture_map_back_MeshRasterizer.png"));
    const MipLevel& g = golden->levels(ColorSpace::Linear)[0];
    ASSERT_EQ(g.width, 512);
    for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
      RenderOptions options;
      options.rasterizer = rasterizer;
      const Agreement asFile = compareWithGolden(renderScene(cowScene(cow, texture, front), nullptr, options), g);
      const Agreement asPyTorch3D =
          compareWithGolden(renderScene(cowScene(aligned, texture, front), nullptr, options), g);
      const char* who = rasterizer == Rasterizer::Scanline ? "scanline" : "tiled";
      for (const auto& [what, a] : {std::pair{"OpenGL's texel centres", asFile}, std::pair{"align_corners", asPyTorch3D}})
        std::printf("[pytorch3d] cow %-5s %-8s %-24s %ld interior pixels, over 2/255: %ld (%.2f%%), over 12/255: "
                    "%ld, max %d\n",
                    front ? "front" : "back", who, what, a.interior, a.over2, 100.0 * a.over2 / a.interior, a.over12,
                    a.largest);
      EXPECT_GT(asPyTorch3D.interior, 25000);
      EXPECT_LE(static_cast<double>(asPyTorch3D.over2), 0.001 * asPyTorch3D.interior) << who;
      EXPECT_EQ(asPyTorch3D.over12, 0) << who;
      // The half-texel convention is the cause: without the shift the texture's edges disagree.
      EXPECT_GT(static_cast<double>(asFile.over2), 0.01 * asFile.interior) << who;
    }
  }
}

}  // namespace
