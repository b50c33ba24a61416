// The light loops of every model of phong/lighting_models.h (light_loops.h, ModelTotals): the first three's
// from light_loops.cpp, each other model's instantiated here, from the list.
#include "render/tiled/light_loops.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

ModelTotals firstModelTotals(LightingModel model);

ModelTotals modelTotals(LightingModel model) {
  switch (model) {
#define PHONG_MODEL_TOTALS(Type, name)                                      \
  case LightingModel::Type:                                                 \
    if constexpr (LightingModel::Type > LightingModel::Lambert)             \
      return totalsOf<lighting::models::Type>();                            \
    else                                                                    \
      return firstModelTotals(model);
      PHONG_LIGHTING_MODELS(PHONG_MODEL_TOTALS)
#undef PHONG_MODEL_TOTALS
  }
  return firstModelTotals(LightingModel::Phong);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
