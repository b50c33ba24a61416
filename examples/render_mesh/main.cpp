// render_mesh MESH OUT.png [WIDTH HEIGHT]: a mesh file (OBJ, PLY, STL, glTF, ...) or a scene file rendered
// to a PNG, as `phong render MESH -o OUT.png [--width W --height H]` does.
#include <cstdio>
#include <exception>
#include <string>

#include "phong/image.h"
#include "phong/render.h"
#include "phong/scene_io.h"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: render_mesh MESH OUT.png [WIDTH HEIGHT]\n");
    return 2;
  }
  try {
    // A bare mesh gets a camera framing it from +Z, three lights, and its file's materials or a grey plastic.
    phong::Scene scene = phong::loadSceneOrMesh(argv[1]);
    if (argc == 5) {
      scene.image.width = std::stoi(argv[3]);
      scene.image.height = std::stoi(argv[4]);
    }
    const phong::Image image = phong::renderScene(scene);  // the tiled renderer, on every core
    phong::writePng(argv[2], image);
    std::printf("%s: %d x %d\n", argv[2], image.width, image.height);
    return 0;
  } catch (const std::exception& e) {  // phong::Error names the file and the place
    std::fprintf(stderr, "render_mesh: %s\n", e.what());
    return 1;
  }
}
