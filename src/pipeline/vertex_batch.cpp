// The vertex stage, 16 (AVX-512) or 8 (AVX2) vertices at a time, else one by one (see vertex_batch.h).
#include "pipeline/vertex_batch.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "pipeline/clip.h"
#include "pipeline/deinterleave.h"

namespace phong::pipeline {
inline namespace PHONG_SIMD_NAMESPACE {

namespace {

// The reference, one vertex.
inline void referenceVertex(const VertexTransform& t, const glm::vec3& p, const glm::vec3& n, int width, int height,
                            float guardBand, ClipVertex& out, ScreenPosition& screen, std::uint8_t& inside) {
  out = transformVertex(t, p, n);
  inside = insideClipVolume(out.pClip, guardBand) ? 1 : 0;
  screen = inside ? project(out.pClip, width, height) : kNotProjected;
}

#if defined(__AVX512F__) && defined(__AVX512DQ__)

struct Lanes3 {
  __m512 x, y, z;
};

inline Lanes3 load16(const glm::vec3* v) {
  const float* f = &v[0].x;
  const __m512 a = _mm512_loadu_ps(f), b = _mm512_loadu_ps(f + 16), c = _mm512_loadu_ps(f + 32);
  return {deinterleave3(a, b, c, 0), deinterleave3(a, b, c, 1), deinterleave3(a, b, c, 2)};
}

inline __m512 all(float s) { return _mm512_set1_ps(s); }

// project()'s double-precision part for 8 lanes: raster x (or y) snapped to 1/256 pixel.
// ndc → ((ndc + 1)·½)·size for x, ((1 − ndc)·½)·size for y; bounded to ±2^21 (NaN to −2^21);
// floor(v·256 + ½) (v·256 is exact, so the fused form rounds as the reference's).
template <bool FlipY>
inline __m256i snap8(__m256 ndc, double size) {
  const __m512d d = _mm512_cvtps_pd(ndc);
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d shifted = FlipY ? _mm512_sub_pd(one, d) : _mm512_add_pd(d, one);
  const __m512d v = _mm512_mul_pd(_mm512_mul_pd(shifted, _mm512_set1_pd(0.5)), _mm512_set1_pd(size));
  const __m512d limit = _mm512_set1_pd(double(1 << 21)), lowLimit = _mm512_set1_pd(-double(1 << 21));
  __m512d r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, limit, _CMP_LE_OQ), limit, v);  // v <= L ? v : L
  r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, lowLimit, _CMP_GE_OQ), lowLimit, r);   // v >= −L ? r : −L
  const __m512d scaled = _mm512_fmadd_pd(r, _mm512_set1_pd(double(kSubpixelScale)), _mm512_set1_pd(0.5));
  return _mm512_cvttpd_epi32(_mm512_roundscale_pd(scaled, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}

inline __m512i snap16(__m512 ndc, double size, bool flipY) {
  const __m256 lo = _mm512_castps512_ps256(ndc), hi = _mm512_extractf32x8_ps(ndc, 1);
  const __m256i a = flipY ? snap8<true>(lo, size) : snap8<false>(lo, size);
  const __m256i b = flipY ? snap8<true>(hi, size) : snap8<false>(hi, size);
  return _mm512_inserti64x4(_mm512_castsi256_si512(a), b, 1);
}

// 16 vertices starting at i.
void batch16(const VertexTransform& t, const glm::vec3* positions, const glm::vec3* normals, int width, int height,
             float guardBand, ClipVertex* out, ScreenPosition* screen, std::uint8_t* inside) {
  const glm::mat4 &M = t.worldFromObject, &C = t.clipFromWorld;
  const glm::mat3& N = t.nWorldFromObject;
  const Lanes3 p = load16(positions), n = load16(normals);

  __m512 w[4], clip[4], nw[3];
  for (int r = 0; r < 4; ++r)
    w[r] = _mm512_fmadd_ps(all(M[2][r]), p.z, _mm512_fmadd_ps(all(M[1][r]), p.y, _mm512_fmadd_ps(all(M[0][r]), p.x, all(M[3][r]))));
  for (int r = 0; r < 4; ++r)
    clip[r] = _mm512_fmadd_ps(all(C[3][r]), w[3],
                              _mm512_fmadd_ps(all(C[2][r]), w[2], _mm512_fmadd_ps(all(C[1][r]), w[1], _mm512_mul_ps(all(C[0][r]), w[0]))));
  for (int r = 0; r < 3; ++r)
    nw[r] = _mm512_fmadd_ps(all(N[2][r]), n.z, _mm512_fmadd_ps(all(N[1][r]), n.y, _mm512_mul_ps(all(N[0][r]), n.x)));
  const __m512 len = _mm512_sqrt_ps(_mm512_fmadd_ps(nw[2], nw[2], _mm512_fmadd_ps(nw[1], nw[1], _mm512_mul_ps(nw[0], nw[0]))));
  const __m512 d = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(len, _mm512_setzero_ps(), _CMP_GT_OQ), all(1.0f), len);
  for (int r = 0; r < 3; ++r) nw[r] = _mm512_div_ps(nw[r], d);

  // insideClipVolume: finite, then the six plane distances >= 0.
  const __m512 x = clip[0], y = clip[1], z = clip[2], cw = clip[3], g = all(guardBand), zero = _mm512_setzero_ps();
  constexpr int kNonFinite = 0x01 | 0x08 | 0x10 | 0x80;  // QNaN, +inf, −inf, SNaN
  __mmask16 in = static_cast<__mmask16>(~(_mm512_fpclass_ps_mask(x, kNonFinite) | _mm512_fpclass_ps_mask(y, kNonFinite) |
                                          _mm512_fpclass_ps_mask(z, kNonFinite) | _mm512_fpclass_ps_mask(cw, kNonFinite)));
  auto nonNegative = [&](__m512 v) { return _mm512_cmp_ps_mask(v, zero, _CMP_GE_OQ); };
  in &= nonNegative(_mm512_add_ps(z, cw)) & nonNegative(_mm512_sub_ps(cw, z)) &
        nonNegative(_mm512_fmadd_ps(g, cw, x)) & nonNegative(_mm512_fmsub_ps(g, cw, x)) &
        nonNegative(_mm512_fmadd_ps(g, cw, y)) & nonNegative(_mm512_fmsub_ps(g, cw, y));

  // project: 1/w, NDC, the snapped raster position and the window depth.
  const __m512 invW = _mm512_div_ps(all(1.0f), cw);
  const __m512 xNdc = _mm512_mul_ps(x, invW), yNdc = _mm512_mul_ps(y, invW), zNdc = _mm512_mul_ps(z, invW);
  const __m512i X = snap16(xNdc, width, false), Y = snap16(yNdc, height, true);
  const __m512 depth = _mm512_fmadd_ps(zNdc, all(0.5f), all(0.5f));

  alignas(64) float f[14][16];
  alignas(64) std::int32_t xy[2][16];
  for (int r = 0; r < 4; ++r) _mm512_store_ps(f[r], clip[r]);
  for (int r = 0; r < 3; ++r) _mm512_store_ps(f[4 + r], w[r]);
  for (int r = 0; r < 3; ++r) _mm512_store_ps(f[7 + r], nw[r]);
  _mm512_store_ps(f[10], depth);
  _mm512_store_ps(f[11], invW);
  _mm512_store_si512(xy[0], X);
  _mm512_store_si512(xy[1], Y);
  for (int l = 0; l < 16; ++l) {
    ClipVertex& o = out[l];
    o.pClip = glm::vec4(f[0][l], f[1][l], f[2][l], f[3][l]);
    o.v.pWorld = glm::vec3(f[4][l], f[5][l], f[6][l]);
    o.v.nWorld = glm::vec3(f[7][l], f[8][l], f[9][l]);
    o.v.color = o.v.secondary = glm::vec3(0.0f);
    o.v.uv = glm::vec2(0.0f);
    const bool laneInside = (in >> l) & 1;
    inside[l] = laneInside ? 1 : 0;
    screen[l] = laneInside ? ScreenPosition{xy[0][l], xy[1][l], f[10][l], f[11][l]} : kNotProjected;
  }
}

