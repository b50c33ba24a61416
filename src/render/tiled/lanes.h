// The shading stage's lanes: a segment of kLanes pixels of a row is shaded as one SIMD batch, and which of
// its pixels a step concerns is a bit mask (bit l: pixel l of the segment).
#pragma once

#include "core/fast_path.h"

#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "render/tiled/simd_float.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

// Pixels of a shading segment, and vertices or triangles of a lighting batch: one SIMD batch.
inline constexpr int kLanes = simd::Float::kLanes;

// The mask of lanes [0, n).
constexpr std::uint32_t lanesBelow(int n) { return n >= 32 ? ~0u : (1u << n) - 1; }

// A bit mask of lanes as a SIMD mask.
inline simd::Mask laneMask(std::uint32_t bits) {
  return simd::Float::generate([&](int l) { return static_cast<float>(bits >> l & 1); }) > simd::Float(0.5f);
}

// The lanes l with a[l] == b[l] (kOne: b[0], one id for every lane), as a bit mask: the plain loop, and on
// the target's registers — AVX-512 and AVX2 one compare, where the loop compiles to a compare and a shift
// per lane.
template <bool kOne>
inline std::uint32_t equalLanesReference(const std::uint32_t* a, const std::uint32_t* b) {
  std::uint32_t m = 0;
  for (int l = 0; l < kLanes; ++l) m |= static_cast<std::uint32_t>(a[l] == b[kOne ? 0 : l]) << l;
  return m;
}
template <bool kOne>
inline std::uint32_t equalLanes(const std::uint32_t* a, const std::uint32_t* b) {
#if defined(__AVX512F__)
  if constexpr (kLanes % 16 == 0) {
    std::uint32_t m = 0;
    for (int r = 0; r < kLanes / 16; ++r) {
      const __m512i other = kOne ? _mm512_set1_epi32(static_cast<int>(b[0])) : _mm512_loadu_si512(b + 16 * r);
      m |= static_cast<std::uint32_t>(_mm512_cmpeq_epi32_mask(_mm512_loadu_si512(a + 16 * r), other)) << (16 * r);
    }
    return m;
  }
#endif
#if defined(__AVX2__)
  if constexpr (simd::kNativeLanes == 8) {
    std::uint32_t m = 0;
    for (int r = 0; r < kLanes / 8; ++r) {
      const __m256i other = kOne ? _mm256_set1_epi32(static_cast<int>(b[0]))
                                 : _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + 8 * r));
      m |= static_cast<std::uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(
               _mm256_cmpeq_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + 8 * r)), other))))
           << (8 * r);
    }
    return m;
  }
#endif
  return equalLanesReference<kOne>(a, b);
}

// The lanes l of a segment whose id is `id`.
inline std::uint32_t sameId(const std::uint32_t* ids, std::uint32_t id) { return equalLanes<true>(ids, &id); }
inline std::uint32_t sameIdReference(const std::uint32_t* ids, std::uint32_t id) {
  return equalLanesReference<true>(ids, &id);
}
// The lanes l with a[l] == b[l] (the multisampled tile: where a sample shows what the first shows).
inline std::uint32_t sameIds(const std::uint32_t* a, const std::uint32_t* b) { return equalLanes<false>(a, b); }
inline std::uint32_t sameIdsReference(const std::uint32_t* a, const std::uint32_t* b) {
  return equalLanesReference<false>(a, b);
}

// out's lanes in the bit mask `bits` replaced by a's: simd::select with laneMask, but on AVX-512 with a mask
// register and on AVX2 with the mask made from the bits by an integer compare (laneMask's generated floats
// are built lane by lane). A selection: the same bits whichever way.
PHONG_SIMD_INLINE void blendLanes(std::uint32_t bits, const simd::Float& a, simd::Float& out) {
#if defined(__AVX512F__)
  if constexpr (simd::kNativeLanes == 16) {
    for (int r = 0; r < simd::kRegisters; ++r)
      out.v[r] = simd::NativeFloat(_mm512_mask_mov_ps(static_cast<__m512>(out.v[r]),
                                                      static_cast<__mmask16>(bits >> (16 * r)),
                                                      static_cast<__m512>(a.v[r])));
    return;
  }
#endif
#if defined(__AVX2__) && !defined(__AVX512F__)
  if constexpr (simd::kNativeLanes == 8) {
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    for (int r = 0; r < simd::kRegisters; ++r) {
      const __m256i set = _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(bits >> (8 * r))), bit);
      const __m256 mask = _mm256_castsi256_ps(_mm256_cmpeq_epi32(set, bit));
      out.v[r] = simd::NativeFloat(
          _mm256_blendv_ps(static_cast<__m256>(out.v[r]), static_cast<__m256>(a.v[r]), mask));
    }
    return;
  }
#endif
  out = simd::select(laneMask(bits), a, out);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
