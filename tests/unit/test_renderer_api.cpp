// The Renderer's calls for interactive and embedding clients: setCamera (equals preparing the scene anew
// with that camera, the headlight of a scene without lights included), renderInto (the same pixels as
// render(), into the caller's rows, padding untouched; a buffer too small is an error that writes nothing) and
// update (prepares only what changed).
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "phong/error.h"
#include "phong/render.h"
#include "phong/scene_io.h"

using namespace phong;

namespace {

Scene smallDemo() {
  Scene s = demoScene();
  s.image.width = 97;  // not a multiple of the tile or SIMD width
  s.image.height = 61;
  return s;
}

CameraSettings elsewhere() {
  CameraSettings c;
  c.specified = true;
  c.position = {2.5f, 1.5f, 4.0f};
  c.target = {0.2f, 0.0f, 0.0f};
  c.fovy = 50.0f;
  return c;
}

const Rasterizer kBoth[] = {Rasterizer::Tiled, Rasterizer::Scanline};

TEST(RendererApi, SetCameraEqualsAFreshRendererWithThatCamera) {
  for (Rasterizer rasterizer : kBoth) {
    RenderOptions options;
    options.rasterizer = rasterizer;
    Scene scene = smallDemo();
    Renderer r(scene, options);
    const Image before = r.render();
    r.setCamera(elsewhere());
    Scene moved = scene;
    moved.camera = elsewhere();
    const Image expected = renderScene(moved, nullptr, options);
    EXPECT_EQ(r.render().rgb, expected.rgb);
    EXPECT_NE(expected.rgb, before.rgb) << "the camera move should show";
    // Back to the scene's own camera.
    r.setCamera(scene.camera);
    EXPECT_EQ(r.render().rgb, before.rgb);
  }
}

TEST(RendererApi, SetCameraMovesTheHeadlightOfASceneWithoutLights) {
  Scene scene = smallDemo();
  scene.lights.clear();  // one white light at the eye
  Renderer r(scene);
  r.setCamera(elsewhere());
  Scene moved = scene;
  moved.camera = elsewhere();
  EXPECT_EQ(r.render().rgb, renderScene(moved).rgb);
}

TEST(RendererApi, RenderIntoWritesTheSamePixelsIntoTheCallersRows) {
  for (Rasterizer rasterizer : kBoth) {
    RenderOptions options;
    options.rasterizer = rasterizer;
    const Scene scene = smallDemo();
    Renderer r(scene, options);
    const Image expected = r.render();
    const std::size_t packed = 3 * static_cast<std::size_t>(expected.width);
    std::vector<std::uint8_t> tight(packed * expected.height, 0xAB);
    r.renderInto(tight);
    EXPECT_EQ(tight, expected.rgb);
    // Rows 7 bytes apart from the next one's start more than packed: the padding keeps its bytes.
    const std::size_t rowBytes = packed + 7;
    std::vector<std::uint8_t> padded(rowBytes * expected.height, 0xCD);
    r.renderInto(padded, rowBytes);
    for (int y = 0; y < expected.height; ++y) {
      const std::uint8_t* row = &padded[y * rowBytes];
      ASSERT_TRUE(std::equal(row, row + packed, expected.pixel(0, y))) << "row " << y;
      for (std::size_t i = packed; i < rowBytes; ++i) ASSERT_EQ(row[i], 0xCD) << "padding of row " << y;
    }
  }
}

TEST(RendererApi, RenderIntoATooSmallBufferIsAnErrorAndWritesNothing) {
  const Scene scene = smallDemo();
  Renderer r(scene);
  const std::size_t packed = 3 * static_cast<std::size_t>(scene.image.width);
  std::vector<std::uint8_t> small(packed * scene.image.height - 1, 0x11);
  EXPECT_THROW(r.renderInto(small), Error);
  EXPECT_EQ(small, std::vector<std::uint8_t>(small.size(), 0x11));
  std::vector<std::uint8_t> enough(packed * scene.image.height, 0x11);
  try {
    r.renderInto(enough, packed - 1);
    ADD_FAILURE() << "rows shorter than a row of pixels were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Usage);
    EXPECT_NE(e.message().find("cannot hold"), std::string::npos) << e.message();
  }
  EXPECT_EQ(enough, std::vector<std::uint8_t>(enough.size(), 0x11));
}

// update: prepares what changed since the last frame (nothing, the camera, or all), checking a changed scene.
TEST(RendererUpdate, PreparesWhatChangedAndDrawsWhatAFreshRendererDraws) {
  Scene s = demoScene();
  s.image.width = 97;
  s.image.height = 61;
  Renderer r(s);
  const Image first = r.render();
  r.update(s);  // unchanged
  EXPECT_EQ(r.render().rgb, first.rgb);
  s.camera.specified = true;
  s.camera.position = {2.5f, 1.5f, 4.0f};
  r.update(s);  // the camera alone
  EXPECT_EQ(r.render().rgb, Renderer(s).render().rgb);
  s.materials[1].diffuse = {0.1f, 0.9f, 0.1f};
  r.update(s);  // everything
  EXPECT_EQ(r.render().rgb, Renderer(s).render().rgb);
  Scene bad = s;
  bad.camera.near = -1;
  EXPECT_THROW(r.update(bad), Error);
  EXPECT_EQ(r.render().rgb, Renderer(s).render().rgb);  // the previous scene is kept
}

}  // namespace
