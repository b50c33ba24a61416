// 16 consecutive triples (x0 y0 z0 x1 y1 z1 …: vec3 positions, triangles' vertex indices) into three
// registers of 16 lanes, with two permutations per component (AVX-512).
#pragma once

#include "core/fast_path.h"

#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstdint>

namespace phong::pipeline {

// Lane l of component k is element 3l + k of a|b|c (three registers of 16): the first permutation takes it
// from a|b where it lies there, the second from c.
struct DeinterleaveIndices {
  alignas(64) std::int32_t first[3][16];
  alignas(64) std::int32_t second[3][16];
};
constexpr DeinterleaveIndices makeDeinterleaveIndices() {
  DeinterleaveIndices d{};
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 16; ++l) {
      const int source = 3 * l + k;
      d.first[k][l] = source < 32 ? source : 0;
      d.second[k][l] = source < 32 ? l : 16 + (source - 32);
    }
  return d;
}
inline constexpr DeinterleaveIndices kDeinterleave = makeDeinterleaveIndices();

// Component k (0, 1, 2) of the 48 elements a|b|c, for floats and for 32-bit integers.
inline __m512 deinterleave3(__m512 a, __m512 b, __m512 c, int k) {
  const __m512 ab = _mm512_permutex2var_ps(a, _mm512_load_si512(kDeinterleave.first[k]), b);
  return _mm512_permutex2var_ps(ab, _mm512_load_si512(kDeinterleave.second[k]), c);
}
inline __m512i deinterleave3(__m512i a, __m512i b, __m512i c, int k) {
  const __m512i ab = _mm512_permutex2var_epi32(a, _mm512_load_si512(kDeinterleave.first[k]), b);
  return _mm512_permutex2var_epi32(ab, _mm512_load_si512(kDeinterleave.second[k]), c);
}

}  // namespace phong::pipeline

#endif
