// Which triangles the setup drops at once, 16 at a time (see triangle_cull.h).
#include "render/triangle_cull.h"

#include <algorithm>
#include <cstddef>

#include "pipeline/deinterleave.h"
#include "render/triangle_setup.h"

namespace phong::render {

int droppedTriangle(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                    const std::uint8_t* inside, CullMode cull) {
  const std::uint32_t i0 = indices[0], i1 = indices[1], i2 = indices[2];
  if (i0 >= screen.size() || i1 >= screen.size() || i2 >= screen.size()) return 0;
  if (!inside[i0] || !inside[i1] || !inside[i2]) return 0;
  const int facing = pipeline::snappedFacing(screen[i0], screen[i1], screen[i2]);
  if (facing == 0) return 1;
  return culls(cull, facing) ? 2 : 0;
}

DroppedTriangles droppedTriangles16(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                    const std::uint8_t* inside, CullMode cull) {
  DroppedTriangles d;
#if defined(__AVX512F__)
  static_assert(sizeof(pipeline::ScreenPosition) == 16 && offsetof(pipeline::ScreenPosition, X) == 0 &&
                offsetof(pipeline::ScreenPosition, Y) == 4);
  const __m512i a = _mm512_loadu_si512(indices), b = _mm512_loadu_si512(indices + 16),
                c = _mm512_loadu_si512(indices + 32);
  const __m512i count = _mm512_set1_epi32(static_cast<int>(std::min<std::size_t>(screen.size(), 0x7FFFFFFF)));
  const int* base = reinterpret_cast<const int*>(screen.data());
  __m512i X[3], Y[3];
  __mmask16 candidate = 0xFFFF;
  for (int k = 0; k < 3; ++k) {
    const __m512i index = pipeline::deinterleave3(a, b, c, k);
    const __mmask16 valid = _mm512_cmplt_epu32_mask(index, count);
    candidate &= valid;
    // Four bytes at inside + index (the caller pads the array), of which the first is the flag.
    const __m512i flags = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), valid, index, inside, 1);
    candidate &= _mm512_test_epi32_mask(flags, _mm512_set1_epi32(0xFF));
    const __m512i offset = _mm512_slli_epi32(index, 2);  // in ints: 16 bytes per position
    X[k] = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), valid, offset, base, 4);
    Y[k] = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), valid, offset, base + 1, 4);
  }
  if (!candidate) return d;
  // Twice the snapped area, (bX − aX)(cY − aY) − (cX − aX)(bY − aY), in 64 bits (pipeline::snappedFacing);
  // the differences fit 32 bits (|X|, |Y| < 2^29).
  const __m512i dX1 = _mm512_sub_epi32(X[1], X[0]), dY2 = _mm512_sub_epi32(Y[2], Y[0]);
  const __m512i dX2 = _mm512_sub_epi32(X[2], X[0]), dY1 = _mm512_sub_epi32(Y[1], Y[0]);
  __mmask16 zero = 0, positive = 0, negative = 0;
  for (int half = 0; half < 2; ++half) {
    auto wide = [&](__m512i v) {
      return _mm512_cvtepi32_epi64(half == 0 ? _mm512_castsi512_si256(v) : _mm512_extracti64x4_epi64(v, 1));
    };
    const __m512i area2 = _mm512_sub_epi64(_mm512_mul_epi32(wide(dX1), wide(dY2)), _mm512_mul_epi32(wide(dX2), wide(dY1)));
    const int shift = 8 * half;
    zero |= static_cast<__mmask16>(_mm512_cmpeq_epi64_mask(area2, _mm512_setzero_si512()) << shift);
    positive |= static_cast<__mmask16>(_mm512_cmpgt_epi64_mask(area2, _mm512_setzero_si512()) << shift);
    negative |= static_cast<__mmask16>(_mm512_cmplt_epi64_mask(area2, _mm512_setzero_si512()) << shift);
  }
  // Raster y is down: a negative area is a front face (+1), a positive one a back face (−1).
  const __mmask16 culledFacing = cull == CullMode::Back ? positive : cull == CullMode::Front ? negative : 0;
  const __mmask16 degenerate = candidate & zero, culled = candidate & culledFacing;
  d.mask = static_cast<std::uint32_t>(degenerate | culled);
  d.degenerate = __builtin_popcount(degenerate);
  d.culled = __builtin_popcount(culled);
#else
  for (int l = 0; l < 16; ++l) {
    const int r = droppedTriangle(&indices[3 * l], screen, inside, cull);
    d.mask |= static_cast<std::uint32_t>(r != 0) << l;
    d.degenerate += r == 1;
    d.culled += r == 2;
  }
#endif
  return d;
}

}  // namespace phong::render