#elif defined(__AVX2__) && defined(__FMA__)

// AVX2: batch16's operations on 8 lanes, in the same order (so the same bits as the reference); its mask
// registers as compare results and blends.
struct Lanes3 {
  __m256 x, y, z;
};

// 8 consecutive vec3 (24 floats in a, b, c): lane l of component k is element 3l + k. Two blends gather
// each component's lanes in a fixed order (element 3l + k lies in register (3l + k) / 8, at lane
// (3l + k) % 8, a lane that no other component takes from that register), one permutation sorts them.
inline Lanes3 load8(const glm::vec3* v) {
  const float* f = &v[0].x;
  const __m256 a = _mm256_loadu_ps(f), b = _mm256_loadu_ps(f + 8), c = _mm256_loadu_ps(f + 16);
  const __m256 x = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x92), c, 0x24);  // x0 x3 x6 x1 x4 x7 x2 x5
  const __m256 y = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x24), c, 0x49);  // y5 y0 y3 y6 y1 y4 y7 y2
  const __m256 z = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x49), c, 0x92);  // z2 z5 z0 z3 z6 z1 z4 z7
  return {_mm256_permutevar8x32_ps(x, _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5)),
          _mm256_permutevar8x32_ps(y, _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6)),
          _mm256_permutevar8x32_ps(z, _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7))};
}

