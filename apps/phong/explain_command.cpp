// phong explain SCENE --pixel X,Y [--json]: every quantity of one pixel's computation (phong/explain.h).
#include <cstdio>
#include <string>

#include "cli.h"
#include "phong/error.h"
#include "phong/explain.h"
#include "phong/scene_io.h"

namespace phong::cli {

namespace {

class ExplainCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand("explain", "Explain one pixel: every vector and term of its colour");
    cmd->add_option("input", input_, "A scene (.json) or a mesh file")->required();
    cmd->add_option("--pixel", pixel_, "X,Y: the pixel (row 0 = top)")->required()->delimiter(',')->expected(2);
    cmd->add_flag("--json", json_, "Print one JSON object (docs/explain.md) instead of text");
    addOverrideOptions(*cmd, overrides_);
    cmd->footer(
        "The pixel is computed again by the reference renderer (--rasterizer scanline), which the printed\n"
        "8-bit value equals exactly; the fast renderer's value there is printed beside it.\n"
        "Examples:\n"
        "  phong explain scene.json --pixel 320,240\n"
        "  phong explain scene.json --pixel 320,240 --shading gouraud --json");
    return cmd;
  }

  int run() override {
    Scene scene = loadSceneOrMesh(input_, overrides_.limits());
    applyOverrides(overrides_, scene);
    const PixelExplanation e = explainPixel(scene, pixel_[0], pixel_[1]);
    const std::string text = json_ ? explanationJson(e) : explanationText(e);
    std::fwrite(text.data(), 1, text.size(), stdout);
    if (!text.empty() && text.back() != '\n') std::fputc('\n', stdout);
    return 0;
  }

 private:
  std::string input_;
  std::vector<int> pixel_;
  bool json_ = false;
  Overrides overrides_;
};

}  // namespace

std::unique_ptr<Command> makeExplainCommand() { return std::make_unique<ExplainCommand>(); }

}  // namespace phong::cli
