// The CLI's shared pieces: the options that override a scene's image and render keys (their values by
// phong/names.h's names), and the subcommand interface (one file per subcommand).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "phong/render.h"
#include "phong/scene.h"
#include "phong/scene_io.h"

namespace phong::cli {

// Command-line values that override the scene's `image` and `render` keys.
struct Overrides {
  std::optional<int> width, height;
  std::optional<Shading> shading;
  std::optional<LightingModel> lighting;
  std::optional<Interpolation> interpolation;
  std::optional<Viewer> viewer;
  std::optional<CullMode> cull;
  std::optional<NormalMode> normals;
  bool noNormalize = false;
  std::optional<int> samples;
  int maxImageSide = kDefaultMaxImageSide;  // the scene file's image.width/height and --width/--height
  RenderOptions options;

  SceneLimits limits() const { return SceneLimits{maxImageSide}; }
};

void addOverrideOptions(CLI::App& cmd, Overrides& o);

// --simd TARGET into `simd`: a target this build carries and this processor runs, else a usage error.
void addSimdOption(CLI::App& cmd, std::optional<SimdTarget>& simd);

// A command-line value wins over the scene's render key and over the objects' own overrides of it
// (setForEveryObject, phong/scene_edit.h).
// Throws phong::Error (Usage) for a --width or --height beyond the image-size limit.
void applyOverrides(const Overrides& o, Scene& scene);

// A subcommand: add() registers it and its options on the app; run() is called when it was chosen and
// returns the exit code (0 success, 1 bad input, 2 usage). phong::Error thrown by run() is printed by main.
class Command {
 public:
  virtual ~Command() = default;
  virtual CLI::App* add(CLI::App& app) = 0;
  virtual int run() = 0;
};

std::unique_ptr<Command> makeExplainCommand();
std::unique_ptr<Command> makeCompareCommand();
std::unique_ptr<Command> makeBatchCommand();

}  // namespace phong::cli
