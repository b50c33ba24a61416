// The viewer (apps/phong-view) in a scripted session under Xvfb (issue 6). One session edits a scene (a
// light's colour, the shading, the camera), takes screenshots, saves the scene and explains a pixel; the
// tests then check its files against independently computed expectations:
//   - the frame region of the screenshot is byte for byte `phong render` (the CLI) of the saved scene;
//   - the edit took: the saved file has the new values, the orbit turned the camera by the expected
//     angles, and the pixels have the colour structure a red diffuse, white specular light must give;
//   - the panel is there (ImGui's window colour and text fill the panel's area);
//   - the split view's thirds are `phong render --shading flat|gouraud|phong` of the saved scene;
//   - the specular view is renderAovs' specular image, grey under white light, never above the beauty;
//   - the explanation of the clicked pixel has the screenshot's bytes, and the vectors are drawn there;
//   - a failing step stops the session with exit code 1 and names the script line.
// Without an X server (no Xvfb, or it does not start) the program exits 77, which ctest reports as skipped.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "phong/aov.h"
#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene_io.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kDir = PHONG_VIEWER_TEST_DIR;
constexpr int kViewW = 360, kViewH = 240;  // the frame; the window adds the 400-pixel panel
constexpr int kPanelW = 400;
constexpr int kClickX = 180, kClickY = 120;
constexpr int kExitSkip = 77;

std::string display;  // ":N" of the Xvfb the tests run against

// ---- processes ------------------------------------------------------------------------------------------

// Runs `argv` with DISPLAY set (and Mesa's software rasterizer), waits up to `seconds`. Returns the exit
// status, or −1 when it was killed for taking too long.
int run(const std::vector<std::string>& argv, int seconds, const fs::path& stderrFile = {}) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> envText = {"DISPLAY=" + display, "LIBGL_ALWAYS_SOFTWARE=1"};
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("DISPLAY=", 0) != 0) envText.push_back(*e);
  std::vector<char*> env;
  for (std::string& e : envText) env.push_back(e.data());
  env.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!stderrFile.empty())
    posix_spawn_file_actions_addopen(&actions, 2, stderrFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -2;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -3;
}

// An Xvfb of our own, on a display it picks itself (-displayfd), so parallel runs never collide.
class Xvfb {
 public:
  // Returns the reason when it cannot start.
  std::optional<std::string> start() {
    int fds[2];
    if (pipe(fds) != 0) return "pipe failed";
    const std::string fd = std::to_string(fds[1]);
    const char* argv[] = {"Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp",
                          "-noreset", nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawnp(&pid_, "Xvfb", &actions, nullptr, const_cast<char**>(argv), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (rc != 0) {
      close(fds[0]);
      pid_ = 0;
      return "Xvfb is not installed (Debian package xvfb)";
    }
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline && number.find('\n') == std::string::npos) {
      if (poll(&p, 1, 200) > 0) {
        char buffer[32];
        const ssize_t n = read(fds[0], buffer, sizeof buffer);
        if (n <= 0) break;
        number.append(buffer, static_cast<std::size_t>(n));
      }
    }
    close(fds[0]);
    if (number.find('\n') == std::string::npos) {
      stop();
      return "Xvfb did not start";
    }
    display = ":" + number.substr(0, number.find('\n'));
    return std::nullopt;
  }

  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
      pid_ = 0;
    }
  }
  ~Xvfb() { stop(); }

 private:
  pid_t pid_ = 0;
};

// ---- files and images -----------------------------------------------------------------------------------

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

phong::Image crop(const phong::Image& image, int x0, int y0, int w, int h) {
  phong::Image out;
  out.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) std::copy_n(image.pixel(x0 + x, y0 + y), 3, out.pixel(x, y));
  return out;
}

// Pixels whose bytes differ in columns [x0, x1) (both images at least that wide, same height).
int differingPixels(const phong::Image& a, const phong::Image& b, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
      n += p[0] != q[0] || p[1] != q[1] || p[2] != q[2];
    }
  return n;
}

