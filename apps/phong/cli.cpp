// The CLI's shared pieces (cli.h).
#include "cli.h"

#include "phong/error.h"
#include "phong/lighting_models.h"
#include "phong/names.h"
#include "phong/scene_edit.h"

namespace phong::cli {

namespace {

// "phong | blinn-phong | ...": every model of the list.
std::string lightingChoices() {
  std::string names;
  for (const LightingModelInfo& m : lightingModels()) {
    if (!names.empty()) names += " | ";
    names += m.name;
  }
  return names;
}

}  // namespace

void addOverrideOptions(CLI::App& cmd, Overrides& o) {
  cmd.add_option("--width", o.width, "Image width in pixels (overrides image.width)")
      ->check(CLI::Range(1, kMaxImageSideCeiling));
  cmd.add_option("--height", o.height, "Image height in pixels (overrides image.height)")
      ->check(CLI::Range(1, kMaxImageSideCeiling));
  cmd.add_option("--max-image-side", o.maxImageSide,
                 "The largest image width or height accepted, from the scene file or --width/--height\n"
                 "(default 16384: an image of 16384² pixels needs ~2 GiB with its depth buffer)")
      ->check(CLI::Range(1, kMaxImageSideCeiling))
      ->capture_default_str();
  cmd.add_option("--shading", o.shading, "flat | gouraud | phong: where the model is evaluated")
      ->transform(CLI::CheckedTransformer(nameMap<Shading>()));
  cmd.add_option("--lighting", o.lighting, lightingChoices() + ": the reflection model")
      ->transform(CLI::CheckedTransformer(nameMap<LightingModel>()));
  cmd.add_option("--interpolation", o.interpolation, "perspective | screen: how attributes are interpolated")
      ->transform(CLI::CheckedTransformer(nameMap<Interpolation>()));
  cmd.add_option("--viewer", o.viewer, "local | infinite: E toward the eye or along the view axis")
      ->transform(CLI::CheckedTransformer(nameMap<Viewer>()));
  cmd.add_option("--cull", o.cull, "back | front | none: which faces are culled")
      ->transform(CLI::CheckedTransformer(nameMap<CullMode>()));
  cmd.add_option("--normals", o.normals, "auto | file | average | area | angle: vertex normals")
      ->transform(CLI::CheckedTransformer(nameMap<NormalMode>()));
  cmd.add_flag("--no-normalize", o.noNormalize,
               "Phong shading: light with N_X as interpolated, not renormalised (shows the artefact)");
  cmd.add_option("--samples", o.samples,
                 "1 | 2 | 4 | 8 | 16: multisample anti-aliasing, samples per pixel (overrides render.samples)")
      ->check(CLI::IsMember({1, 2, 4, 8, 16}));
  cmd.add_option("--rasterizer", o.options.rasterizer,
                 "tiled (default: binned, SIMD, all cores) | scanline (the single-threaded reference)")
      ->transform(CLI::CheckedTransformer(nameMap<Rasterizer>()));
  cmd.add_option("--threads", o.options.threads, "Threads for the tiled rasterizer (default: one per core)")
      ->check(CLI::Range(1, 256));
  addSimdOption(cmd, o.options.simd);
}

void addSimdOption(CLI::App& cmd, std::optional<SimdTarget>& simd) {
  cmd.add_option_function<std::string>(
         "--simd", [&simd](const std::string& name) { simd = simdTargetFromName(name); },
         "The tiled rasterizer's SIMD target, " + simdTargetNameList() +
             " (default: $PHONG_SIMD, else the best this processor runs)")
      ->check(CLI::Validator(
          [](const std::string& name) -> std::string {
            const std::optional<SimdTarget> t = simdTargetFromName(name);
            if (!t) return "unknown SIMD target '" + name + "' (" + simdTargetNameList() + ")";
            try {
              checkedSimdTarget(*t, "--simd");
            } catch (const Error& e) {
              return e.message();
            }
            return "";
          },
          "TARGET", "simd"));
}

void applyOverrides(const Overrides& o, Scene& scene) {
  for (auto [name, side] : {std::pair{"--width", o.width}, std::pair{"--height", o.height}})
    if (side && *side > o.maxImageSide)
      throw Error(ErrorCode::Usage, "", name,
                  std::to_string(*side) + " pixels is beyond the image-size limit " +
                      std::to_string(o.maxImageSide) + " (raise it with --max-image-side)");
  if (o.width) scene.image.width = *o.width;
  if (o.height) scene.image.height = *o.height;
  if (o.interpolation) scene.render.interpolation = *o.interpolation;
  if (o.viewer) scene.render.viewer = *o.viewer;
  if (o.cull) scene.render.cull = *o.cull;
  if (o.shading) setForEveryObject(scene, *o.shading);
  if (o.lighting) setForEveryObject(scene, *o.lighting);
  if (o.normals) setForEveryObject(scene, *o.normals);
  if (o.noNormalize) scene.render.normalize = false;
  if (o.samples) scene.render.samples = *o.samples;
}

}  // namespace phong::cli
