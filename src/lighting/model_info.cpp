// What each lighting model says about itself (phong/lighting_models.h), from its header's constants.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "lighting/models.h"
#include "phong/lighting_models.h"

namespace phong {
namespace {

template <class M>
constexpr LightingModelInfo infoOf(LightingModel model, std::string_view name) {
  return {model,       name,         M::kTitle,          M::kSource,     M::kDiffuse,
          M::kSpecular, M::kUsesShininess, M::kDirection, M::kParameters, M::kQuantities};
}

constexpr LightingModelInfo kModels[] = {
#define PHONG_MODEL_INFO(Type, name) infoOf<lighting::models::Type>(LightingModel::Type, name),
    PHONG_LIGHTING_MODELS(PHONG_MODEL_INFO)
#undef PHONG_MODEL_INFO
};

std::vector<LightingModelParameter> everyParameter() {
  std::vector<LightingModelParameter> all;
  for (const LightingModelInfo& m : kModels)
    for (const LightingModelParameter& p : m.parameters)
      if (std::none_of(all.begin(), all.end(), [&](const LightingModelParameter& q) { return q.name == p.name; }))
        all.push_back(p);
  return all;
}

}  // namespace

std::span<const LightingModelInfo> lightingModels() { return kModels; }

const LightingModelInfo& lightingModelInfo(LightingModel model) {
  for (const LightingModelInfo& m : kModels)
    if (m.model == model) return m;
  return kModels[0];
}

std::span<const LightingModelParameter> lightingModelParameters() {
  static const std::vector<LightingModelParameter> all = everyParameter();
  return all;
}

const LightingModelParameter* findLightingModelParameter(std::string_view name) {
  for (const LightingModelParameter& p : lightingModelParameters())
    if (p.name == name) return &p;
  return nullptr;
}

std::string lightingModelParameterProblem(const LightingModelParameter& p, double value) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.7g", v);
    return std::string(b);
  };
  if (!(value >= p.min && value <= p.max))
    return "must be " + std::string(p.integer ? "an integer " : "") + "in [" + num(p.min) + ", " + num(p.max) +
           "], got " + num(value);
  if (p.integer && value != std::floor(value)) return "must be an integer, got " + num(value);
  return "";
}

}  // namespace phong
