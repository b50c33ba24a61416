// The shading stage's output: a batch's colours as RGB8 into the image, for the lanes of a mask. Written
// once plainly (writePixelsReference: lane by lane with lighting::quantize) and once on SIMD lanes
// (writePixels: the quantization on whole registers, then for AVX-512 with VBMI one byte permutation and one
// masked store per 16 lanes; for AVX2 a byte shuffle and a dword permutation per 8); tests/kernels/test_tiled_kernels.cpp holds that they write the same bytes.
// Under the srgb colour space, writePixelsSrgb encodes lane by lane.
//
// lighting::quantize is round(255·clamp(c)) with lround, half away from zero. On lanes it is
// trunc(255·c + 0.5), less one where that sum rounded up to the next integer — which happens for one float
// alone, 255·c = 0.5 − 2^-25, whose sum rounds (to even) to 1. Checked against lroundf on all 2^32 floats,
// with the sum as one rounding (a fused multiply-add, which the compiler may contract it to) and as two.
#pragma once

#include "core/fast_path.h"

#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "lighting/lighting.h"
#include "render/tiled/lanes.h"
#include "render/tiled/simd_float.h"
#include "texture/color_space.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

using SimdColor = lighting::Vec3<simd::Float>;

// lighting::quantize on every lane of a register, as a float holding the integer 0..255.
PHONG_SIMD_INLINE simd::NativeFloat quantizeLanes(const simd::NativeFloat& c) {
  using simd::NativeFloat;
  namespace stdx = simd::stdx;
  NativeFloat v = c;
  stdx::where(!(c > 0.0f), v) = NativeFloat(0.0f);  // NaN too
  stdx::where(c > 1.0f, v) = NativeFloat(1.0f);
  const NativeFloat x = v * 255.0f;
  NativeFloat r = stdx::static_simd_cast<NativeFloat>(stdx::static_simd_cast<simd::NativeInt>(x + 0.5f));  // trunc
  stdx::where(x < r - 0.5f, r) -= 1.0f;
  return r;
}

// Lane l's r[l], g[l], b[l] to out[3l .. 3l + 2], for the lanes in the mask.
inline void interleaveLanes(const std::int32_t* r, const std::int32_t* g, const std::int32_t* b, std::uint32_t lanes,
                            std::uint8_t* out) {
  if (lanes == lanesBelow(simd::Float::kLanes)) {
    for (int l = 0; l < simd::Float::kLanes; ++l) {
      out[3 * l] = static_cast<std::uint8_t>(r[l]);
      out[3 * l + 1] = static_cast<std::uint8_t>(g[l]);
      out[3 * l + 2] = static_cast<std::uint8_t>(b[l]);
    }
    return;
  }
  for (; lanes; lanes &= lanes - 1) {
    const int l = __builtin_ctz(lanes);
    out[3 * l] = static_cast<std::uint8_t>(r[l]);
    out[3 * l + 1] = static_cast<std::uint8_t>(g[l]);
    out[3 * l + 2] = static_cast<std::uint8_t>(b[l]);
  }
}

// Clamps to [0,1] (NaN to 0), then round(255·c), as lighting::quantize; writes lane l's bytes to
// out[3l .. 3l + 2] for the lanes in the mask only.
inline void writePixelsReference(const SimdColor& color, std::uint32_t lanes, std::uint8_t* out) {
  using simd::Float;
  auto toBytes = [](const Float& c, std::int32_t* bytes) {
    for (int l = 0; l < Float::kLanes; ++l) bytes[l] = lighting::quantize(c[l]);
  };
  std::int32_t r[Float::kLanes], g[Float::kLanes], b[Float::kLanes];
  toBytes(color.x, r);
  toBytes(color.y, g);
  toBytes(color.z, b);
  interleaveLanes(r, g, b, lanes, out);
}

