// phong/lighting_models.h — the lighting models: the one list, and what each model says about itself.
//
// A model is one header in src/lighting/models/ (its per-light terms as a template over the number type,
// its parameters and the quantities explain prints: src/lighting/model.h says what a model provides) and
// one line below: the enumerator, which is also the model's type in phong::lighting::models, and its
// name in the scene format. Everything else (the parser and writer, the rasterizers and their SIMD light
// loops, explain, the AOVs, the CLI, the viewer, the Python module, the web page, the tests' GL oracle
// dispatch) iterates this list. docs/architecture.md, "Adding a lighting model", shows the steps.
#pragma once

#include <span>
#include <string>
#include <string_view>

#define PHONG_LIGHTING_MODELS(X)       \
  X(Phong, "phong")                    \
  X(BlinnPhong, "blinn-phong")         \
  X(Lambert, "lambert")                \
  X(OrenNayar, "oren-nayar")           \
  X(CookTorrance, "cook-torrance")     \
  X(Minnaert, "minnaert")              \
  X(Toon, "toon")

namespace phong {

// Which reflection model (render.lighting, per object `lighting`).
enum class LightingModel {
#define PHONG_MODEL_ENUMERATOR(Type, name) Type,
  PHONG_LIGHTING_MODELS(PHONG_MODEL_ENUMERATOR)
#undef PHONG_MODEL_ENUMERATOR
};

inline constexpr int kLightingModelCount = 0
#define PHONG_MODEL_COUNT(Type, name) +1
    PHONG_LIGHTING_MODELS(PHONG_MODEL_COUNT)
#undef PHONG_MODEL_COUNT
    ;

// A material key a model reads (docs/scene-format.md, "Lighting models"): a number in [min, max] (an
// integer where `integer`), `defaultValue` where the material does not set it. Names are shared by every
// model: a material can be drawn with any of them.
struct LightingModelParameter {
  std::string_view name;
  float defaultValue = 0.0f;
  float min = 0.0f, max = 0.0f;
  bool integer = false;
  std::string_view meaning;
};

// A quantity of one light's evaluation that explain names and prints (e.g. D, F and G for Cook–Torrance).
struct LightingModelQuantity {
  std::string_view name;     // "D"
  std::string_view formula;  // "α²/(π·((N·H)²·(α²−1) + 1)²)"
};

struct LightingModelInfo {
  LightingModel model;
  std::string_view name;      // in the scene format: "cook-torrance"
  std::string_view title;     // "Cook–Torrance (GGX, Smith, Schlick)"
  std::string_view source;    // the papers, by name
  // The weights of Ld·Md and of Ls·Ms in one light's term (I_ld = att·spot·Ld·Md·diffuse,
  // I_ls = att·spot·Ls·Ms·specular), as formulas; specular "0" where the model has none.
  std::string_view diffuse;
  std::string_view specular;
  bool usesShininess = false;  // Msh enters the specular weight
  // The vector the model reports per light (explain's R/H): "R" (the reflection of L about N), "H"
  // (normalize(L + E)) or "" (none).
  std::string_view direction;
  std::span<const LightingModelParameter> parameters;
  std::span<const LightingModelQuantity> quantities;
};

// Every model, in the list's order, and one by its enumerator.
std::span<const LightingModelInfo> lightingModels();
const LightingModelInfo& lightingModelInfo(LightingModel model);
// Every parameter any model reads, each name once (the material keys the scene format accepts for models).
std::span<const LightingModelParameter> lightingModelParameters();
// The parameter of that name, or nullptr.
const LightingModelParameter* findLightingModelParameter(std::string_view name);
// What is wrong with `value` for the parameter ("must be in [0.001, 1], got 0"), or "" when it is valid.
std::string lightingModelParameterProblem(const LightingModelParameter& parameter, double value);

}  // namespace phong
