// The tiled renderer's attribute planes: for a triangle's three snapped vertices, each component of its
// attribute set (shading_record.h) as a plane — its value at vertex 0 and its gradient per pixel, so that a
// pixel's component is value + d/dx·(x − x0) + d/dy·(y − y0) (divided by the plane of 1/w under
// perspective: Heckbert and Moreton 1991). Set up in double: a plane is evaluated hundreds of pixels from
// its vertex.
//
// Written once plainly (planesReference: one component at a time, for any attribute set) and once each for
// AVX-512 (planes: all of a triangle's components in one register of 8 doubles) and AVX2 (two registers of
// 4 doubles), for the renderer's four sets, whose components but the texture coordinates sit side by side
// in a ScreenVertex (the coordinates take the reference's plane); tests/kernels/test_tiled_kernels.cpp holds
// that they agree (AVX2 bit for bit, AVX-512 within 2e-7). With them, the plane of window depth for the
// raster record (raster/tiled/tile_raster.h), in a spare lane. A set planes has no register layout for is
// set up by the reference.
#pragma once

#include "core/fast_path.h"

#include <cstddef>

#if defined(__AVX2__)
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

// The planes of a textured set's (u, v), its last two components, into out[0 .. 5]: the reference's own,
// beside the register paths below (the coordinates do not fit their registers).
inline void texCoordPlanes(const PlaneSetup& p, const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2,
                           bool perspective, float* out) {
  for (int c = 0; c < 2; ++c)
    p.plane(component(s0, Attribute::TexCoord, c, 1.0f, perspective),
            component(s1, Attribute::TexCoord, c, 1.0f, perspective),
            component(s2, Attribute::TexCoord, c, 1.0f, perspective), &out[3 * c]);
}

// The sets the register paths below take, and their shape there: 1/w in lane 0, then `n` − 1 consecutive
// floats of the ScreenVertex after it — pWorld and nWorld (Phong), or the colour and with maps the
// secondary colour — and the texture coordinates, which do not fit, beside them (texCoordPlanes).
template <const AttributeSet& Set>
struct RegisterSet {
  static constexpr bool kTaken = Set == kPhongAttributes || Set == kColorAttributes || Set == kPhongTexturedAttributes ||
                                 Set == kColorTexturedAttributes;
  static constexpr bool phong = Set.first(Attribute::Normal) >= 0;
  static constexpr bool textured = Set.first(Attribute::TexCoord) >= 0;
  static constexpr int n = textured ? Set.components() - 2 : Set.components();  // in the register
};
static_assert(offsetof(ScreenVertex, v) == offsetof(ScreenVertex, invW) + sizeof(float));
static_assert(offsetof(pipeline::Varyings, pWorld) == 0);
static_assert(offsetof(pipeline::Varyings, nWorld) == offsetof(pipeline::Varyings, pWorld) + 3 * sizeof(float));
static_assert(offsetof(pipeline::Varyings, color) == offsetof(pipeline::Varyings, nWorld) + 3 * sizeof(float));
static_assert(offsetof(pipeline::Varyings, secondary) == offsetof(pipeline::Varyings, color) + 3 * sizeof(float));
static_assert(kPhongAttributes.components() == 7 && kPhongAttributes.first(Attribute::Normal) == 4 &&
              kColorAttributes.components() == 4);
static_assert(kPhongTexturedAttributes.first(Attribute::TexCoord) == 7 &&
              kColorTexturedAttributes.first(Attribute::Secondary) == 4 &&
              kColorTexturedAttributes.first(Attribute::TexCoord) == 7);

