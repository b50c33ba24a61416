// The tiled renderer's attribute planes: for a triangle's three snapped vertices, each component of its
// attribute set (shading_record.h) as a plane — its value at vertex 0 and its gradient per pixel, so that a
// pixel's component is value + d/dx·(x − x0) + d/dy·(y − y0) (divided by the plane of 1/w under
// perspective: Heckbert and Moreton 1991). Set up in double: a plane is evaluated hundreds of pixels from
// its vertex.
//
// Written once plainly (planesReference: one component at a time, for any attribute set) and once for
// AVX-512 (planes: all of a triangle's components in one register of 8 doubles, for the two sets the
// renderer has, whose components sit side by side in a ScreenVertex); tests/kernels/test_tiled_kernels.cpp
// holds that they agree. With them, the plane of window depth for the raster record
// (raster/tiled/tile_raster.h), in a spare lane. A set planes has no register layout for is set up by the
// reference.
#pragma once

#include "core/fast_path.h"

#include <cstddef>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "pipeline/viewport.h"
#include "raster/tiled/tile_raster.h"
#include "render/tiled/shading_record.h"

namespace phong::render {

inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

using raster::tiled::PlaneSetup;

// The reference: one plane at a time, into out[3k .. 3k + 2] for component k of the set, and the plane of
// window depth (not divided by w) into depth[0 .. 2], as raster::tiled::setDepthPlane does.
inline void planesReference(const AttributeSet& set, const ScreenVertex& s0, const ScreenVertex& s1,
                            const ScreenVertex& s2, float sign, bool perspective, float* out, float* depth) {
  const PlaneSetup p(s0, s1, s2);
  float* plane = out;
  for (int i = 0; i < set.count; ++i)
    for (int c = 0; c < componentCount(set.attributes[i]); ++c, plane += 3) {
      const Attribute a = set.attributes[i];
      p.plane(component(s0, a, c, sign, perspective), component(s1, a, c, sign, perspective),
              component(s2, a, c, sign, perspective), plane);
    }
  p.plane(s0.z, s1.z, s2.z, depth);
}

// The same planes, all attributes and the depth at once where AVX-512 is there: ~35 instructions instead
// of ~160 per visible triangle (the setup of a dense mesh's small triangles).
template <const AttributeSet& Set>
inline void planes(const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2, float sign, bool perspective,
                   float* out, float* depth) {
#if defined(__AVX512F__)
  if constexpr (Set == kPhongAttributes || Set == kColorAttributes) {
  // A vertex's attributes straight from memory: invW, pWorld and nWorld are 7 consecutive floats
  // (Gouraud: the colour's 3), lane 0 then replaced by 1 and everything multiplied by w (sign·w for the
  // normal: n·(sign·w) is the reference's (sign·n)·w exactly, as sign is ±1); the depth in lane 7, as it is.
  static_assert(offsetof(ScreenVertex, v) == offsetof(ScreenVertex, invW) + sizeof(float));
  static_assert(offsetof(pipeline::Varyings, pWorld) == 0);
  static_assert(offsetof(pipeline::Varyings, nWorld) == offsetof(pipeline::Varyings, pWorld) + 3 * sizeof(float));
  static_assert(kPhongAttributes.components() == 7 && kPhongAttributes.first(Attribute::Normal) == 4 &&
                kColorAttributes.components() == 4);  // the lanes below
  constexpr bool phong = Set == kPhongAttributes;
  const int n = Set.components();
  auto attributes = [&](const ScreenVertex& s) {
    const float w = perspective ? s.invW : 1.0f;
    __m256 a;
    __m256 scale = _mm256_set1_ps(w);
    if (phong) {
      a = _mm256_maskz_loadu_ps(0x7E, &s.invW);  // lanes 1–6: pWorld, nWorld
      scale = _mm256_mask_mov_ps(scale, 0x70, _mm256_set1_ps(sign * w));
    } else {
      a = _mm256_maskz_loadu_ps(0x0E, reinterpret_cast<const float*>(&s.v.color) - 1);  // lanes 1–3: colour
    }
    a = _mm256_mask_mov_ps(a, 0x01, _mm256_set1_ps(1.0f));
    a = _mm256_mask_mov_ps(a, 0x80, _mm256_set1_ps(s.z));
    return _mm256_mul_ps(a, _mm256_mask_mov_ps(scale, 0x80, _mm256_set1_ps(1.0f)));
  };
  const __m256 f0 = attributes(s0);
  const __m512d v0 = _mm512_cvtps_pd(f0), v1 = _mm512_cvtps_pd(attributes(s1)), v2 = _mm512_cvtps_pd(attributes(s2));
  const PlaneSetup p(s0, s1, s2);
  const __m512d d1 = _mm512_sub_pd(v1, v0), d2 = _mm512_sub_pd(v2, v0);
  const __m512d invDet = _mm512_set1_pd(p.invDet);
  const __m256 gx = _mm512_cvtpd_ps(_mm512_mul_pd(
      _mm512_sub_pd(_mm512_mul_pd(d1, _mm512_set1_pd(p.by)), _mm512_mul_pd(d2, _mm512_set1_pd(p.ay))), invDet));
  const __m256 gy = _mm512_cvtpd_ps(_mm512_mul_pd(
      _mm512_sub_pd(_mm512_mul_pd(d2, _mm512_set1_pd(p.ax)), _mm512_mul_pd(d1, _mm512_set1_pd(p.bx))), invDet));
  // Interleave {f0, gx, gy} per attribute: output j is attribute j/3's (value, d/dx, d/dy)[j % 3].
  const __m512 valueAndX = _mm512_insertf32x8(_mm512_castps256_ps512(f0), gx, 1);
  const __m512 yy = _mm512_castps256_ps512(gy);
  alignas(64) static constexpr int kLo[16] = {0, 8, 16, 1, 9, 17, 2, 10, 18, 3, 11, 19, 4, 12, 20, 5};
  alignas(64) static constexpr int kHi[16] = {13, 21, 6, 14, 22, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const __m512 lo = _mm512_permutex2var_ps(valueAndX, _mm512_load_si512(kLo), yy);
  const __m512 hi = _mm512_permutex2var_ps(valueAndX, _mm512_load_si512(kHi), yy);
  const int floats = 3 * n;
  _mm512_mask_storeu_ps(out, static_cast<__mmask16>(floats >= 16 ? 0xFFFF : (1u << floats) - 1), lo);
  if (floats > 16) _mm512_mask_storeu_ps(out + 16, static_cast<__mmask16>((1u << (floats - 16)) - 1), hi);
  auto lane7 = [](__m256 v) { return _mm_cvtss_f32(_mm_permute_ps(_mm256_extractf128_ps(v, 1), 0xFF)); };
  depth[0] = s0.z;
  depth[1] = lane7(gx);
  depth[2] = lane7(gy);
  return;
  }
#endif
  planesReference(Set, s0, s1, s2, sign, perspective, out, depth);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
