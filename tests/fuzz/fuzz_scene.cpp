// tests/fuzz/fuzz_scene.cpp — libFuzzer target for the scene parser (src/io/scene_parser.cpp): JSON text in,
// a Scene or a phong::Error out, nothing else (no other exception, no crash, no hang, no huge allocation).
//
// The scene "lives" in a private temporary folder holding three tiny meshes (a.obj, b.ply, c.stl), so mesh
// paths the fuzzer invents resolve to them or to nothing. Inputs containing '/' or '\' are skipped: an
// absolute or escaping path would hand arbitrary system files to the loaders, which is the mesh fuzzers'
// job (with controlled bytes), not this one's. The primitive tessellation cap is lowered
// (SceneLimits::maxPrimitiveQuads) so that a legal 16-million-quad sphere does not make every run a slow
// unit; the cap's logic is the same.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "phong/error.h"
#include "phong/scene_io.h"

namespace {
std::string g_scenePath;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("phong-fuzz-scene-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "a.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "b.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                  "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::ofstream(dir / "c.stl") << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                  "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  g_scenePath = (dir / "scene.json").string();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (text.find_first_of("/\\") != std::string::npos) return 0;
  try {
    phong::SceneLimits limits;
    limits.maxPrimitiveQuads = 2'000;
    const phong::Scene scene = phong::parseScene(text, g_scenePath, limits);
    if (scene.materials.empty()) std::abort();  // index 0 is always the default material
    for (const phong::Object& o : scene.objects)
      for (const phong::MeshPart& p : o.parts)
        if (!p.mesh || p.material < 0 || p.material >= static_cast<int>(scene.materials.size())) std::abort();
  } catch (const phong::Error& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();  // one line, always
  }
  return 0;
}