// The same planes, all attributes and the depth at once where AVX-512 or AVX2 is there: ~35 instructions
// instead of ~160 per visible triangle (the setup of a dense mesh's small triangles).
template <const AttributeSet& Set>
inline void planes(const ScreenVertex& s0, const ScreenVertex& s1, const ScreenVertex& s2, float sign, bool perspective,
                   float* out, float* depth) {
#if defined(__AVX512F__)
  if constexpr (RegisterSet<Set>::kTaken) {
  // A vertex's attributes straight from memory: 1/w, then consecutive floats — pWorld and nWorld (Phong),
  // the colour (Gouraud and flat) and with maps the secondary colour after it — lane 0 then replaced by 1
  // and everything multiplied by w (sign·w for the normal: n·(sign·w) is the reference's (sign·n)·w
  // exactly, as sign is ±1); the depth in lane 7, as it is. The texture coordinates (textured sets: the
  // last two components, which do not fit) by the reference's own plane.
  constexpr bool phong = RegisterSet<Set>::phong, textured = RegisterSet<Set>::textured;
  constexpr int n = RegisterSet<Set>::n;
  constexpr __mmask8 kLoaded = static_cast<__mmask8>(((1u << n) - 1) & ~1u);  // lanes 1 .. n − 1
  auto attributes = [&](const ScreenVertex& s) {
    const float w = perspective ? s.invW : 1.0f;
    __m256 a;
    __m256 scale = _mm256_set1_ps(w);
    if (phong) {
      a = _mm256_maskz_loadu_ps(kLoaded, &s.invW);
      scale = _mm256_mask_mov_ps(scale, 0x70, _mm256_set1_ps(sign * w));
    } else {
      a = _mm256_maskz_loadu_ps(kLoaded, reinterpret_cast<const float*>(&s.v.color) - 1);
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
  constexpr int floats = 3 * n;
  _mm512_mask_storeu_ps(out, static_cast<__mmask16>(floats >= 16 ? 0xFFFF : (1u << floats) - 1), lo);
  if (floats > 16) _mm512_mask_storeu_ps(out + 16, static_cast<__mmask16>((1u << (floats - 16)) - 1), hi);
  if constexpr (textured) texCoordPlanes(p, s0, s1, s2, perspective, &out[3 * n]);
  auto lane7 = [](__m256 v) { return _mm_cvtss_f32(_mm_permute_ps(_mm256_extractf128_ps(v, 1), 0xFF)); };
  depth[0] = s0.z;
  depth[1] = lane7(gx);
  depth[2] = lane7(gy);
  return;
  }
#elif defined(__AVX2__) && defined(__FMA__)
  if constexpr (RegisterSet<Set>::kTaken) {
  // AVX2: the components of a vertex and its depth in one register of 8 floats (Phong: 1/w, pWorld·w,
  // nWorld·(sign·w), z; Gouraud: 1/w, colour·w, z; with maps: 1/w, colour·w, secondary·w, z), as the AVX-512
  // path builds them, their differences and gradients in two registers of 4 doubles; the texture
  // coordinates by the reference's plane. Unlike the AVX-512 path these are the reference's bits, not
  // within an ulp of them: the products are fused as GCC contracts the reference's `d1·by − d2·ay` (the
  // first product fused, the second rounded; Tiled.AttributePlanesMatchTheReference holds it bit for bit
  // here), since the avx2 target's images must not move.
  constexpr bool phong = RegisterSet<Set>::phong, textured = RegisterSet<Set>::textured;
  constexpr int n = RegisterSet<Set>::n;
  constexpr int kDepthLane = n == 7 ? 7 : 4;
  auto attributes = [&](const ScreenVertex& s) __attribute__((always_inline)) {
    const float w = perspective ? s.invW : 1.0f;
    __m256 a, scale;
    if constexpr (phong) {
      a = _mm256_blend_ps(_mm256_loadu_ps(&s.invW), _mm256_setr_ps(1.0f, 0, 0, 0, 0, 0, 0, s.z), 0x81);
      scale = _mm256_setr_ps(w, w, w, w, sign * w, sign * w, sign * w, 1.0f);
    } else if constexpr (n == 7) {  // 1, colour, secondary
      a = _mm256_blend_ps(_mm256_loadu_ps(&s.v.color[0] - 1), _mm256_setr_ps(1.0f, 0, 0, 0, 0, 0, 0, s.z), 0x81);
      scale = _mm256_setr_ps(w, w, w, w, w, w, w, 1.0f);
    } else {
      const __m128 c = _mm_blend_ps(_mm_loadu_ps(&s.v.color[0] - 1), _mm_set_ss(1.0f), 0x1);  // 1, colour
      a = _mm256_set_m128(_mm_set_ss(s.z), c);
      scale = _mm256_setr_ps(w, w, w, w, 1.0f, 1.0f, 1.0f, 1.0f);
    }
    return _mm256_mul_ps(a, scale);
  };
  const __m256 f0 = attributes(s0), f1 = attributes(s1), f2 = attributes(s2);
  const PlaneSetup p(s0, s1, s2);
  const __m256d invDet = _mm256_set1_pd(p.invDet);  // the reference's own, whatever the compiler contracted there
  const __m256d ax = _mm256_set1_pd(p.ax), ay = _mm256_set1_pd(p.ay), bx = _mm256_set1_pd(p.bx),
                by = _mm256_set1_pd(p.by);
  alignas(32) float value[8], gx[8], gy[8];
  _mm256_store_ps(value, f0);
  auto gradients = [&](__m128 v0, __m128 v1, __m128 v2, float* x, float* y) __attribute__((always_inline)) {
    const __m256d d0 = _mm256_cvtps_pd(v0);
    const __m256d d1 = _mm256_sub_pd(_mm256_cvtps_pd(v1), d0), d2 = _mm256_sub_pd(_mm256_cvtps_pd(v2), d0);
    _mm_store_ps(x, _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_fmsub_pd(d1, by, _mm256_mul_pd(d2, ay)), invDet)));
    _mm_store_ps(y, _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_fmsub_pd(d2, ax, _mm256_mul_pd(d1, bx)), invDet)));
  };
  gradients(_mm256_castps256_ps128(f0), _mm256_castps256_ps128(f1), _mm256_castps256_ps128(f2), gx, gy);
  gradients(_mm256_extractf128_ps(f0, 1), _mm256_extractf128_ps(f1, 1), _mm256_extractf128_ps(f2, 1), gx + 4, gy + 4);
  for (int k = 0; k < n; ++k) {
    out[3 * k] = value[k];
    out[3 * k + 1] = gx[k];
    out[3 * k + 2] = gy[k];
  }
  if constexpr (textured) texCoordPlanes(p, s0, s1, s2, perspective, &out[3 * n]);
  depth[0] = s0.z;
  depth[1] = gx[kDepthLane];
  depth[2] = gy[kDepthLane];
  return;
  }
#endif
  planesReference(Set, s0, s1, s2, sign, perspective, out, depth);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