phong::Image renderWithCli(const fs::path& scene, const std::string& name, const std::vector<std::string>& options) {
  const fs::path out = kDir / name;
  std::vector<std::string> argv = {PHONG_CLI, "render", scene.string(), "-o", out.string()};
  argv.insert(argv.end(), options.begin(), options.end());
  EXPECT_EQ(run(argv, 120), 0) << "phong render " << scene;
  return phong::readPng(out.string());
}

// ---- the session ----------------------------------------------------------------------------------------

// A sphere, a cube and a mesh file without normals (a lopsided pyramid, whose average, area and angle
// normals all differ: the viewer generates its normals once and hands them to the renderer, which must not
// change a pixel); one point light behind the camera (so
// its handle is off screen) and a directional light the script turns off; no global ambient and no light
// ambient, so every colour is diffuse or specular.
constexpr const char* kPyramid =
    "v -1 -0.5 -1\nv 1 -0.5 -1\nv 1 -0.5 1\nv -1 -0.5 1\nv 0.3 1 0.2\n"
    "f 4 3 5\nf 3 2 5\nf 2 1 5\nf 1 4 5\nf 1 2 3\nf 1 3 4\n";
constexpr const char* kScene = R"({
  "image": {"width": 320, "height": 200, "background": [0.1, 0.1, 0.1]},
  "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fovy": 45},
  "globalAmbient": [0, 0, 0],
  "lights": [
    {"type": "point", "position": [1.5, 2, 7], "diffuse": [0.8, 0.8, 0.8], "specular": [1, 1, 1]},
    {"type": "directional", "direction": [1, -1, -1], "diffuse": [0.3, 0.5, 0.2], "specular": [0.2, 0.2, 0.2]}
  ],
  "materials": {"white": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.9, 0.9, 0.9], "specular": [0.6, 0.6, 0.6],
                          "shininess": 24}},
  "objects": [
    {"mesh": {"primitive": "sphere", "radius": 1, "segments": 40, "rings": 20}, "material": "white"},
    {"mesh": {"primitive": "cube", "size": 0.8}, "material": "white", "shading": "flat",
     "transform": {"rotate": [20, 30, 0], "translate": [1.6, -0.2, -0.5]}},
    {"mesh": "pyramid.obj", "material": "white", "transform": {"scale": 0.6, "rotate": [20, 30, 0], "translate": [-1.7, 0.3, 0]}}
  ]
})";

constexpr const char* kScript = R"(# set, view, click, screenshot, save: the steps of issue 6
gizmos off
set lights[0].diffuse 1 0 0
set lights[1].diffuse 0 0 0
set lights[1].specular 0 0 0
set shading gouraud
orbit 30 -10
screenshot beauty.png
save saved.json
click 180 120
explain pixel.json
gizmos on
screenshot gizmos.png
gizmos off
view specular
screenshot specular.png
view split
screenshot split.png
wipe flat phong 100
view wipe
screenshot wipe.png
quit
)";

struct Session {
  int exitCode = -100;
  phong::Image beauty, gizmos, specular, split, wipe;
  Json saved, pixel;
};

Session* session = nullptr;

void writeScene() {
  fs::create_directories(kDir);
  writeText(kDir / "scene.json", kScene);
  writeText(kDir / "pyramid.obj", kPyramid);
}

class ViewerSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (session) return;
    session = new Session;
    fs::remove_all(kDir);
    writeScene();
    writeText(kDir / "session.txt", kScript);
    // The script's relative paths are relative to the current directory: run from kDir.
    const fs::path cwd = fs::current_path();
    fs::current_path(kDir);
    session->exitCode = run({PHONG_VIEW, "scene.json", "--size", std::to_string(kViewW) + "x" + std::to_string(kViewH),
                             "--script", "session.txt"},
                            300, kDir / "viewer.stderr");
    fs::current_path(cwd);
    if (session->exitCode != 0) return;
    session->beauty = phong::readPng((kDir / "beauty.png").string());
    session->gizmos = phong::readPng((kDir / "gizmos.png").string());
    session->specular = phong::readPng((kDir / "specular.png").string());
    session->split = phong::readPng((kDir / "split.png").string());
    session->wipe = phong::readPng((kDir / "wipe.png").string());
    session->saved = Json::parse(readText(kDir / "saved.json"));
    session->pixel = Json::parse(readText(kDir / "pixel.json"));
  }
  void SetUp() override {
    ASSERT_EQ(session->exitCode, 0) << "phong-view failed; its messages: " << readText(kDir / "viewer.stderr");
  }
};

