// The tiled renderer's texture sampler: texture/sampling.h's `sample` on a batch of pixels. The level of
// detail, the texel coordinates, the wrap and the weights are computed on SIMD lanes, and the texels gathered
// (below). The same rules as the reference — OpenGL's wrap on integer texel indices, the
// bilinear weights of the fractions, λ's levels — with one difference: log2 is simd::log2's polynomial
// (absolute error about 1e-6) instead of std::log2, so a trilinear blend weight may differ in its last
// bits. tests/kernels/test_tiled_kernels.cpp holds the two within 1e-5 of each other.
//
// The texels: AVX-512 gathers them always (one gather when the lanes share a level, two of eight 64-bit
// addresses when not); AVX2 when the lanes share a level; the other targets read them lane by lane.
#pragma once

#include "core/fast_path.h"

#include <cstdint>
#include <vector>

#include "lighting/lighting.h"
#include "render/tiled/simd_float.h"
#include "texture/color_space.h"
#include "texture/sampling.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// (u, v) and their derivatives per pixel on a batch's lanes.
struct UvLanes {
  simd::Float u, v, dudx, dvdx, dudy, dvdy;
};

namespace texture_lanes {

using simd::Float;

// i mod n in [0, n) for integer-valued floats, with inverse ≈ 1/n: the product's rounding can put
// i − n·floor(i·inverse) one period off, which the two selects take back.
PHONG_SIMD_INLINE Float modulo(const Float& i, const Float& n, const Float& inverse) {
  Float r = i - n * simd::floor(i * inverse);
  r = simd::select(r < Float(0.0f), r + n, r);
  return simd::select(r >= n, r - n, r);
}

// OpenGL 4.6 table 8.20 on lanes holding integer texel indices as floats (exact below 2^24), for level
// sizes `size` per lane. The result is held inside the level whatever the input (a texel is read there).
PHONG_SIMD_INLINE Float wrap(const Float& i, const Float& size, const Float& inverse, TextureWrap mode) {
  Float r = i;
  switch (mode) {
    case TextureWrap::Repeat: r = modulo(i, size, inverse); break;
    case TextureWrap::Clamp: break;
    case TextureWrap::Mirror: {
      const Float a = modulo(i, size + size, inverse * Float(0.5f)) - size;
      r = (size - Float(1.0f)) - simd::select(a >= Float(0.0f), a, Float(-1.0f) - a);
      break;
    }
  }
  return simd::min(simd::max(r, Float(0.0f)), size - Float(1.0f));
}

// floor(x) held to ±2^24 texels (where a float has no fraction left) and not-a-number to 0, as the
// reference holds it to ±2^30 (both are past any texture).
PHONG_SIMD_INLINE Float floorIndex(const Float& x) {
  const Float held = simd::min(simd::max(x, Float(-16777216.0f)), Float(16777216.0f));
  return simd::select(x == x, simd::floor(held), Float(0.0f));
}

// The level each lane reads: its texels, its size (and the size's inverse, for the wrap).
struct LevelLanes {
  const std::uint32_t* texels[Float::kLanes];
  int width[Float::kLanes];
  bool same = false;  // every lane reads the same level (the common case: neighbours share λ's levels)
  Float w, h, inverseW, inverseH;
};

#if defined(__AVX512F__) && !defined(PHONG_SIMD_SCALAR)
// AVX-512. A texel word's channels on the lanes: b·(1/255), or the sRGB table's value (by a gather): the
// reference's values. The three written out: as a loop GCC kept it rolled (a shift by a register, the
// colour space tested per channel).
PHONG_SIMD_INLINE lighting::Vec3<Float> channels(__m512i words, ColorSpace space) {
  const __m512i low = _mm512_set1_epi32(0xff);
  const __m512i b[3] = {_mm512_and_si512(words, low), _mm512_and_si512(_mm512_srli_epi32(words, 8), low),
                        _mm512_and_si512(_mm512_srli_epi32(words, 16), low)};
  auto lanes = [](__m512 v) PHONG_SIMD_LAMBDA {
    Float f;
    f.v[0] = simd::NativeFloat(v);
    return f;
  };
  if (space == ColorSpace::Linear) {
    const __m512 scale = _mm512_set1_ps(kInverse255);
    return {lanes(_mm512_mul_ps(_mm512_cvtepi32_ps(b[0]), scale)), lanes(_mm512_mul_ps(_mm512_cvtepi32_ps(b[1]), scale)),
            lanes(_mm512_mul_ps(_mm512_cvtepi32_ps(b[2]), scale))};
  }
  const float* table = texelValues().value[1].data();
  return {lanes(_mm512_i32gather_ps(b[0], table, 4)), lanes(_mm512_i32gather_ps(b[1], table, 4)),
          lanes(_mm512_i32gather_ps(b[2], table, 4))};
}

PHONG_SIMD_INLINE __m512i texelIndex(const Float& x, const Float& y, __m512i width) {
  return _mm512_add_epi32(_mm512_mullo_epi32(_mm512_cvttps_epi32(static_cast<__m512>(y.v[0])), width),
                          _mm512_cvttps_epi32(static_cast<__m512>(x.v[0])));
}

// The sixteen texel words by one gather when all lanes read one level, else by two gathers of eight from
// each lane's own address.
PHONG_SIMD_INLINE lighting::Vec3<Float> gatherLevel(const LevelLanes& level, const Float& x, const Float& y,
                                                    ColorSpace space) {
  if (level.same)
    return channels(_mm512_i32gather_epi32(texelIndex(x, y, _mm512_set1_epi32(level.width[0])), level.texels[0], 4),
                    space);
  static_assert(sizeof(level.texels[0]) == 8 && sizeof(level.width[0]) == 4);
  const __m512i index = texelIndex(x, y, _mm512_loadu_si512(level.width));
  auto half = [&](int h) PHONG_SIMD_LAMBDA {
    const __m512i offset = _mm512_slli_epi64(
        _mm512_cvtepi32_epi64(h == 0 ? _mm512_castsi512_si256(index) : _mm512_extracti64x4_epi64(index, 1)), 2);
    const __m512i address = _mm512_add_epi64(_mm512_loadu_si512(&level.texels[8 * h]), offset);
    return _mm512_i64gather_epi32(address, nullptr, 1);
  };
  return channels(_mm512_inserti64x4(_mm512_castsi256_si512(half(0)), half(1), 1), space);
}

#elif defined(__AVX2__) && !defined(PHONG_SIMD_SCALAR)
// AVX2, all lanes in one level: the eight texel words by one gather, the channels split on the lanes.
PHONG_SIMD_INLINE lighting::Vec3<Float> gatherLevel(const LevelLanes& level, const Float& x, const Float& y,
                                                    ColorSpace space) {
  const __m256i index = _mm256_add_epi32(
      _mm256_mullo_epi32(_mm256_cvttps_epi32(static_cast<__m256>(y.v[0])), _mm256_set1_epi32(level.width[0])),
      _mm256_cvttps_epi32(static_cast<__m256>(x.v[0])));
  const __m256i words = _mm256_i32gather_epi32(reinterpret_cast<const int*>(level.texels[0]), index, 4);
  // b·(1/255), or the sRGB table: the reference's values. The three channels written out, as in the AVX-512
  // path above.
  const __m256i low = _mm256_set1_epi32(0xff);
  const __m256i b[3] = {_mm256_and_si256(words, low), _mm256_and_si256(_mm256_srli_epi32(words, 8), low),
                        _mm256_and_si256(_mm256_srli_epi32(words, 16), low)};
  auto lanes = [](__m256 v) PHONG_SIMD_LAMBDA {
    Float f;
    f.v[0] = simd::NativeFloat(v);
    return f;
  };
  if (space == ColorSpace::Linear) {
    const __m256 scale = _mm256_set1_ps(kInverse255);
    return {lanes(_mm256_mul_ps(_mm256_cvtepi32_ps(b[0]), scale)), lanes(_mm256_mul_ps(_mm256_cvtepi32_ps(b[1]), scale)),
            lanes(_mm256_mul_ps(_mm256_cvtepi32_ps(b[2]), scale))};
  }
  const float* table = texelValues().value[1].data();
  return {lanes(_mm256_i32gather_ps(table, b[0], 4)), lanes(_mm256_i32gather_ps(table, b[1], 4)),
          lanes(_mm256_i32gather_ps(table, b[2], 4))};
}
#endif

PHONG_SIMD_INLINE lighting::Vec3<Float> fetch(const LevelLanes& level, const Float& x, const Float& y, ColorSpace space) {
#if defined(__AVX512F__) && !defined(PHONG_SIMD_SCALAR)
  return gatherLevel(level, x, y, space);
#else
#if defined(__AVX2__) && !defined(PHONG_SIMD_SCALAR)
  if (level.same) return gatherLevel(level, x, y, space);
#endif
  // Lane by lane.
  float c[3][Float::kLanes];
  if (space == ColorSpace::Linear) {
    for (int l = 0; l < Float::kLanes; ++l) {
      const std::uint32_t word = level.texels[l][static_cast<int>(y[l]) * level.width[l] + static_cast<int>(x[l])];
      for (int k = 0; k < 3; ++k) c[k][l] = static_cast<float>((word >> (8 * k)) & 0xffu);
    }
    // b·(1/255): the reference table's values.
    const Float scale(kInverse255);
    return {Float::load(c[0]) * scale, Float::load(c[1]) * scale, Float::load(c[2]) * scale};
  }
  const auto& table = texelValues().value[1];
  for (int l = 0; l < Float::kLanes; ++l) {
    const std::uint32_t word = level.texels[l][static_cast<int>(y[l]) * level.width[l] + static_cast<int>(x[l])];
    for (int k = 0; k < 3; ++k) c[k][l] = table[(word >> (8 * k)) & 0xffu];
  }
  return {Float::load(c[0]), Float::load(c[1]), Float::load(c[2])};
#endif
}

// GL_LINEAR (or GL_NEAREST) on each lane's level (sizes w, h per lane).
// The wrap mode and colour space are arguments (a caller may pass constants: texture_lanes.cpp).
PHONG_SIMD_INLINE lighting::Vec3<Float> filterLevel(TextureWrap wrapMode, ColorSpace space, const LevelLanes& level,
                                                    const UvLanes& uv, bool nearest) {
  const Float &w = level.w, &h = level.h;
  if (nearest) {
    const Float x = wrap(floorIndex(uv.u * w), w, level.inverseW, wrapMode);
    const Float y = wrap(floorIndex(uv.v * h), h, level.inverseH, wrapMode);
    return fetch(level, x, y, space);
  }
  const Float xs = uv.u * w - Float(0.5f), ys = uv.v * h - Float(0.5f);
  const Float xi = floorIndex(xs), yi = floorIndex(ys);
  const Float fa = xs - simd::floor(xs), fb = ys - simd::floor(ys);
  const Float a = simd::select(fa == fa, fa, Float(0.0f)), b = simd::select(fb == fb, fb, Float(0.0f));
  const Float x0 = wrap(xi, w, level.inverseW, wrapMode), x1 = wrap(xi + Float(1.0f), w, level.inverseW, wrapMode);
  const Float y0 = wrap(yi, h, level.inverseH, wrapMode), y1 = wrap(yi + Float(1.0f), h, level.inverseH, wrapMode);
  const lighting::Vec3<Float> t00 = fetch(level, x0, y0, space), t10 = fetch(level, x1, y0, space);
  const lighting::Vec3<Float> t01 = fetch(level, x0, y1, space), t11 = fetch(level, x1, y1, space);
  const Float one(1.0f);
  return t00 * ((one - a) * (one - b)) + t10 * (a * (one - b)) + t01 * ((one - a) * b) + t11 * (a * b);
}

}  // namespace texture_lanes

// texture::sample at every lane. Out of line (texture_lanes.cpp): inlined into each map of each textured
// set, its copies made the sanitizer builds compile tile_shading.cpp for over twenty minutes.
lighting::Vec3<simd::Float> sampleLanes(const texture::Sampler& s, const UvLanes& uv);

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
