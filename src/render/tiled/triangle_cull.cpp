// Which triangles the setup drops at once, 16 at a time (see triangle_cull.h).
#include "render/tiled/triangle_cull.h"

#include <algorithm>
#include <cstddef>

#include "pipeline/deinterleave.h"
#include "raster/tiled/tile_raster.h"
#include "render/triangle_setup.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

namespace {

// A projected triangle's fate in the setup.
Drop dropKind(const pipeline::ScreenPosition& a, const pipeline::ScreenPosition& b, const pipeline::ScreenPosition& c,
             CullMode cull, int width, int height, int reach) {
  const Drop byFacing = facingDecision(pipeline::snappedFacing(a, b, c), cull);
  if (byFacing != Drop::Kept) return byFacing;
  const raster::tiled::PixelBounds box =
      raster::tiled::centreBounds(std::int64_t{std::min({a.X, b.X, c.X})} - reach, std::int64_t{std::max({a.X, b.X, c.X})} + reach,
                                  std::int64_t{std::min({a.Y, b.Y, c.Y})} - reach, std::int64_t{std::max({a.Y, b.Y, c.Y})} + reach,
                                  width, height);
  if (box.empty()) return Drop::NoPixelCentre;
  // At most 2 × 2 pixel centres in the box (a dense mesh's subpixel triangles): the only pixels it can
  // cover, each decided by the raster record's own edge functions and top-left rule (raster::tiled::EdgeRanges
  // at one point).
  if (reach == 0 && box.maxX - box.minX <= 1 && box.maxY - box.minY <= 1) {
    raster::tiled::RasterTriangle t;
    const pipeline::ScreenPosition* v[3] = {&a, &b, &c};
    if (std::int64_t{b.X - a.X} * (c.Y - a.Y) - std::int64_t{c.X - a.X} * (b.Y - a.Y) < 0) std::swap(v[1], v[2]);
    for (int i = 0; i < 3; ++i) {
      t.X[i] = v[i]->X;
      t.Y[i] = v[i]->Y;
    }
    for (int y = box.minY; y <= box.maxY; ++y)
      for (int x = box.minX; x <= box.maxX; ++x)
        if (!raster::tiled::EdgeRanges(t, x, y, x, y).coversNone()) return Drop::Kept;
    return Drop::NoPixelCentre;
  }
  return Drop::Kept;
}

}  // namespace

Drop droppedTriangle(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                     const std::uint8_t* inside, CullMode cull, int width, int height, int reach) {
  const std::uint32_t i0 = indices[0], i1 = indices[1], i2 = indices[2];
  if (i0 >= screen.size() || i1 >= screen.size() || i2 >= screen.size()) return Drop::Kept;
  if (!inside[i0] || !inside[i1] || !inside[i2]) return Drop::Kept;
  return dropKind(screen[i0], screen[i1], screen[i2], cull, width, height, reach);
}

