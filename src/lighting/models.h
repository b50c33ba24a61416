// lighting/models.h — every lighting model's header (lighting/models/*.h; the build generates the list of
// includes, so a new file needs no line here), checked against the list in phong/lighting_models.h.
#pragma once

#include "lighting/model.h"
#include "lighting/models_all.h"  // generated: #include "lighting/models/<each>.h"

namespace phong::lighting {

// Each entry of PHONG_LIGHTING_MODELS must name a type in lighting::models with the interface of
// lighting/model.h.
template <class M>
concept LightingModelType = requires {
  { M::kTitle } -> std::convertible_to<std::string_view>;
  { M::kSource } -> std::convertible_to<std::string_view>;
  { M::kDiffuse } -> std::convertible_to<std::string_view>;
  { M::kSpecular } -> std::convertible_to<std::string_view>;
  { M::kDirection } -> std::convertible_to<std::string_view>;
  { M::kUsesShininess } -> std::convertible_to<bool>;
  { M::kPowerOfTwoLoops } -> std::convertible_to<bool>;
  M::kParameters.size();
  M::kQuantities.size();
  { M::prepare(std::span<const float>()) } -> std::same_as<ModelConstants>;
};

// The model's type for its enumerator: ModelOf<LightingModel::CookTorrance> is models::CookTorrance.
template <LightingModel M>
struct ModelOfEnum;
#define PHONG_MODEL_OF(Type, name)           \
  template <>                                \
  struct ModelOfEnum<LightingModel::Type> {  \
    using type = models::Type;               \
  };
PHONG_LIGHTING_MODELS(PHONG_MODEL_OF)
#undef PHONG_MODEL_OF
template <LightingModel M>
using ModelOf = typename ModelOfEnum<M>::type;

// Whether the model has a specular term: one whose specular formula is "0" (Lambert, Oren–Nayar,
// Minnaert) has none, and the light loop does not sum Ls·0 for it (four operations of a light's ~26 in
// Lambert's loop).
template <class M>
inline constexpr bool kHasSpecular = M::kSpecular != std::string_view("0");

#define PHONG_MODEL_CHECK(Type, name)                                                             \
  static_assert(LightingModelType<models::Type>, "lighting/models/: " #Type " lacks part of the " \
                                                 "interface of lighting/model.h");                \
  static_assert(models::Type::kQuantities.size() <= kMaxQuantities);                             \
  static_assert(!models::Type::kPowerOfTwoLoops || models::Type::kUsesShininess);
PHONG_LIGHTING_MODELS(PHONG_MODEL_CHECK)
#undef PHONG_MODEL_CHECK

}  // namespace phong::lighting