TEST_F(ViewerSession, ScreenshotIsTheWindowFrameAndPanel) {
  EXPECT_EQ(session->beauty.width, kViewW + kPanelW);
  EXPECT_EQ(session->beauty.height, kViewH);
}

TEST_F(ViewerSession, FrameRegionEqualsPhongRenderOfTheSavedScene) {
  const phong::Image reference = renderWithCli(kDir / "saved.json", "reference.png", {});
  ASSERT_EQ(reference.width, kViewW) << "the saved scene has the view's size";
  ASSERT_EQ(reference.height, kViewH);
  const phong::Image frame = crop(session->beauty, 0, 0, kViewW, kViewH);
  EXPECT_EQ(differingPixels(frame, reference, 0, kViewW), 0);
}

TEST_F(ViewerSession, SavedSceneHasTheEdits) {
  const Json& s = session->saved;
  EXPECT_EQ(s.at("lights")[0].at("diffuse"), Json::parse("[1, 0, 0]"));
  EXPECT_EQ(s.at("lights")[1].at("diffuse"), Json::parse("[0, 0, 0]"));
  EXPECT_EQ(s.at("render").at("shading"), "gouraud");
  EXPECT_FALSE(s.at("objects")[1].contains("shading")) << "the shorthand clears the objects' own shading";
  EXPECT_EQ(s.at("image").at("width"), kViewW);
  EXPECT_EQ(s.at("image").at("height"), kViewH);
  // orbit 30 -10 at 0.3 degrees per pixel, from (0, 0, 5) about the origin: a drag right by 30 turns the eye
  // 9° about +Y toward −X (the scene turns right), a drag up by 10 lowers it 3°, at the same distance.
  const Json& p = s.at("camera").at("position");
  const glm::vec3 eye(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
  EXPECT_NEAR(glm::length(eye), 5.0f, 1e-4f);
  EXPECT_NEAR(std::atan2(eye.x, eye.z) * 180.0 / M_PI, -9.0, 1e-3);
  EXPECT_NEAR(std::asin(eye.y / glm::length(eye)) * 180.0 / M_PI, -3.0, 1e-3);
}

TEST_F(ViewerSession, PixelsHaveTheColoursOfARedDiffuseWhiteSpecularLight) {
  // With Ga = 0, La = 0, one light of Ld = (1,0,0) and Ls = (1,1,1) on a grey material, every lit pixel is
  // (diffuse + specular, specular, specular): green equals blue, red is at least green, and the diffuse
  // term makes most of the sphere clearly red. The background is round(0.1·255) = 26 in every channel.
  const phong::Image frame = crop(session->beauty, 0, 0, kViewW, kViewH);
  int background = 0, red = 0, surface = 0;
  for (int y = 0; y < kViewH; ++y)
    for (int x = 0; x < kViewW; ++x) {
      const std::uint8_t* c = frame.pixel(x, y);
      if (c[0] == 26 && c[1] == 26 && c[2] == 26) {
        ++background;
        continue;
      }
      ++surface;
      EXPECT_LE(std::abs(c[1] - c[2]), 1) << "green and blue differ at " << x << "," << y;
      EXPECT_GE(c[0] + 1, c[1]) << "less red than green at " << x << "," << y;
      red += c[0] > c[1] + 40;
    }
  EXPECT_GT(surface, kViewW * kViewH / 10);
  EXPECT_GT(background, kViewW * kViewH / 3);
  EXPECT_GT(red, surface / 2);
}

TEST_F(ViewerSession, PanelIsPresent) {
  // ImGui's dark style window background, made opaque: round(0.06·255) = 15. The panel's text is light
  // grey to white on it.
  int windowBg = 0, text = 0;
  for (int y = 0; y < kViewH; ++y)
    for (int x = kViewW; x < kViewW + kPanelW; ++x) {
      const std::uint8_t* c = session->beauty.pixel(x, y);
      windowBg += c[0] == 15 && c[1] == 15 && c[2] == 15;
      text += c[0] > 200 && c[1] > 200 && c[2] > 200;
    }
  const int area = kPanelW * kViewH;
  EXPECT_GT(windowBg, area / 5) << "too few pixels of the panel's background colour";
  EXPECT_GT(text, area / 200) << "no text in the panel";
}

TEST_F(ViewerSession, SplitViewThirdsAreTheThreeShadings) {
  const fs::path saved = kDir / "saved.json";
  const phong::Image flat = renderWithCli(saved, "flat.png", {"--shading", "flat"});
  const phong::Image gouraud = renderWithCli(saved, "gouraud.png", {"--shading", "gouraud"});
  const phong::Image phongShaded = renderWithCli(saved, "phong.png", {"--shading", "phong"});
  const phong::Image frame = crop(session->split, 0, 0, kViewW, kViewH);
  EXPECT_EQ(differingPixels(frame, flat, 0, kViewW / 3), 0);
  EXPECT_EQ(differingPixels(frame, gouraud, kViewW / 3, 2 * kViewW / 3), 0);
  EXPECT_EQ(differingPixels(frame, phongShaded, 2 * kViewW / 3, kViewW), 0);
  // And the three differ from each other where the sphere is (the view really switches shading).
  EXPECT_GT(differingPixels(flat, phongShaded, 0, kViewW), 1000);
}

TEST_F(ViewerSession, WipeShowsTwoShadingsEitherSideOfTheDivider) {
  const fs::path saved = kDir / "saved.json";
  const phong::Image flat = renderWithCli(saved, "flat.png", {"--shading", "flat"});
  const phong::Image phongShaded = renderWithCli(saved, "phong.png", {"--shading", "phong"});
  const phong::Image frame = crop(session->wipe, 0, 0, kViewW, kViewH);
  EXPECT_EQ(differingPixels(frame, flat, 0, 100), 0);
  EXPECT_EQ(differingPixels(frame, phongShaded, 101, kViewW), 0);  // column 100 holds the divider line
  for (int y = 0; y < kViewH; ++y) {
    const std::uint8_t* c = frame.pixel(100, y);
    EXPECT_TRUE(c[0] == 255 && c[1] == 255 && c[2] == 255) << "the divider at row " << y;
  }
}

TEST_F(ViewerSession, SpecularViewIsTheSpecularTerm) {
  const phong::Scene scene = phong::loadSceneFile((kDir / "saved.json").string());
  const phong::Image expected = phong::aovImage(phong::renderAovs(scene), phong::Aov::Specular);
  const phong::Image frame = crop(session->specular, 0, 0, kViewW, kViewH);
  EXPECT_EQ(differingPixels(frame, expected, 0, kViewW), 0);
  // White Ls on a grey Ms: grey everywhere, never brighter than the beauty image it is a term of.
  const phong::Image beauty = crop(session->beauty, 0, 0, kViewW, kViewH);
  int lit = 0;
  for (int y = 0; y < kViewH; ++y)
    for (int x = 0; x < kViewW; ++x) {
      const std::uint8_t *s = frame.pixel(x, y), *b = beauty.pixel(x, y);
      ASSERT_TRUE(s[0] == s[1] && s[1] == s[2]) << x << "," << y;
      if (b[0] != 26 || b[1] != 26) {
        EXPECT_LE(s[1], b[1] + 1) << x << "," << y;
      }
      lit += s[0] > 100;
    }
  EXPECT_GT(lit, 20) << "no highlight in the specular view";
}

TEST_F(ViewerSession, ClickedPixelIsExplainedWithTheShownBytes) {
  const Json& e = session->pixel;
  EXPECT_EQ(e.at("pixel"), Json::parse("[180, 120]"));
  ASSERT_FALSE(e.at("background").get<bool>()) << "the click is on the sphere";
  EXPECT_EQ(e.at("shading"), "gouraud");
  const std::uint8_t* shown = session->beauty.pixel(kClickX, kClickY);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(e.at("rgb8Tiled")[c].get<int>(), shown[c]) << "channel " << c;
    EXPECT_LE(std::abs(e.at("rgb8")[c].get<int>() - shown[c]), 1) << "channel " << c;
  }
}

