// `phong compare`: one scene rendered once per value of one or two settings, as a captioned grid
// (docs/compare.md). The work is phong::compareScene (include/phong/compare.h); this file parses the
// command line and refuses what cannot mean anything before the scene is loaded.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "cli.h"

#include "phong/compare.h"
#include "phong/error.h"
#include "phong/image.h"
#include "phong/scene_edit.h"

namespace phong::cli {
namespace {

class CompareCommand : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand("compare", "Render a scene under several settings into one labelled grid");
    cmd->add_option("input", input_, "A scene (.json) or a mesh file (then only image.*, render.* and globalAmbient vary)")
        ->required();
    cmd->add_option("--vary", vary_,
                    "KEY=V1,V2,...: a row per value; given twice, rows x columns. KEY is a render key (shading,\n"
                    "lighting, ...), width/height, or a path such as materials.plastic.shininess or\n"
                    "lights[0].linearAttenuation; a value is JSON or a bare string")
        ->required()
        ->allow_extra_args(false);  // one KEY=... per --vary, so a later positional is not taken for one
    cmd->add_option("-o,--output", output_, "The grid PNG to write (written atomically)")->required();
    cmd->add_flag("--diff", diff_, "Add under each row the heat maps of |cell - first cell|");
    addOverrideOptions(*cmd, overrides_);
    cmd->footer(
        "Every cell is captioned with its settings. Command-line overrides apply to every cell; a key cannot be\n"
        "both varied and overridden. Errors name the file and the key; nothing is written unless every cell\n"
        "rendered.\n"
        "Examples:\n"
        "  phong compare scenes/demo.json --vary shading=flat,gouraud,phong -o shading.png\n"
        "  phong compare scenes/demo.json --vary shading=gouraud,phong --vary lighting=phong,blinn-phong -o g.png\n"
        "  phong compare scene.json --vary materials.plastic.shininess=4,16,64 --width 320 --height 240 -o s.png\n"
        "  phong compare scene.json --vary lights[0].linearAttenuation=0,0.1,0.5 --diff -o att.png");
    return cmd;
  }

  int run() override {
    std::vector<Variation> variations;
    for (const std::string& text : vary_) variations.push_back(parseVariation(text));
    if (variations.size() > 2)
      throw Error(ErrorCode::Usage, "", "",
                  "at most two --vary (rows, then columns), got " + std::to_string(variations.size()));
    refuseConflicts(variations);

    CompareOptions options;
    options.diff = diff_;
    options.render = overrides_.options;
    options.adjust = [this](Scene& scene) { applyOverrides(overrides_, scene); };
    const EditableScene source(input_, overrides_.limits());
    std::vector<std::string> warnings;
    const Image grid = compareScene(source, variations, options, &warnings);
    for (const std::string& warning : warnings) std::fprintf(stderr, "phong: warning: %s\n", warning.c_str());
    writePng(output_, grid);
    std::printf("%s\n", output_.c_str());
    return 0;
  }

 private:
  // An override applies after the edits, so it would make the variation invisible: say so instead.
  void refuseConflicts(const std::vector<Variation>& variations) const {
    const Overrides& o = overrides_;
    const std::pair<bool, const char*> overridden[] = {
        {o.width.has_value(), "image.width"},     {o.height.has_value(), "image.height"},
        {o.shading.has_value(), "render.shading"}, {o.lighting.has_value(), "render.lighting"},
        {o.interpolation.has_value(), "render.interpolation"}, {o.viewer.has_value(), "render.viewer"},
        {o.cull.has_value(), "render.cull"},       {o.normals.has_value(), "render.normals"},
        {o.noNormalize, "render.normalize"},       {o.samples.has_value(), "render.samples"}};
    for (const Variation& v : variations)
      for (const auto& [set, path] : overridden)
        if (set && sceneKeyPath(v.key) == path)
          throw Error(ErrorCode::Usage, "", "",
                      "--vary " + v.key + " and a command-line option both set " + path);
  }

  std::string input_, output_;
  std::vector<std::string> vary_;
  bool diff_ = false;
  Overrides overrides_;
};

}  // namespace

std::unique_ptr<Command> makeCompareCommand() { return std::make_unique<CompareCommand>(); }

}  // namespace phong::cli
