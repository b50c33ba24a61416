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

// The points shadeBatches takes at most: kMaxPointBatches batches of kLanes.
inline constexpr int kMaxBatchedPoints = kMaxPointBatches * kLanes;

// out[i] = the clamped model of ctx (its light loop `total`) at P[i] with the unit normal sign·N[i], for
// the batches·kLanes points (batches <= kMaxPointBatches: the light loop takes them together).
inline void shadeBatches(const ShadeContext& ctx, TotalFn total, int batches, const glm::vec3* P, const glm::vec3* N,
                         float sign, glm::vec3* out) {
  using simd::Float;
  using V3 = lighting::Vec3<Float>;
  auto lane = [](const glm::vec3* a, int k) { return Float::generate([&](int l) { return a[l][k]; }); };
  V3 p[kMaxPointBatches], n[kMaxPointBatches], E[kMaxPointBatches], sums[kMaxPointBatches];
  const Float s(sign);
  for (int b = 0; b < batches; ++b) {
    const glm::vec3* Pb = P + b * kLanes;
    const glm::vec3* Nb = N + b * kLanes;
    p[b] = V3(lane(Pb, 0), lane(Pb, 1), lane(Pb, 2));
    n[b] = V3(lane(Nb, 0) * s, lane(Nb, 1) * s, lane(Nb, 2) * s);
    E[b] = ctx.viewer == Viewer::Local ? lighting::normalize(V3::from(ctx.eyeWorld) - p[b]) : V3::from(ctx.backwardWorld);
  }
  total(ctx, batches, p, n, E, sums);
  for (int b = 0; b < batches; ++b) {
    const V3 c = lighting::clampColor(sums[b]);
    for (int l = 0; l < Float::kLanes; ++l) out[b * kLanes + l] = {c.x[l], c.y[l], c.z[l]};
  }
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