TEST_F(ViewerSession, VectorsAreDrawnAtTheClickedPixel) {
  // gizmos.png is beauty.png plus the vectors: every difference in the frame lies near the click (the
  // vectors are 0.18 of the scene's radius long, well under 100 pixels here), and there are some.
  int near = 0, far = 0;
  for (int y = 0; y < kViewH; ++y)
    for (int x = 0; x < kViewW; ++x) {
      const std::uint8_t *a = session->beauty.pixel(x, y), *b = session->gizmos.pixel(x, y);
      if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) continue;
      (std::hypot(x - kClickX, y - kClickY) < 100 ? near : far)++;
    }
  EXPECT_GT(near, 50);
  EXPECT_EQ(far, 0);
}

// ---- the mouse ------------------------------------------------------------------------------------------

// A second session with a light in view: its handle dragged, then the camera orbited by a drag.
constexpr const char* kLitScene = R"({
  "image": {"width": 360, "height": 240},
  "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fovy": 45},
  "lights": [{"type": "point", "position": [-1, 0.8, 1.5]}],
  "objects": [{"mesh": {"primitive": "sphere", "radius": 0.8}}]
})";

// The raster position of a world point: OpenGL's viewport transform, y down (docs/architecture.md).
glm::vec2 rasterOf(const phong::CameraMatrices& camera, glm::vec3 pWorld) {
  const glm::vec4 pClip = camera.clipFromWorld * glm::vec4(pWorld, 1.0f);
  return {(pClip.x / pClip.w * 0.5f + 0.5f) * kViewW, (0.5f - pClip.y / pClip.w * 0.5f) * kViewH};
}