inline __m256 all(float s) { return _mm256_set1_ps(s); }

// batch16's snap8 on 4 lanes of doubles.
template <bool FlipY>
inline __m128i snap4(__m128 ndc, double size) {
  const __m256d d = _mm256_cvtps_pd(ndc);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d shifted = FlipY ? _mm256_sub_pd(one, d) : _mm256_add_pd(d, one);
  const __m256d v = _mm256_mul_pd(_mm256_mul_pd(shifted, _mm256_set1_pd(0.5)), _mm256_set1_pd(size));
  const __m256d limit = _mm256_set1_pd(double(1 << 21)), lowLimit = _mm256_set1_pd(-double(1 << 21));
  __m256d r = _mm256_blendv_pd(limit, v, _mm256_cmp_pd(v, limit, _CMP_LE_OQ));         // v <= L ? v : L
  r = _mm256_blendv_pd(lowLimit, r, _mm256_cmp_pd(v, lowLimit, _CMP_GE_OQ));           // v >= −L ? r : −L
  const __m256d scaled = _mm256_fmadd_pd(r, _mm256_set1_pd(double(kSubpixelScale)), _mm256_set1_pd(0.5));
  return _mm256_cvttpd_epi32(_mm256_round_pd(scaled, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}

inline __m256i snap8(__m256 ndc, double size, bool flipY) {
  const __m128 lo = _mm256_castps256_ps128(ndc), hi = _mm256_extractf128_ps(ndc, 1);
  const __m128i a = flipY ? snap4<true>(lo, size) : snap4<false>(lo, size);
  const __m128i b = flipY ? snap4<true>(hi, size) : snap4<false>(hi, size);
  return _mm256_set_m128i(b, a);
}

// 8 vertices starting at i.
void batch8(const VertexTransform& t, const glm::vec3* positions, const glm::vec3* normals, int width, int height,
            float guardBand, ClipVertex* out, ScreenPosition* screen, std::uint8_t* inside) {
  const glm::mat4 &M = t.worldFromObject, &C = t.clipFromWorld;
  const glm::mat3& N = t.nWorldFromObject;
  const Lanes3 p = load8(positions), n = load8(normals);

  __m256 w[4], clip[4], nw[3];
  for (int r = 0; r < 4; ++r)
    w[r] = _mm256_fmadd_ps(all(M[2][r]), p.z, _mm256_fmadd_ps(all(M[1][r]), p.y, _mm256_fmadd_ps(all(M[0][r]), p.x, all(M[3][r]))));
  for (int r = 0; r < 4; ++r)
    clip[r] = _mm256_fmadd_ps(all(C[3][r]), w[3],
                              _mm256_fmadd_ps(all(C[2][r]), w[2], _mm256_fmadd_ps(all(C[1][r]), w[1], _mm256_mul_ps(all(C[0][r]), w[0]))));
  for (int r = 0; r < 3; ++r)
    nw[r] = _mm256_fmadd_ps(all(N[2][r]), n.z, _mm256_fmadd_ps(all(N[1][r]), n.y, _mm256_mul_ps(all(N[0][r]), n.x)));
  const __m256 len = _mm256_sqrt_ps(_mm256_fmadd_ps(nw[2], nw[2], _mm256_fmadd_ps(nw[1], nw[1], _mm256_mul_ps(nw[0], nw[0]))));
  const __m256 d = _mm256_blendv_ps(all(1.0f), len, _mm256_cmp_ps(len, _mm256_setzero_ps(), _CMP_GT_OQ));
  for (int r = 0; r < 3; ++r) nw[r] = _mm256_div_ps(nw[r], d);

  // insideClipVolume: finite (|v| < ∞, false for NaN), then the six plane distances >= 0.
  const __m256 x = clip[0], y = clip[1], z = clip[2], cw = clip[3], g = all(guardBand), zero = _mm256_setzero_ps();
  const __m256 magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7FFFFFFF)), inf = all(__builtin_inff());
  auto finite = [&](__m256 v) { return _mm256_cmp_ps(_mm256_and_ps(v, magnitude), inf, _CMP_LT_OQ); };
  auto nonNegative = [&](__m256 v) { return _mm256_cmp_ps(v, zero, _CMP_GE_OQ); };
  __m256 in = _mm256_and_ps(_mm256_and_ps(finite(x), finite(y)), _mm256_and_ps(finite(z), finite(cw)));
  in = _mm256_and_ps(in, _mm256_and_ps(nonNegative(_mm256_add_ps(z, cw)), nonNegative(_mm256_sub_ps(cw, z))));
  in = _mm256_and_ps(in, _mm256_and_ps(nonNegative(_mm256_fmadd_ps(g, cw, x)), nonNegative(_mm256_fmsub_ps(g, cw, x))));
  in = _mm256_and_ps(in, _mm256_and_ps(nonNegative(_mm256_fmadd_ps(g, cw, y)), nonNegative(_mm256_fmsub_ps(g, cw, y))));
  const unsigned inBits = static_cast<unsigned>(_mm256_movemask_ps(in));

  // project: 1/w, NDC, the snapped raster position and the window depth.
  const __m256 invW = _mm256_div_ps(all(1.0f), cw);
  const __m256 xNdc = _mm256_mul_ps(x, invW), yNdc = _mm256_mul_ps(y, invW), zNdc = _mm256_mul_ps(z, invW);
  const __m256i X = snap8(xNdc, width, false), Y = snap8(yNdc, height, true);
  const __m256 depth = _mm256_fmadd_ps(zNdc, all(0.5f), all(0.5f));

  alignas(32) float f[12][8];
  alignas(32) std::int32_t xy[2][8];
  for (int r = 0; r < 4; ++r) _mm256_store_ps(f[r], clip[r]);
  for (int r = 0; r < 3; ++r) _mm256_store_ps(f[4 + r], w[r]);
  for (int r = 0; r < 3; ++r) _mm256_store_ps(f[7 + r], nw[r]);
  _mm256_store_ps(f[10], depth);
  _mm256_store_ps(f[11], invW);
  _mm256_store_si256(reinterpret_cast<__m256i*>(xy[0]), X);
  _mm256_store_si256(reinterpret_cast<__m256i*>(xy[1]), Y);
  for (int l = 0; l < 8; ++l) {
    ClipVertex& o = out[l];
    o.pClip = glm::vec4(f[0][l], f[1][l], f[2][l], f[3][l]);
    o.v.pWorld = glm::vec3(f[4][l], f[5][l], f[6][l]);
    o.v.nWorld = glm::vec3(f[7][l], f[8][l], f[9][l]);
    o.v.color = o.v.secondary = glm::vec3(0.0f);
    o.v.uv = glm::vec2(0.0f);
    const bool laneInside = (inBits >> l) & 1;
    inside[l] = laneInside ? 1 : 0;
    screen[l] = laneInside ? ScreenPosition{xy[0][l], xy[1][l], f[10][l], f[11][l]} : kNotProjected;
  }
}

#endif

}  // namespace

void transformAndProject(const VertexTransform& t, std::span<const glm::vec3> positions,
                         std::span<const glm::vec3> normals, int width, int height, float guardBand,
                         std::span<ClipVertex> out, std::span<ScreenPosition> screen,
                         std::span<std::uint8_t> inside) {
  std::size_t i = 0;
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  for (; i + 16 <= positions.size(); i += 16)
    batch16(t, &positions[i], &normals[i], width, height, guardBand, &out[i], &screen[i], &inside[i]);
#elif defined(__AVX2__) && defined(__FMA__)
  for (; i + 8 <= positions.size(); i += 8)
    batch8(t, &positions[i], &normals[i], width, height, guardBand, &out[i], &screen[i], &inside[i]);
#endif
  for (; i < positions.size(); ++i)
    referenceVertex(t, positions[i], normals[i], width, height, guardBand, out[i], screen[i], inside[i]);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::pipeline
