// phong: the command-line program. A thin client of the library: parse the command line, load, override,
// render, write. Exit codes: 0 success, 1 bad input (a scene, a mesh, an output path), 2 usage errors.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli.h"

#include "phong/aov.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/names.h"
#include "phong/render.h"
#include "phong/scene_io.h"
#include "phong/timing.h"

namespace {

using phong::cli::Overrides;
using phong::cli::addOverrideOptions;
using phong::cli::applyOverrides;

// One --aov NAME=FILE, checked before anything is rendered.
struct AovRequest {
  phong::Aov aov;
  std::string path;
};

std::vector<AovRequest> parseAovRequests(const std::vector<std::string>& specs) {
  std::vector<AovRequest> out;
  for (const std::string& spec : specs) {
    const std::size_t eq = spec.find('=');
    const std::string name = spec.substr(0, eq), path = eq == std::string::npos ? "" : spec.substr(eq + 1);
    const std::optional<phong::Aov> aov = phong::aovFromName(name);
    if (eq == std::string::npos || path.empty())
      throw phong::Error(phong::ErrorCode::Usage, "", "--aov", "'" + spec + "' is not NAME=FILE");
    if (!aov)
      throw phong::Error(phong::ErrorCode::Usage, "", "--aov",
                         "unknown AOV '" + name + "' (" + phong::aovNameList() + ")");
    if (const std::string problem = phong::aovFormProblem(*aov, path); !problem.empty())
      throw phong::Error(phong::ErrorCode::Usage, "", "--aov", "'" + path + "': " + problem);
    out.push_back({*aov, path});
  }
  return out;
}

// Renders `scene` to `output` (when not empty), or times `frames` frames and prints one JSON line; then
// the AOVs asked for.
int renderAndWrite(const phong::Scene& scene, const phong::RenderOptions& options, const std::string& output,
                   int frames, const std::vector<AovRequest>& aovs = {}) {
  // Every output path is checked before anything is rendered or written: one bad path writes nothing.
  if (!output.empty()) phong::checkOutputPath(output);
  for (const AovRequest& r : aovs) phong::checkOutputPath(r.path);
  for (const std::string& warning : scene.warnings) std::fprintf(stderr, "phong: warning: %s\n", warning.c_str());
  phong::Renderer renderer(scene, options);
  const phong::Image* image = nullptr;
  if (frames > 0) {
    std::vector<double> ms;
    ms.reserve(frames);
    for (int i = 0; i < frames; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      image = &renderer.render();
      const auto t1 = std::chrono::steady_clock::now();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    const phong::Timing t = phong::summarizeTimes(std::move(ms));
    std::printf("{\"frames\":%d,\"median_ms\":%.3f,\"min_ms\":%.3f,\"max_ms\":%.3f,\"triangles\":%zu,"
                "\"width\":%d,\"height\":%d,\"samples\":%d,\"simd\":\"%s\",\"rasterizer\":\"%s\"}\n",
                frames, t.median, t.min, t.max, renderer.triangleCount(), scene.image.width, scene.image.height,
                scene.render.samples, phong::simdTargetName(renderer.stats().simd),
                std::string(phong::nameOf(renderer.stats().rasterizer)).c_str());
  } else if (aovs.empty()) {
    image = &renderer.render();
  }
  // Everything is computed before the first file is written: the image and its AOVs from one frame.
  phong::AovBuffers buffers;
  std::vector<phong::Aov> wanted;
  for (const AovRequest& r : aovs) wanted.push_back(r.aov);
  if (!aovs.empty()) image = &phong::renderImageAndAovs(renderer, scene, wanted, buffers);
  if (!output.empty()) {
    phong::writePng(output, *image);
    if (frames == 0) std::printf("%s\n", output.c_str());
  }
  for (const AovRequest& r : aovs) {
    phong::writeAov(r.path, buffers, r.aov);
    std::printf("%s\n", r.path.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"phong " PHONG_VERSION
               " - an exact CPU renderer of the Phong reflection model and Phong shading.\n"
               "Renders a scene file (JSON, docs/scene-format.md) or a bare mesh (OBJ, PLY, STL, glTF, GLB)\n"
               "to a PNG with flat, Gouraud or Phong shading and a lighting model (--lighting: Phong,\n"
               "Blinn-Phong, Lambert, Oren-Nayar, Cook-Torrance, Minnaert or toon; docs/lighting.md).",
               "phong"};
  bool version = false;
  app.add_flag("--version", version, "Print the version and the SIMD target in use, and exit");
  std::optional<phong::SimdTarget> versionSimd;
  phong::cli::addSimdOption(app, versionSimd);
  app.require_subcommand(0, 1);
  app.footer(
      "Examples:\n"
      "  phong demo -o out/demo.png\n"
      "  phong render scene.json -o out.png\n"
      "  phong render bunny.obj -o bunny.png --shading gouraud --width 1024 --height 768\n"
      "  phong render scene.json -o out.png --lighting blinn-phong --viewer infinite\n"
      "  phong render scene.json --benchmark 20\n"
      "Exit codes: 0 success, 1 bad input (the message names the file and the place), 2 usage error.");

  std::string input, output;
  int frames = 0;
  Overrides overrides;

  CLI::App* render = app.add_subcommand("render", "Render a scene file or a mesh file to a PNG");
  render->add_option("input", input, "A scene (.json) or a mesh file (.obj .ply .stl .gltf .glb ...)")
      ->required();
  render->add_option("-o,--output", output, "The PNG to write (written atomically; required unless --benchmark)");
  render->add_option("--benchmark", frames, "Render N frames after loading and print timings as one JSON line")
      ->check(CLI::Range(1, 1000000));
  std::vector<std::string> aovSpecs;
  render->add_option("--aov", aovSpecs,
                     "NAME=FILE: also write one term or buffer (repeatable): ambient, diffuse, specular, emission,\n"
                     "normal, depth, object-id, triangle-id, coverage, albedo, uv; FILE .png (8-bit), .pfm (floats),\n"
                     ".u32 (raw ids/counts); docs/aov.md")
      ->take_all();
  addOverrideOptions(*render, overrides);
  render->footer(
      "A mesh file gets a camera framing its bounding box from +Z, a three-point light rig and the file's own\n"
      "materials (else a grey plastic). Options override the scene's image and render keys, and also the\n"
      "objects' own shading/lighting/normals keys.\n"
      "Examples:\n"
      "  phong render scene.json -o out.png\n"
      "  phong render scene.json -o flat.png --shading flat\n"
      "  phong render model.glb -o model.png --width 1920 --height 1080 --cull none\n"
      "  phong render scene.json --benchmark 50    # prints {\"frames\":50,\"median_ms\":...}\n"
      "  phong render scene.json -o out.png --aov specular=spec.png --aov depth=depth.pfm");

  CLI::App* demo = app.add_subcommand("demo", "Render the built-in demo scene (needs no file)");
  std::string demoOutput = "out/demo.png";
  demo->add_option("-o,--output", demoOutput, "The PNG to write")->capture_default_str();
  Overrides demoOverrides;
  addOverrideOptions(*demo, demoOverrides);
  demo->footer("Example:\n  phong demo -o out/demo.png --shading gouraud");

  // The other subcommands, one file each (cli.h).
  std::vector<std::unique_ptr<phong::cli::Command>> commands;
  commands.push_back(phong::cli::makeExplainCommand());
  commands.push_back(phong::cli::makeCompareCommand());
  commands.push_back(phong::cli::makeBatchCommand());
  std::vector<CLI::App*> commandApps;
  for (auto& command : commands) commandApps.push_back(command->add(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (version) {
      // The target a render would use: PHONG_SIMD's if set (an error if this processor lacks it), else the best.
      std::printf("phong %s\nsimd: %s (compiled: %s; this processor runs: %s)\n", PHONG_VERSION,
                  phong::simdTargetName(versionSimd ? *versionSimd : phong::defaultSimdTarget()), phong::simdTargetNameList().c_str(),
                  phong::simdTargetNameList(true, ", ").c_str());
      return 0;
    }
    if (app.get_subcommands().empty()) {
      std::fprintf(stderr, "A subcommand is required\nRun with --help for more information.\n");
      return 2;
    }
    if (*render) {
      const std::vector<AovRequest> aovs = parseAovRequests(aovSpecs);
      if (output.empty() && frames == 0 && aovs.empty()) {
        std::fprintf(stderr, "phong render: -o OUT.png is required (or --aov NAME=FILE, or --benchmark N)\n");
        return 2;
      }
      phong::Scene scene = phong::loadSceneOrMesh(input, overrides.limits());
      applyOverrides(overrides, scene);
      return renderAndWrite(scene, overrides.options, output, frames, aovs);
    }
    if (*demo) {
      phong::Scene scene = phong::demoScene();
      applyOverrides(demoOverrides, scene);
      return renderAndWrite(scene, demoOverrides.options, demoOutput, 0);
    }
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (*commandApps[i]) return commands[i]->run();
  } catch (const phong::Error& e) {
    std::fprintf(stderr, "phong: error: %s\n", e.what());
    return e.code() == phong::ErrorCode::Usage ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "phong: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
