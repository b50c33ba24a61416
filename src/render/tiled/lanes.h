// The shading stage's lanes: a segment of kLanes pixels of a row is shaded as one SIMD batch, and which of
// its pixels a step concerns is a bit mask (bit l: pixel l of the segment).
#pragma once

#include "core/fast_path.h"

#include <cstdint>

#if defined(__AVX512F__)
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

// The lanes l of a segment whose id is `id` (a bit mask).
inline std::uint32_t sameId(const std::uint32_t* ids, std::uint32_t id) {
#if defined(__AVX512F__)
  if constexpr (kLanes % 16 == 0) {
    std::uint32_t m = 0;
    for (int r = 0; r < kLanes / 16; ++r)
      m |= static_cast<std::uint32_t>(
               _mm512_cmpeq_epi32_mask(_mm512_loadu_si512(ids + 16 * r), _mm512_set1_epi32(static_cast<int>(id))))
           << (16 * r);
    return m;
  }
#endif
  std::uint32_t m = 0;
  for (int l = 0; l < kLanes; ++l) m |= static_cast<std::uint32_t>(ids[l] == id) << l;
  return m;
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