namespace {

// One triangle at a time, as the setup decides (dropKind): the reference, and the code of every target
// without AVX-512.
[[maybe_unused]] DroppedTriangles droppedTriangles16Reference(const std::uint32_t* indices,
                                                              std::span<const pipeline::ScreenPosition> screen,
                                                              CullMode cull, int width, int height, int reach) {
  DroppedTriangles d;
  for (int l = 0; l < 16; ++l) {
    const std::uint32_t* v = &indices[3 * l];
    bool projected = true;
    for (int k = 0; k < 3; ++k) projected = projected && v[k] < screen.size() && screen[v[k]].X != pipeline::kNotProjected.X;
    if (!projected) continue;
    const Drop r = dropKind(screen[v[0]], screen[v[1]], screen[v[2]], cull, width, height, reach);
    d.mask |= static_cast<std::uint32_t>(r != Drop::Kept) << l;
    d.degenerate += r == Drop::Degenerate;
    d.culled += r == Drop::Culled;
    d.noCentre += r == Drop::NoPixelCentre;
  }
  return d;
}

#if defined(__AVX512F__)
// Sixteen at once: the vertices' positions by 64-bit gathers, the snapped areas and the bounding boxes'
// pixel centres on 8 lanes of int64 per half. One function: its registers (the gathered positions) are
// used by every step.
DroppedTriangles droppedTriangles16Avx512(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                          CullMode cull, int width, int height, int reach) {
  DroppedTriangles d;
  static_assert(sizeof(pipeline::ScreenPosition) == 16 && offsetof(pipeline::ScreenPosition, X) == 0 &&
                offsetof(pipeline::ScreenPosition, Y) == 4);
  const __m512i a = _mm512_loadu_si512(indices), b = _mm512_loadu_si512(indices + 16),
                c = _mm512_loadu_si512(indices + 32);
  // Indices at or past 2^30 (whose doubled offsets would not fit the gather's signed 32-bit lanes) are left
  // to the setup, as those past the end.
  const __m512i count = _mm512_set1_epi32(static_cast<int>(std::min<std::size_t>(screen.size(), 1u << 30)));
  const long long* base = reinterpret_cast<const long long*>(screen.data());
  // Per half (8 triangles) and vertex: X | Y << 32 of its position, one 64-bit gather.
  __m512i XY[2][3];
  __mmask16 candidate = 0xFFFF;
  for (int k = 0; k < 3; ++k) {
    const __m512i index = pipeline::deinterleave3(a, b, c, k);
    const __mmask16 valid = _mm512_cmplt_epu32_mask(index, count);
    candidate &= valid;
    const __m512i offset = _mm512_slli_epi32(index, 1);  // in 8-byte units: 16 bytes per position
    XY[0][k] = _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), static_cast<__mmask8>(valid),
                                           _mm512_castsi512_si256(offset), base, 8);
    XY[1][k] = _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), static_cast<__mmask8>(valid >> 8),
                                           _mm512_extracti64x4_epi64(offset, 1), base, 8);
  }
  __mmask16 zero = 0, positive = 0, negative = 0, noCentre = 0;
  // raster::tiled::centreBounds on the bounding box widened by `reach`: the first centre at or after
  // X − reach is ceil((X − reach − 128)/256) = (X − reach − 128 + 255) >> 8, the last at or before X + reach
  // floor((X + reach − 128)/256) = (X + reach − 128) >> 8 (arithmetic shifts, for either sign), clamped to
  // the image.
  struct Centres {
    __m512i first, last;
  };
  auto centres = [reach](const __m512i* V, int size) {
    const __m512i lo = _mm512_min_epi64(V[0], _mm512_min_epi64(V[1], V[2]));
    const __m512i hi = _mm512_max_epi64(V[0], _mm512_max_epi64(V[1], V[2]));
    const __m512i first = _mm512_max_epi64(
        _mm512_srai_epi64(_mm512_add_epi64(lo, _mm512_set1_epi64(255 - pipeline::kHalfPixel - reach)), 8),
        _mm512_setzero_si512());
    const __m512i last = _mm512_min_epi64(
        _mm512_srai_epi64(_mm512_sub_epi64(hi, _mm512_set1_epi64(pipeline::kHalfPixel - reach)), 8),
        _mm512_set1_epi64(size - 1));
    return Centres{first, last};
  };
  const __m512i notProjected = _mm512_set1_epi64(static_cast<std::int64_t>(pipeline::kNotProjected.X));
  for (int half = 0; half < 2; ++half) {
    // X sign-extended from the low half, Y from the high half; a vertex outside the view volume has
    // X = kNotProjected.X and leaves the decision to the setup.
    __m512i X[3], Y[3];
    __mmask8 projected = 0xFF;
    for (int k = 0; k < 3; ++k) {
      X[k] = _mm512_srai_epi64(_mm512_slli_epi64(XY[half][k], 32), 32);
      Y[k] = _mm512_srai_epi64(XY[half][k], 32);
      projected &= _mm512_cmpneq_epi64_mask(X[k], notProjected);
    }
    candidate &= static_cast<__mmask16>(half == 0 ? (projected | 0xFF00) : (projected << 8 | 0x00FF));
    // Twice the snapped area, (bX − aX)(cY − aY) − (cX − aX)(bY − aY) (pipeline::snappedFacing); the
    // differences fit 32 bits (|X|, |Y| < 2^29), the products are taken on them in 64.
    const __m512i area2 = _mm512_sub_epi64(_mm512_mul_epi32(_mm512_sub_epi64(X[1], X[0]), _mm512_sub_epi64(Y[2], Y[0])),
                                           _mm512_mul_epi32(_mm512_sub_epi64(X[2], X[0]), _mm512_sub_epi64(Y[1], Y[0])));
    const int shift = 8 * half;
    zero |= static_cast<__mmask16>(_mm512_cmpeq_epi64_mask(area2, _mm512_setzero_si512()) << shift);
    positive |= static_cast<__mmask16>(_mm512_cmpgt_epi64_mask(area2, _mm512_setzero_si512()) << shift);
    negative |= static_cast<__mmask16>(_mm512_cmplt_epi64_mask(area2, _mm512_setzero_si512()) << shift);
    const Centres cx = centres(X, width), cy = centres(Y, height);
    __mmask8 none = _mm512_cmpgt_epi64_mask(cx.first, cx.last) | _mm512_cmpgt_epi64_mask(cy.first, cy.last);
    // At most 2 × 2 centres in the box (dropKind): covered where, at one of them, every edge function (the
    // vertices ordered to a positive area) exceeds its top-left bias. The four points are the box's corners
    // (the same point twice in a box one centre wide).
    const __m512i one = _mm512_set1_epi64(1);
    const __mmask8 small = _mm512_cmple_epi64_mask(_mm512_sub_epi64(cx.last, cx.first), one) &
                           _mm512_cmple_epi64_mask(_mm512_sub_epi64(cy.last, cy.first), one) & ~none;
    if (reach == 0 && small) {
      const __mmask8 flip = _mm512_cmplt_epi64_mask(area2, _mm512_setzero_si512());
      const __m512i PX[3] = {X[0], _mm512_mask_blend_epi64(flip, X[1], X[2]), _mm512_mask_blend_epi64(flip, X[2], X[1])};
      const __m512i PY[3] = {Y[0], _mm512_mask_blend_epi64(flip, Y[1], Y[2]), _mm512_mask_blend_epi64(flip, Y[2], Y[1])};
      const __m512i half = _mm512_set1_epi64(pipeline::kHalfPixel);
      const __m512i CX[2] = {_mm512_add_epi64(_mm512_slli_epi64(cx.first, 8), half),
                             _mm512_add_epi64(_mm512_slli_epi64(cx.last, 8), half)};
      const __m512i CY[2] = {_mm512_add_epi64(_mm512_slli_epi64(cy.first, 8), half),
                             _mm512_add_epi64(_mm512_slli_epi64(cy.last, 8), half)};
      __mmask8 inside[4] = {small, small, small, small};  // per corner: all edges so far
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const __m512i dX = _mm512_sub_epi64(PX[j], PX[i]), dY = _mm512_sub_epi64(PY[j], PY[i]);
        // raster::tiled::topLeftBias: −1 where dY < 0 or (dY = 0 and dX > 0), else 0.
        const __mmask8 topLeft = _mm512_cmplt_epi64_mask(dY, _mm512_setzero_si512()) |
                                 (_mm512_cmpeq_epi64_mask(dY, _mm512_setzero_si512()) &
                                  _mm512_cmpgt_epi64_mask(dX, _mm512_setzero_si512()));
        const __m512i bias = _mm512_maskz_mov_epi64(topLeft, _mm512_set1_epi64(-1));
        // E = dX·(Y − Y_i) − dY·(X − X_i): the factors fit 32 bits (|dX|, |dY| < 2^30; the centres lie in
        // the box of the vertices), the products are taken in 64.
        for (int k = 0; k < 4; ++k) {
          const __m512i e = _mm512_sub_epi64(_mm512_mul_epi32(dX, _mm512_sub_epi64(CY[k >> 1], PY[i])),
                                             _mm512_mul_epi32(dY, _mm512_sub_epi64(CX[k & 1], PX[i])));
          inside[k] &= _mm512_cmpgt_epi64_mask(e, bias);
        }
      }
      none |= small & ~(inside[0] | inside[1] | inside[2] | inside[3]);
    }
    noCentre |= static_cast<__mmask16>(none << shift);
  }
  // Raster y is down: a negative area is a front face (+1), a positive one a back face (−1).
  const __mmask16 culledFacing = cull == CullMode::Back ? positive : cull == CullMode::Front ? negative : 0;
  const __mmask16 degenerate = candidate & zero, culled = candidate & culledFacing;
  const __mmask16 empty = candidate & noCentre & ~zero & ~culledFacing;
  d.mask = static_cast<std::uint32_t>(degenerate | culled | empty);
  d.degenerate = __builtin_popcount(degenerate);
  d.culled = __builtin_popcount(culled);
  d.noCentre = __builtin_popcount(empty);
  return d;
}
#endif

}  // namespace

DroppedTriangles droppedTriangles16(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                    CullMode cull, int width, int height, int reach) {
#if defined(__AVX512F__)
  return droppedTriangles16Avx512(indices, screen, cull, width, height, reach);
#else
  return droppedTriangles16Reference(indices, screen, cull, width, height, reach);
#endif
}


}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