// The same bytes. Inlined (as writePixelsIn): as a call, its colour went through memory and its constants
// were loaded again per batch — the Gouraud wall 0.88 of the time inlined, on avx512 and avx2 alike
// (docs/performance.md).
[[gnu::always_inline]] inline void writePixels(const SimdColor& color, std::uint32_t lanes, std::uint8_t* out) {
#if defined(__AVX512F__) && defined(__AVX512VBMI__) && defined(__BMI2__)
  if constexpr (simd::kNativeLanes == 16) {
    // Pack r, g, b of 16 lanes into 48 interleaved bytes with one byte permutation, and store the lanes
    // in the mask (3 bytes each) with one masked store.
    // vmaxps returns its second operand when the first is NaN, so NaN becomes 0, and the conversion is
    // the instruction's, defined for every input (a C++ float-to-int cast of NaN or ±inf is not).
    for (int reg = 0; reg < simd::kRegisters; ++reg) {
      auto quantized = [&](const simd::Float& c) PHONG_SIMD_LAMBDA {
        __m512 v = _mm512_max_ps(static_cast<__m512>(c.v[reg]), _mm512_setzero_ps());
        v = _mm512_min_ps(v, _mm512_set1_ps(1.0f));
        const __m512 x = _mm512_mul_ps(v, _mm512_set1_ps(255.0f));
        const __m512i r = _mm512_cvttps_epi32(_mm512_add_ps(x, _mm512_set1_ps(0.5f)));
        // Less one where the sum rounded up to the next integer (above).
        const __mmask16 up =
            _mm512_cmp_ps_mask(x, _mm512_sub_ps(_mm512_cvtepi32_ps(r), _mm512_set1_ps(0.5f)), _CMP_LT_OQ);
        return _mm512_mask_sub_epi32(r, up, r, _mm512_set1_epi32(1));
      };
      const __m512i packed = _mm512_or_si512(
          quantized(color.x),
          _mm512_or_si512(_mm512_slli_epi32(quantized(color.y), 8), _mm512_slli_epi32(quantized(color.z), 16)));
      alignas(64) static constexpr std::uint8_t kInterleave[64] = {
          0,  1,  2,  4,  5,  6,  8,  9,  10, 12, 13, 14, 16, 17, 18, 20, 21, 22, 24, 25, 26, 28, 29, 30,
          32, 33, 34, 36, 37, 38, 40, 41, 42, 44, 45, 46, 48, 49, 50, 52, 53, 54, 56, 57, 58, 60, 61, 62};
      const __m512i bytes = _mm512_permutexvar_epi8(_mm512_load_si512(kInterleave), packed);
      // Lane l → bytes 3l .. 3l + 2.
      const __mmask64 byteMask = _pdep_u64((lanes >> (16 * reg)) & 0xFFFF, 0x249249249249ULL) * 7;
      _mm512_mask_storeu_epi8(out + 48 * reg, byteMask, bytes);
    }
    return;
  }
#endif
#if defined(__AVX2__) && !defined(__AVX512F__)
  if constexpr (simd::kNativeLanes == 8) {
    // AVX2: the AVX-512 path's quantization on 8 lanes, r | g << 8 | b << 16 per lane, and one byte shuffle
    // and one dword permutation to the 24 interleaved bytes: stored whole (16 + 8 bytes) when every lane
    // is in the mask, else lane by lane (AMD's masked stores are slow, docs/performance.md).
    for (int reg = 0; reg < simd::kRegisters; ++reg) {
      auto quantized = [&](const simd::Float& c) PHONG_SIMD_LAMBDA {
        __m256 v = _mm256_max_ps(static_cast<__m256>(c.v[reg]), _mm256_setzero_ps());  // NaN to 0
        v = _mm256_min_ps(v, _mm256_set1_ps(1.0f));
        const __m256 x = _mm256_mul_ps(v, _mm256_set1_ps(255.0f));
        const __m256i r = _mm256_cvttps_epi32(_mm256_add_ps(x, _mm256_set1_ps(0.5f)));
        const __m256 up = _mm256_cmp_ps(x, _mm256_sub_ps(_mm256_cvtepi32_ps(r), _mm256_set1_ps(0.5f)), _CMP_LT_OQ);
        return _mm256_add_epi32(r, _mm256_castps_si256(up));  // up: all ones, −1
      };
      const __m256i packed = _mm256_or_si256(
          quantized(color.x),
          _mm256_or_si256(_mm256_slli_epi32(quantized(color.y), 8), _mm256_slli_epi32(quantized(color.z), 16)));
      const std::uint32_t regLanes = (lanes >> (8 * reg)) & 0xFF;
      std::uint8_t* to = out + 24 * reg;
      if (regLanes == 0xFF) {
        const __m256i shuffle = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1,  //
                                                 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
        const __m256i bytes = _mm256_permutevar8x32_epi32(_mm256_shuffle_epi8(packed, shuffle),
                                                          _mm256_setr_epi32(0, 1, 2, 4, 5, 6, 3, 7));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(to), _mm256_castsi256_si128(bytes));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(to + 16), _mm256_extracti128_si256(bytes, 1));
        continue;
      }
      alignas(32) std::uint32_t words[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(words), packed);
      for (std::uint32_t m = regLanes; m; m &= m - 1) {
        const int l = __builtin_ctz(m);
        to[3 * l] = static_cast<std::uint8_t>(words[l]);
        to[3 * l + 1] = static_cast<std::uint8_t>(words[l] >> 8);
        to[3 * l + 2] = static_cast<std::uint8_t>(words[l] >> 16);
      }
    }
    return;
  }
