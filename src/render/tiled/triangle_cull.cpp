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

// Three pixels (1/256 pixel): the extent below which a triangle's covered centres are looked for in the first
// look. With every difference of its coordinates below 2^10, its edge functions at the centres of its box
// fit 32 bits (the AVX2 path's lanes).
constexpr std::int32_t kSmallExtent = 3 * static_cast<std::int32_t>(pipeline::kSubpixelScale);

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
  // A small triangle (its vertices less than kSmallExtent apart in x and in y: a dense mesh's subpixel
  // triangles) with at most 2 × 2 pixel centres in its box: the only pixels it can cover, each decided by
  // the raster record's own edge functions and top-left rule (raster::tiled::EdgeRanges at one point).
  if (reach == 0 && box.maxX - box.minX <= 1 && box.maxY - box.minY <= 1 &&
      std::max({a.X, b.X, c.X}) - std::min({a.X, b.X, c.X}) < kSmallExtent &&
      std::max({a.Y, b.Y, c.Y}) - std::min({a.Y, b.Y, c.Y}) < kSmallExtent) {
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
// without AVX-512 or AVX2.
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

// The vector paths' decision from their masks of 16 triangles (bit l: triangle l): the candidates (every
// vertex projected and in range), zero, positive and negative snapped area, and no pixel centre covered.
[[maybe_unused]] DroppedTriangles dropDecision(std::uint32_t candidate, std::uint32_t zero, std::uint32_t positive,
                                               std::uint32_t negative, std::uint32_t noCentre, CullMode cull) {
  // Raster y is down: a negative area is a front face (+1), a positive one a back face (−1).
  const std::uint32_t culledFacing = cull == CullMode::Back ? positive : cull == CullMode::Front ? negative : 0;
  const std::uint32_t degenerate = candidate & zero, culled = candidate & culledFacing;
  const std::uint32_t empty = candidate & noCentre & ~zero & ~culledFacing;
  DroppedTriangles d;
  d.mask = degenerate | culled | empty;
  d.degenerate = __builtin_popcount(degenerate);
  d.culled = __builtin_popcount(culled);
  d.noCentre = __builtin_popcount(empty);
  return d;
}

#if defined(__AVX512F__)
// Sixteen at once: the vertices' positions by 64-bit gathers, the snapped areas, the bounding boxes' pixel
// centres and the small triangles' edge functions at those centres on 8 lanes of int64 per half. One
// function: its registers (the gathered positions) are used by every step.
DroppedTriangles droppedTriangles16Avx512(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                          CullMode cull, int width, int height, int reach) {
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
    __mmask8 narrow;  // the vertices less than kSmallExtent apart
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
    return Centres{first, last,
                   _mm512_cmplt_epi64_mask(_mm512_sub_epi64(hi, lo), _mm512_set1_epi64(kSmallExtent))};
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
    // A small triangle with at most 2 × 2 centres in its box (dropKind): covered where, at one of them,
    // every edge function (the vertices ordered to a positive area) exceeds its top-left bias. The four points are the box's corners
    // (the same point twice in a box one centre wide).
    const __m512i one = _mm512_set1_epi64(1);
    const __mmask8 small = _mm512_cmple_epi64_mask(_mm512_sub_epi64(cx.last, cx.first), one) &
                           _mm512_cmple_epi64_mask(_mm512_sub_epi64(cy.last, cy.first), one) & cx.narrow &
                           cy.narrow & ~none;
    if (reach == 0 && small) {
      const __mmask8 flip = _mm512_cmplt_epi64_mask(area2, _mm512_setzero_si512());
      const __m512i PX[3] = {X[0], _mm512_mask_blend_epi64(flip, X[1], X[2]), _mm512_mask_blend_epi64(flip, X[2], X[1])};
      const __m512i PY[3] = {Y[0], _mm512_mask_blend_epi64(flip, Y[1], Y[2]), _mm512_mask_blend_epi64(flip, Y[2], Y[1])};
      const __m512i halfPixel = _mm512_set1_epi64(pipeline::kHalfPixel);
      const __m512i CX[2] = {_mm512_add_epi64(_mm512_slli_epi64(cx.first, 8), halfPixel),
                             _mm512_add_epi64(_mm512_slli_epi64(cx.last, 8), halfPixel)};
      const __m512i CY[2] = {_mm512_add_epi64(_mm512_slli_epi64(cy.first, 8), halfPixel),
                             _mm512_add_epi64(_mm512_slli_epi64(cy.last, 8), halfPixel)};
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
  return dropDecision(candidate, zero, positive, negative, noCentre, cull);
}
#elif defined(__AVX2__)
// Sixteen as two halves of eight on AVX2's 32-bit lanes: the bounding boxes' pixel centres in 32 bits
// (|X|, |Y| < 2^29), the snapped areas' products in 64 (the even and the odd lanes apart), and the edge
// functions of the small boxes in 32 (their vertices lie within three pixels of each other: every
// difference is below 2^10, every product below 2^20).
DroppedTriangles droppedTriangles16Avx2(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                        CullMode cull, int width, int height, int reach) {
  static_assert(sizeof(pipeline::ScreenPosition) == 16 && offsetof(pipeline::ScreenPosition, X) == 0 &&
                offsetof(pipeline::ScreenPosition, Y) == 4);
  // Indices past the end are left to the setup; their lanes read position 0.
  if (screen.empty()) return droppedTriangles16Reference(indices, screen, cull, width, height, reach);
  // As the AVX-512 path: indices at or past 2^30 too.
  const std::uint32_t limit = static_cast<std::uint32_t>(std::min<std::size_t>(screen.size(), 1u << 30));
  const __m256i zero32 = _mm256_setzero_si256();
  const __m256i notProjected = _mm256_set1_epi32(pipeline::kNotProjected.X);
  std::uint32_t candidate = 0, zero = 0, positive = 0, negative = 0, noCentre = 0;
  auto bits = [](__m256i m) { return static_cast<std::uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(m))); };
  // 64-bit masks of the even triangles (0, 2, 4, 6: lane k of `even` is triangle 2k) and of the odd ones
  // as one 32-bit lane mask in triangle order: each triangle's 32-bit lane taken from its own register.
  auto interleave = [](__m256i even, __m256i odd) { return _mm256_blend_epi32(even, odd, 0xAA); };
  for (int half = 0; half < 2; ++half) {
    // The positions by scalar loads (AVX2's gathers were slower here than the loads they replace), an index
    // past the end reading position 0 and marked invalid.
    const std::uint32_t* triangle = indices + 24 * half;
    alignas(32) std::int32_t x[3][8], y[3][8], valid[3][8];
    for (int l = 0; l < 8; ++l)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = triangle[3 * l + k];
        const bool in = i < limit;
        const pipeline::ScreenPosition& p = screen[in ? i : 0];
        x[k][l] = p.X;
        y[k][l] = p.Y;
        valid[k][l] = in ? -1 : 0;
      }
    __m256i X[3], Y[3], ok = _mm256_set1_epi32(-1);
    for (int k = 0; k < 3; ++k) {
      X[k] = _mm256_load_si256(reinterpret_cast<const __m256i*>(x[k]));
      Y[k] = _mm256_load_si256(reinterpret_cast<const __m256i*>(y[k]));
      // A vertex outside the view volume has X = kNotProjected.X and leaves the decision to the setup.
      ok = _mm256_andnot_si256(_mm256_cmpeq_epi32(X[k], notProjected),
                               _mm256_and_si256(ok, _mm256_load_si256(reinterpret_cast<const __m256i*>(valid[k]))));
    }
    const int shift = 8 * half;
    candidate |= bits(ok) << shift;
    // Twice the snapped area, (bX − aX)(cY − aY) − (cX − aX)(bY − aY) (pipeline::snappedFacing): the
    // differences fit 32 bits, the products are taken in 64 on the even lanes, then on the odd ones.
    const __m256i dX1 = _mm256_sub_epi32(X[1], X[0]), dY2 = _mm256_sub_epi32(Y[2], Y[0]);
    const __m256i dX2 = _mm256_sub_epi32(X[2], X[0]), dY1 = _mm256_sub_epi32(Y[1], Y[0]);
    auto area = [&](int odd) {
      auto lanes = [odd](__m256i v) { return odd ? _mm256_srli_epi64(v, 32) : v; };
      return _mm256_sub_epi64(_mm256_mul_epi32(lanes(dX1), lanes(dY2)), _mm256_mul_epi32(lanes(dX2), lanes(dY1)));
    };
    const __m256i areaEven = area(0), areaOdd = area(1), zero64 = _mm256_setzero_si256();
    const __m256i negativeArea = interleave(_mm256_cmpgt_epi64(zero64, areaEven), _mm256_cmpgt_epi64(zero64, areaOdd));
    zero |= bits(interleave(_mm256_cmpeq_epi64(areaEven, zero64), _mm256_cmpeq_epi64(areaOdd, zero64))) << shift;
    positive |= bits(interleave(_mm256_cmpgt_epi64(areaEven, zero64), _mm256_cmpgt_epi64(areaOdd, zero64))) << shift;
    negative |= bits(negativeArea) << shift;
    // raster::tiled::centreBounds, as the AVX-512 path computes it, in 32 bits.
    auto first = [reach](const __m256i* V) {
      const __m256i lo = _mm256_min_epi32(V[0], _mm256_min_epi32(V[1], V[2]));
      return _mm256_max_epi32(
          _mm256_srai_epi32(_mm256_add_epi32(lo, _mm256_set1_epi32(255 - static_cast<int>(pipeline::kHalfPixel) - reach)), 8),
          _mm256_setzero_si256());
    };
    auto last = [reach](const __m256i* V, int size) {
      const __m256i hi = _mm256_max_epi32(V[0], _mm256_max_epi32(V[1], V[2]));
      return _mm256_min_epi32(
          _mm256_srai_epi32(_mm256_sub_epi32(hi, _mm256_set1_epi32(static_cast<int>(pipeline::kHalfPixel) - reach)), 8),
          _mm256_set1_epi32(size - 1));
    };
    const __m256i fx = first(X), lx = last(X, width), fy = first(Y), ly = last(Y, height);
    auto narrow = [](const __m256i* V) {
      const __m256i extent = _mm256_sub_epi32(_mm256_max_epi32(V[0], _mm256_max_epi32(V[1], V[2])),
                                              _mm256_min_epi32(V[0], _mm256_min_epi32(V[1], V[2])));
      return _mm256_cmpgt_epi32(_mm256_set1_epi32(kSmallExtent), extent);
    };
    __m256i none = _mm256_or_si256(_mm256_cmpgt_epi32(fx, lx), _mm256_cmpgt_epi32(fy, ly));
    // A small triangle with at most 2 × 2 centres in its box (dropKind): covered where, at one of the box's
    // corners, every edge function (the vertices ordered to a positive area) exceeds its top-left bias.
    const __m256i small = _mm256_andnot_si256(
        none, _mm256_and_si256(_mm256_and_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(2), _mm256_sub_epi32(lx, fx)),
                                                _mm256_cmpgt_epi32(_mm256_set1_epi32(2), _mm256_sub_epi32(ly, fy))),
                               _mm256_and_si256(narrow(X), narrow(Y))));
    if (reach == 0 && bits(small)) {
      const __m256i& flip = negativeArea;
      const __m256i PX[3] = {X[0], _mm256_blendv_epi8(X[1], X[2], flip), _mm256_blendv_epi8(X[2], X[1], flip)};
      const __m256i PY[3] = {Y[0], _mm256_blendv_epi8(Y[1], Y[2], flip), _mm256_blendv_epi8(Y[2], Y[1], flip)};
      const __m256i halfPixel = _mm256_set1_epi32(static_cast<int>(pipeline::kHalfPixel));
      const __m256i CX[2] = {_mm256_add_epi32(_mm256_slli_epi32(fx, 8), halfPixel),
                             _mm256_add_epi32(_mm256_slli_epi32(lx, 8), halfPixel)};
      const __m256i CY[2] = {_mm256_add_epi32(_mm256_slli_epi32(fy, 8), halfPixel),
                             _mm256_add_epi32(_mm256_slli_epi32(ly, 8), halfPixel)};
      __m256i inside[4] = {small, small, small, small};
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const __m256i dX = _mm256_sub_epi32(PX[j], PX[i]), dY = _mm256_sub_epi32(PY[j], PY[i]);
        // raster::tiled::topLeftBias: −1 where dY < 0 or (dY = 0 and dX > 0), else 0 — the mask itself.
        const __m256i bias = _mm256_or_si256(_mm256_cmpgt_epi32(zero32, dY),
                                             _mm256_and_si256(_mm256_cmpeq_epi32(dY, zero32), _mm256_cmpgt_epi32(dX, zero32)));
        for (int k = 0; k < 4; ++k) {
          const __m256i e = _mm256_sub_epi32(_mm256_mullo_epi32(dX, _mm256_sub_epi32(CY[k >> 1], PY[i])),
                                             _mm256_mullo_epi32(dY, _mm256_sub_epi32(CX[k & 1], PX[i])));
          inside[k] = _mm256_and_si256(inside[k], _mm256_cmpgt_epi32(e, bias));
        }
      }
      const __m256i any = _mm256_or_si256(_mm256_or_si256(inside[0], inside[1]), _mm256_or_si256(inside[2], inside[3]));
      none = _mm256_or_si256(none, _mm256_andnot_si256(any, small));
    }
    noCentre |= bits(none) << shift;
  }
  return dropDecision(candidate, zero, positive, negative, noCentre, cull);
}
#endif

}  // namespace

DroppedTriangles droppedTriangles16(const std::uint32_t* indices, std::span<const pipeline::ScreenPosition> screen,
                                    CullMode cull, int width, int height, int reach) {
#if defined(__AVX512F__)
  return droppedTriangles16Avx512(indices, screen, cull, width, height, reach);
#elif defined(__AVX2__)
  return droppedTriangles16Avx2(indices, screen, cull, width, height, reach);
#else
  return droppedTriangles16Reference(indices, screen, cull, width, height, reach);
#endif
}


}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
