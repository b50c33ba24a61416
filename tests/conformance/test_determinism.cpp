// tests/conformance/test_determinism.cpp — the same scene renders to identical bytes, run after run (issue 3,
// section 4).
//
// Expected answer: byte-identical images from one Renderer rendering twice, from two Renderers of the same
// scene, from a scene re-parsed from the same JSON, and from the tiled renderer with 1, 2, 3 and 8 threads.
#include <gtest/gtest.h>

#include "phong/render.h"
#include "phong/scene_io.h"
#include "scenes.h"

using namespace phong;

namespace {

TEST(Determinism, SameSceneSameBytes) {
  const auto& cases = conformance::sceneCases();
  int checked = 0;
  for (const conformance::SceneCase& c : cases) {
    if (c.name.rfind("mesh_", 0) == 0) continue;  // shared data: covered by the conformance matrix
    Scene scene;
    try {
      scene = c.build();
    } catch (const conformance::SceneUnavailable&) {
      continue;  // a mesh or texture file this machine lacks (tex_mesh_*): the matrix reports it
    }
    for (Rasterizer rasterizer : {Rasterizer::Scanline, Rasterizer::Tiled}) {
      RenderOptions options;
      options.rasterizer = rasterizer;
      options.threads = 2;
      Renderer first(scene, options);
      const Image a = first.render();
      const Image again = first.render();
      Renderer second(scene, options);
      const Image b = second.render();
      EXPECT_EQ(a.rgb, again.rgb) << c.name << ": a second frame of the same Renderer differs";
      EXPECT_EQ(a.rgb, b.rgb) << c.name << ": a second Renderer of the same scene differs";
      if (rasterizer == Rasterizer::Tiled)
        for (int threads : {1, 3, 8}) {
          options.threads = threads;
          EXPECT_EQ(Renderer(scene, options).render().rgb, a.rgb) << c.name << ": " << threads << " threads differ";
        }
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(Determinism, DemoSceneParsedTwice) {
  const Image a = renderScene(parseScene(demoSceneJson(), "demo.json"));
  const Image b = renderScene(parseScene(demoSceneJson(), "demo.json"));
  ASSERT_FALSE(a.rgb.empty());
  EXPECT_EQ(a.rgb, b.rgb);
}

}  // namespace