glm::vec3 vec3Of(const Json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()}; }

TEST(ViewerMouse, DraggingALightHandleMovesTheLightUnderTheMouse) {
  fs::create_directories(kDir);
  writeText(kDir / "lit.json", kLitScene);
  const phong::Scene scene = phong::loadSceneFile((kDir / "lit.json").string());
  const phong::CameraMatrices camera = phong::resolveCamera(scene);
  const glm::vec2 handle = rasterOf(camera, scene.lights[0].position);
  ASSERT_TRUE(handle.x > 10 && handle.x < kViewW - 10 && handle.y > 10 && handle.y < kViewH - 10) << "in view";
  const int toX = 60, toY = 200;
  writeText(kDir / "mouse.txt", "drag left " + std::to_string(int(handle.x)) + " " + std::to_string(int(handle.y)) +
                                    " " + std::to_string(toX) + " " + std::to_string(toY) +
                                    "\nsave dragged.json\ndrag left 250 60 310 60\nsave orbited.json\nquit\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(kDir);
  const int rc = run({PHONG_VIEW, "lit.json", "--size", "360x240", "--script", "mouse.txt"}, 120, kDir / "mouse.stderr");
  fs::current_path(cwd);
  ASSERT_EQ(rc, 0) << readText(kDir / "mouse.stderr");

  // The light now projects onto the centre of the pixel the drag ended on, at the depth it had.
  const Json dragged = Json::parse(readText(kDir / "dragged.json"));
  const glm::vec3 moved = vec3Of(dragged.at("lights")[0].at("position"));
  const glm::vec2 at = rasterOf(camera, moved);
  EXPECT_NEAR(at.x, toX + 0.5f, 0.01f);
  EXPECT_NEAR(at.y, toY + 0.5f, 0.01f);
  const auto depth = [&](glm::vec3 p) { return (camera.viewFromWorld * glm::vec4(p, 1.0f)).z; };
  EXPECT_NEAR(depth(moved), depth(scene.lights[0].position), 1e-3f);
  EXPECT_EQ(vec3Of(dragged.at("camera").at("position")), glm::vec3(0, 0, 5)) << "the drag moved only the light";

  // A drag of 60 pixels to the right, away from the handle, orbits the camera by 60 · 0.3 = 18 degrees.
  const glm::vec3 eye = vec3Of(Json::parse(readText(kDir / "orbited.json")).at("camera").at("position"));
  EXPECT_NEAR(std::atan2(eye.x, eye.z) * 180.0 / M_PI, -18.0, 1e-3);
  EXPECT_NEAR(eye.y, 0.0f, 1e-5f);
}

// ---- failures -------------------------------------------------------------------------------------------

// A lighting model and one of its material parameters set by script steps: the saved file has both, the frame
// is `phong render` of it, and the clicked pixel is explained with the model's parameter and quantities.
TEST(ViewerScript, LightingModelAndItsParameterAreSceneEdits) {
  writeScene();
  writeText(kDir / "model.txt",
            "gizmos off\nset lighting cook-torrance\nset materials.white.roughness 0.2\nscreenshot model.png\n"
            "save model.json\nclick 180 120\nexplain model-pixel.json\nquit\n");
  const fs::path cwd = fs::current_path();
  fs::current_path(kDir);
  const int code = run({PHONG_VIEW, "scene.json", "--size", std::to_string(kViewW) + "x" + std::to_string(kViewH),
                        "--script", "model.txt"},
                       300, kDir / "model.stderr");
  fs::current_path(cwd);
  ASSERT_EQ(code, 0) << readText(kDir / "model.stderr");
  const Json saved = Json::parse(readText(kDir / "model.json"));
  EXPECT_EQ(saved.at("render").at("lighting"), "cook-torrance");
  EXPECT_NEAR(saved.at("materials").at("white").at("roughness").get<double>(), 0.2, 1e-6);
  const phong::Image reference = renderWithCli(kDir / "model.json", "model-reference.png", {});
  const phong::Image frame = crop(phong::readPng((kDir / "model.png").string()), 0, 0, kViewW, kViewH);
  EXPECT_EQ(differingPixels(frame, reference, 0, kViewW), 0);
  const Json e = Json::parse(readText(kDir / "model-pixel.json"));
  ASSERT_FALSE(e.at("background").get<bool>());
  EXPECT_EQ(e.at("lighting"), "cook-torrance");
  EXPECT_NEAR(e.at("material").at("parameters").at("roughness").get<double>(), 0.2, 1e-6);
  EXPECT_TRUE(e.at("lights")[0].at("model").contains("D"));
}

TEST(ViewerScript, FailingStepStopsWithItsLine) {
  writeScene();
  writeText(kDir / "bad-step.txt", "set lights[0].diffuse 1 0 0\n\nset lights[7].diffuse 1 0 0\nquit\n");
  const fs::path err = kDir / "bad-step.stderr";
  EXPECT_EQ(run({PHONG_VIEW, (kDir / "scene.json").string(), "--script", (kDir / "bad-step.txt").string()}, 120, err),
            1);
  const std::string message = readText(err);
  EXPECT_NE(message.find("bad-step.txt:3:"), std::string::npos) << message;
  EXPECT_NE(message.find("lights[7]"), std::string::npos) << message;
}

// The image-size limit is phong's (--max-image-side): a scene beyond it is refused before any window, with
// the message naming the limit and the option.
TEST(ViewerLimits, MaxImageSideBoundsTheLoadedScene) {
  writeScene();
  writeText(kDir / "quit.txt", "quit\n");
  const fs::path err = kDir / "limit.stderr";
  EXPECT_EQ(run({PHONG_VIEW, (kDir / "scene.json").string(), "--max-image-side", "16", "--script",
                 (kDir / "quit.txt").string()},
                60, err),
            1);
  const std::string message = readText(err);
  EXPECT_NE(message.find("16"), std::string::npos) << message;
  EXPECT_NE(message.find("--max-image-side"), std::string::npos) << message;
  EXPECT_EQ(run({PHONG_VIEW, (kDir / "scene.json").string(), "--max-image-side", "0"}, 60, err), 2);
}

TEST(ViewerScript, UnknownStepIsAUsageErrorBeforeAnyWindow) {
  writeScene();
  writeText(kDir / "unknown.txt", "view beauty\nfly away\n");
  const fs::path err = kDir / "unknown.stderr";
  EXPECT_EQ(run({PHONG_VIEW, (kDir / "scene.json").string(), "--script", (kDir / "unknown.txt").string()}, 60, err), 2);
  EXPECT_NE(readText(err).find("unknown.txt:2: unknown step 'fly'"), std::string::npos) << readText(err);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  Xvfb xvfb;
  if (const std::optional<std::string> reason = xvfb.start()) {
    std::printf("SKIPPED: no X server for the viewer test: %s\n", reason->c_str());
    return kExitSkip;
  }
  const int result = RUN_ALL_TESTS();
  delete session;
  return result;
}
