// The tiled renderer's light loops: the model's sum over the lights at up to kMaxPointBatches batches of
// points at once (lighting::evaluateTotals on simd::Float), instantiated for what a shading context lets be known when compiling
// (lighting::KnownFacts: point lights only, a power-of-two shininess; PointLightFacts: point lights only;
// the model is always known) so that the loop runs without branches, and chosen once per frame and
// context (totalFor).
//
// The instantiations are spread over translation units (light_loops_phong.cpp, light_loops_blinn.cpp,
// light_loops.cpp for Phong's, Blinn-Phong's and Lambert's general loops and Lambert's, and
// light_loops_models.cpp for every other model of phong/lighting_models.h): they are the costliest code to
// compile, and so the build spreads them over the cores. They are called through TotalFn, never inlined,
// so where they are compiled changes no instruction.
#pragma once

#include <array>
#include <span>
#include <utility>

#include "lighting/lighting.h"
#include "render/shading.h"
#include "render/tiled/simd_float.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

using SimdVec3 = lighting::Vec3<simd::Float>;

// The texels of a material's maps at the batch's points (texture/sampling.h, Texels), lane by lane.
struct SimdTexels {
  SimdVec3 ke, ka, kd, ks;
};

// The model's sums over the lights at `count` batches of points (count <= kMaxPointBatches): totals[i]
// at the points P[i] with unit normals N[i] and unit E[i], unclamped (lighting::evaluateTotals: the
// batches' chains overlap, light by light).
inline constexpr int kMaxPointBatches = 8;
using TotalFn = void (*)(const ShadeContext& ctx, int count, const SimdVec3* P, const SimdVec3* N, const SimdVec3* E,
                         SimdVec3* totals);

// The same with each term times its texel (lighting::Reflection::modulated), by the general loop. Its own
// function, not a branch in the specialised ones: beside it the compiler fused the untextured sum's
// products differently (other bits on FMA targets, measured on the bench scenes).
SimdVec3 texturedTotal(const ShadeContext& ctx, const SimdVec3& P, const SimdVec3& N, const SimdVec3& E,
                       const SimdTexels& texels);

// The light loop for ctx: the branch-free instantiation its model, lights and shininess allow, else the
// general one.
TotalFn totalFor(const ShadeContext& ctx);

// Every power of two up to 2^kMaxSquarings, for Phong and for Blinn-Phong (index K: Msh = 2^K): the
// models whose kPowerOfTwoLoops says so.
using KnownPowerTotals = std::array<TotalFn, lighting::kMaxSquarings + 1>;
const KnownPowerTotals& phongKnownPowerTotals();
const KnownPowerTotals& blinnKnownPowerTotals();

// Per model: the general loop (RuntimeFacts) and the point-light loop (PointLightFacts: point lights, any
// shininess), every model of the list (light_loops.cpp for the first three, light_loops_models.cpp for the
// others).
struct ModelTotals {
  TotalFn general = nullptr;
  TotalFn pointLights = nullptr;
};
ModelTotals modelTotals(LightingModel model);

template <class Facts>
void reflectedTotal(const ShadeContext& ctx, int count, const SimdVec3* P, const SimdVec3* N, const SimdVec3* E,
                    SimdVec3* totals) {
  lighting::evaluateTotals<simd::Float, Facts, kMaxPointBatches>(ctx.lights, ctx.material, ctx.Ga, count, P, N, E,
                                                                 totals);
}

template <class Model, int... K>
constexpr KnownPowerTotals knownPowerTotals(std::integer_sequence<int, K...>) {
  return {&reflectedTotal<lighting::KnownFacts<Model, K>>...};
}

template <class Model>
constexpr ModelTotals totalsOf() {
  return {&reflectedTotal<lighting::RuntimeFacts<Model>>, &reflectedTotal<lighting::PointLightFacts<Model>>};
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