#endif
  std::int32_t r[simd::Float::kLanes], g[simd::Float::kLanes], b[simd::Float::kLanes];
  for (int reg = 0; reg < simd::kRegisters; ++reg) {
    auto store = [&](const simd::Float& c, std::int32_t* bytes) {
      simd::stdx::static_simd_cast<simd::NativeInt>(quantizeLanes(c.v[reg]))
          .copy_to(bytes + reg * simd::kNativeLanes, simd::stdx::element_aligned);
    };
    store(color.x, r);
    store(color.y, g);
    store(color.z, b);
  }
  interleaveLanes(r, g, b, lanes, out);
}

// Asks for the cache lines of bytes [p, p + bytes) of the image, for writing: the first write of a tile's
// Under the srgb colour space: each lane's sRGB encoding (texture/color_space.h, which clamps; NaN to 0),
// lane by lane, for the lanes in the mask.
inline void writePixelsSrgb(const SimdColor& color, std::uint32_t lanes, std::uint8_t* out) {
  using simd::Float;
  const SrgbEncoder& encoder = srgbEncoder();
  auto toBytes = [&](const Float& c, std::int32_t* bytes) {
    for (int l = 0; l < Float::kLanes; ++l) bytes[l] = encoder.encode(c[l]);
  };
  std::int32_t r[Float::kLanes], g[Float::kLanes], b[Float::kLanes];
  toBytes(color.x, r);
  toBytes(color.y, g);
  toBytes(color.z, b);
  interleaveLanes(r, g, b, lanes, out);
}

// The bytes of the frame's colour space.
[[gnu::always_inline]] inline void writePixelsIn(ColorSpace space, const SimdColor& color, std::uint32_t lanes, std::uint8_t* out) {
  if (space == ColorSpace::Srgb) return writePixelsSrgb(color, lanes, out);
  writePixels(color, lanes, out);
}

// image lines in a frame is otherwise a read miss per line.
inline void prefetchForWriting(const std::uint8_t* p, int bytes) {
  const auto end = reinterpret_cast<std::uintptr_t>(p) + static_cast<std::uintptr_t>(bytes);
  for (std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p) & ~std::uintptr_t{63}; a < end; a += 64)
    __builtin_prefetch(reinterpret_cast<const void*>(a), 1);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
