// tests/conformance/test_determinism.cpp — the same scene renders to identical bytes, run after run (issue 3,
// section 4).
//
// Expected answer: byte-identical images from one Renderer rendering twice, from two Renderers of the same
// scene, and from a scene re-parsed from the same JSON. When the tiled renderer lands, the same must hold for
// every thread count: add its thread counts to this test.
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
    const Scene scene = c.build();
    Renderer first(scene);
    const Image a = first.render();
    const Image again = first.render();
    Renderer second(scene);
    const Image b = second.render();
    EXPECT_EQ(a.rgb, again.rgb) << c.name << ": a second frame of the same Renderer differs";
    EXPECT_EQ(a.rgb, b.rgb) << c.name << ": a second Renderer of the same scene differs";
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
