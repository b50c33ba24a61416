// The choice of light loop (light_loops.h), and the loops of Lambert and of the general case.
#include "render/tiled/light_loops.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

TotalFn totalFor(const ShadeContext& ctx) {
  const int k = lighting::powerOfTwoExponent(ctx.material.Msh);
  if (lighting::allPointLights(ctx.lights)) {
    if (ctx.model == LightingModel::Lambert) return &reflectedTotal<lighting::KnownFacts<LightingModel::Lambert, 0>>;
    if (ctx.model == LightingModel::Phong && k >= 0) return phongKnownPowerTotals()[static_cast<std::size_t>(k)];
    if (ctx.model == LightingModel::BlinnPhong && k >= 0) return blinnKnownPowerTotals()[static_cast<std::size_t>(k)];
  }
  return &reflectedTotal<lighting::RuntimeFacts>;
}

SimdVec3 texturedTotal(const ShadeContext& ctx, const SimdVec3& P, const SimdVec3& N, const SimdVec3& E,
                       const SimdTexels& k) {
  return lighting::evaluate<simd::Float>(ctx.model, ctx.lights, ctx.material, ctx.Ga, P, N, E).modulated(k.ke, k.ka, k.kd, k.ks);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
