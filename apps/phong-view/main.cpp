// phong-view: the interactive viewer (docs/viewer.md). Parses the command line and runs the App (viewer.h).
// Exit codes: 0 success, 1 bad input (a scene, a mesh, a script, a failed script step) or no display,
// 2 usage errors.
#include <cstdio>
#include <regex>
#include <string>

#include <CLI/CLI.hpp>

#include "phong/error.h"
#include "phong/scene_io.h"
#include "viewer.h"

int main(int argc, char** argv) {
  CLI::App app{"phong-view " PHONG_VERSION
               " - explore the Phong reflection model live: every term, every light and material parameter,\n"
               "flat, Gouraud and Phong shading side by side, and the explanation of any pixel.",
               "phong-view"};
  app.set_version_flag("--version", std::string("phong-view ") + PHONG_VERSION);
  phong::view::ViewerOptions options;
  std::string size;
  app.add_option("input", options.input, "A scene (.json) or a mesh file (.obj .ply .stl .gltf .glb ...); none: the demo");
  app.add_option("--script", options.script, "Run a scripted session (docs/viewer.md): set, view, click, screenshot, save, quit ...");
  app.add_option("--size", size, "The frame's size WxH (the window adds the panel); default: the scene's image size");
  app.add_option("--threads", options.threads, "Threads for the renderer (default: one per core)")->check(CLI::Range(1, 256));
  app.add_option("--max-image-side", options.maxImageSide,
                 "The largest image width or height a loaded scene may ask for (default " +
                     std::to_string(phong::kDefaultMaxImageSide) + ")")
      ->check(CLI::Range(1, phong::kMaxImageSideCeiling));
  app.footer(
      "Mouse: drag to orbit, shift-drag / middle / right drag to pan, wheel to zoom, click to explain a pixel,\n"
      "drag a light's handle to move it. Keys: R reset camera, F frame all, S screenshot, 1-9 views.\n"
      "Examples:\n"
      "  phong-view\n"
      "  phong-view scenes/demo.json --size 1280x720\n"
      "  phong-view bunny.obj\n"
      "  phong-view scene.json --script session.txt");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!size.empty()) {
    std::smatch m;
    if (!std::regex_match(size, m, std::regex("([0-9]{1,5})x([0-9]{1,5})")) || std::stoi(m[1]) < 16 ||
        std::stoi(m[2]) < 16 || std::stoi(m[1]) > 16384 || std::stoi(m[2]) > 16384) {
      std::fprintf(stderr, "phong-view: --size: expected WxH with 16 to 16384 pixels each, got '%s'\n", size.c_str());
      return 2;
    }
    options.viewWidth = std::stoi(m[1]);
    options.viewHeight = std::stoi(m[2]);
  }

  try {
    phong::view::App viewer(options);
    return viewer.run();
  } catch (const phong::Error& e) {
    std::fprintf(stderr, "phong-view: error: %s\n", e.what());
    return e.code() == phong::ErrorCode::Usage ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "phong-view: error: %s\n", e.what());
    return 1;
  }
}
