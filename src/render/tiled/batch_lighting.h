// The model, clamped, at a batch of kLanes points: the tiled renderer's Gouraud vertex colours and flat
// triangle colours, computed kLanes at a time. The same evaluation as the reference's shadePoint
// (render/shading.h: one point at a time, lighting::evaluate<float>) on SIMD lanes
// (lighting::evaluate<simd::Float> through the context's light loop); tests/kernels/test_tiled_kernels.cpp
// holds that they agree within one step of 1/255.
#pragma once

#include "core/fast_path.h"

#include <glm/vec3.hpp>

#include "render/shading.h"
#include "render/tiled/lanes.h"
#include "render/tiled/light_loops.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// out[l] = the clamped model of ctx (its light loop `total`) at P[l] with the unit normal sign·N[l], for
// the kLanes lanes.
inline void shadeBatch(const ShadeContext& ctx, TotalFn total, const glm::vec3* P, const glm::vec3* N, float sign,
                       glm::vec3* out) {
  using simd::Float;
  using V3 = lighting::Vec3<Float>;
  auto lane = [](const glm::vec3* a, int k) { return Float::generate([&](int l) { return a[l][k]; }); };
  const V3 p(lane(P, 0), lane(P, 1), lane(P, 2));
  const Float s(sign);
  const V3 n(lane(N, 0) * s, lane(N, 1) * s, lane(N, 2) * s);
  const V3 E = ctx.viewer == Viewer::Local ? lighting::normalize(V3::from(ctx.eyeWorld) - p) : V3::from(ctx.backwardWorld);
  const V3 c = lighting::clampColor(total(ctx, p, n, E));
  for (int l = 0; l < Float::kLanes; ++l) out[l] = {c.x[l], c.y[l], c.z[l]};
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
