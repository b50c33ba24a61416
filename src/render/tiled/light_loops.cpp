// The choice of light loop (light_loops.h), and the loops of the first three models but the power-of-two
// ones.
#include "render/tiled/light_loops.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

ModelTotals firstModelTotals(LightingModel model) {
  switch (model) {
    case LightingModel::Phong: return totalsOf<lighting::models::Phong>();
    case LightingModel::BlinnPhong: return totalsOf<lighting::models::BlinnPhong>();
    case LightingModel::Lambert: return totalsOf<lighting::models::Lambert>();
    default: return {};
  }
}

TotalFn totalFor(const ShadeContext& ctx) {
  const ModelTotals loops = modelTotals(ctx.model);
  if (lighting::allPointLights(ctx.lights)) {
    const int k = lighting::powerOfTwoExponent(ctx.material.Msh);
    if (ctx.model == LightingModel::Phong && k >= 0) return phongKnownPowerTotals()[static_cast<std::size_t>(k)];
    if (ctx.model == LightingModel::BlinnPhong && k >= 0) return blinnKnownPowerTotals()[static_cast<std::size_t>(k)];
    return loops.pointLights;
  }
  return loops.general;
}

SimdVec3 texturedTotal(const ShadeContext& ctx, const SimdVec3& P, const SimdVec3& N, const SimdVec3& E,
                       const SimdTexels& k) {
  return lighting::evaluate<simd::Float>(ctx.model, ctx.lights, ctx.material, ctx.Ga, P, N, E).modulated(k.ke, k.ka, k.kd, k.ks);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
