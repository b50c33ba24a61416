// The tiled rasterizer's coverage and depth: half-space (edge-function) rasterization of one triangle into
// one 64×64 tile, hierarchically: the tile, then 8×8 blocks (trivially rejected, trivially accepted, or
// tested per pixel), after Pineda 1988 and the two-level scheme of Mesa llvmpipe (lp_rast_tri.c).
//
// Coverage is decided on exactly the same integers as the scanline reference (pipeline/viewport.h: 1/256
// pixel, pixel centres at +128) with the same top-left rule, so both rasterizers draw exactly the same
// pixels; tests/kernels/test_tiled_kernels.cpp holds that on random triangles. Edge functions are evaluated in int64:
// with window coordinates bounded as pipeline/viewport.h does (|X|, |Y| <= 2^29) an edge's deltas are below
// 2^30 and a product of two below 2^61 (EdgeRanges' differences of two products included: 2^62).
//
// The tile keeps a visibility buffer: per pixel the nearest depth so far and the id of the triangle that
// wrote it. Shading happens afterwards, once per visible pixel (render/tiled/tile_shading.h).
//
// Multisampling (render.samples > 1, raster/sample_pattern.h) keeps one visibility buffer per sample: a
// triangle is rasterized into each with the edge functions and the depth taken at that sample's position
// instead of the pixel centre (offsets of 16/256 pixel: the same exact integers). Where a test is about a
// triangle's reach rather than one sample — its box, a rectangle covered or missed — `reach` (1/256 pixel,
// raster::sampleReach) widens the pixel centres to every point a sample can lie at; 0 is the centre alone.
#pragma once

#include "core/fast_path.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <span>

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

#include "pipeline/viewport.h"
#include "raster/sample_pattern.h"

namespace phong::raster::tiled {

inline constexpr int kTileSize = 64;
inline constexpr int kBlockSize = 8;
inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

struct TileBuffers {
  float depth[kTileSize * kTileSize];
  std::uint32_t id[kTileSize * kTileSize];
  std::uint32_t padding[8];  // a row's 8 lanes read and written back whole may reach past the last row

  void clear() { clear(0, kTileSize, 0, kTileSize); }
  // Clears the rectangle [x0, x1) × [y0, y1) of the tile (tile coordinates).
  void clear(int x0, int x1, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      std::fill(&depth[y * kTileSize + x0], &depth[y * kTileSize + x1], 1.0f);  // the far plane: glClearDepth(1)
      std::fill(&id[y * kTileSize + x0], &id[y * kTileSize + x1], kNoTriangle);
    }
  }
};

// One cache line per triangle: the setup writes one per visible triangle and every tile it touches reads
// it back, so its size is memory traffic (the edge functions are derived from the vertices per tile).
struct alignas(64) RasterTriangle {
  std::int32_t minX, minY, maxX, maxY;  // the pixels whose centres can be covered, clamped to the image
  // The snapped vertices (1/256 pixel; |X|, |Y| < 2^29, pipeline/viewport.h), ordered so that twice the
  // area is > 0: edge i runs from vertex i to vertex i+1 with the interior on its positive side.
  std::int32_t X[3], Y[3];
  float xRef, yRef;                     // pixels: the depth plane's origin
  float z, dzdx, dzdy;                  // window depth at (xRef, yRef) and its gradient per pixel
};
static_assert(sizeof(RasterTriangle) == 64);

// The pixels whose centres a box of window positions [minX, maxX] × [minY, maxY] (1/256 pixel) contains,
// clamped to the image: none when minX > maxX or minY > maxY. Pixel x has its centre at 256x + 128: the
// first centre at or right of X is ceil((X − 128)/256), the last at or left of it floor((X − 128)/256).
struct PixelBounds {
  int minX, minY, maxX, maxY;
  bool empty() const { return minX > maxX || minY > maxY; }
};
inline PixelBounds centreBounds(std::int64_t minX, std::int64_t maxX, std::int64_t minY, std::int64_t maxY,
                                int width, int height) {
  using pipeline::kHalfPixel;
  using pipeline::kSubpixelScale;
  auto firstCentre = [](std::int64_t X) {
    const std::int64_t n = X - kHalfPixel;
    return n >= 0 ? (n + kSubpixelScale - 1) / kSubpixelScale : -((-n) / kSubpixelScale);
  };
  auto lastCentre = [](std::int64_t X) {
    const std::int64_t n = X - kHalfPixel;
    return n >= 0 ? n / kSubpixelScale : -((-n + kSubpixelScale - 1) / kSubpixelScale);
  };
  return {static_cast<int>(std::max<std::int64_t>(firstCentre(minX), 0)),
          static_cast<int>(std::max<std::int64_t>(firstCentre(minY), 0)),
          static_cast<int>(std::min<std::int64_t>(lastCentre(maxX), width - 1)),
          static_cast<int>(std::min<std::int64_t>(lastCentre(maxY), height - 1))};
}

// The coverage part of the raster record of triangle (a, b, c), of any winding: the box and the vertices in
// the order that makes the interior the positive side of every edge. Returns false when no pixel centre of
// the image can be covered (zero area, or a bounding box between pixel centres or outside the image). The
// depth plane is left to setDepthPlane (or to a caller that computes it with other planes: attribute_planes.h).
inline bool setupRasterCoverage(const pipeline::ScreenVertex& a, const pipeline::ScreenVertex& b,
                                const pipeline::ScreenVertex& c, int width, int height, RasterTriangle& t,
                                int reach = 0) {
  const pipeline::ScreenVertex* v[3] = {&a, &b, &c};
  const std::int64_t area2 = (b.X - a.X) * (c.Y - a.Y) - (c.X - a.X) * (b.Y - a.Y);
  if (area2 == 0) return false;
  if (area2 < 0) std::swap(v[1], v[2]);  // the interior is on the positive side of every edge
  std::int64_t X[3], Y[3];
  for (int i = 0; i < 3; ++i) {
    X[i] = v[i]->X;
    Y[i] = v[i]->Y;
  }
  const PixelBounds box = centreBounds(std::min({X[0], X[1], X[2]}) - reach, std::max({X[0], X[1], X[2]}) + reach,
                                       std::min({Y[0], Y[1], Y[2]}) - reach, std::max({Y[0], Y[1], Y[2]}) + reach,
                                       width, height);
  t.minX = box.minX;
  t.minY = box.minY;
  t.maxX = box.maxX;
  t.maxY = box.maxY;
  if (box.empty()) return false;
  for (int i = 0; i < 3; ++i) {
    t.X[i] = static_cast<std::int32_t>(X[i]);
    t.Y[i] = static_cast<std::int32_t>(Y[i]);
  }
  return true;
}

// Planes through three snapped vertices: the edge vectors from vertex 0 and the inverse of the determinant,
// in double (a plane is evaluated hundreds of pixels from its vertex), once for all of a triangle's planes.
struct PlaneSetup {
  double ax, ay, bx, by, invDet;
  PlaneSetup(const pipeline::ScreenVertex& s0, const pipeline::ScreenVertex& s1, const pipeline::ScreenVertex& s2) {
    ax = static_cast<double>(s1.x) - s0.x;
    ay = static_cast<double>(s1.y) - s0.y;
    bx = static_cast<double>(s2.x) - s0.x;
    by = static_cast<double>(s2.y) - s0.y;
    invDet = 1.0 / (ax * by - bx * ay);
  }
  // The plane of values f0, f1, f2 at the vertices: out = {f0, d/dx, d/dy}.
  void plane(float f0, float f1, float f2, float* out) const {
    const double d1 = static_cast<double>(f1) - f0, d2 = static_cast<double>(f2) - f0;
    out[0] = f0;
    out[1] = static_cast<float>((d1 * by - d2 * ay) * invDet);
    out[2] = static_cast<float>((d2 * ax - d1 * bx) * invDet);
  }
};

// The depth plane through the three snapped vertices (window depth is affine in screen space), from vertex a.
inline void setDepthPlane(const pipeline::ScreenVertex& a, const pipeline::ScreenVertex& b,
                          const pipeline::ScreenVertex& c, RasterTriangle& t) {
  float plane[3];
  PlaneSetup(a, b, c).plane(a.z, b.z, c.z, plane);
  t.xRef = a.x;
  t.yRef = a.y;
  t.z = plane[0];
  t.dzdx = plane[1];
  t.dzdy = plane[2];
}

// The whole raster record: setupRasterCoverage, then setDepthPlane.
inline bool setupRasterTriangle(const pipeline::ScreenVertex& a, const pipeline::ScreenVertex& b,
                                const pipeline::ScreenVertex& c, int width, int height, RasterTriangle& t) {
  if (!setupRasterCoverage(a, b, c, width, height, t)) return false;
  setDepthPlane(a, b, c, t);
  return true;
}

// The top-left rule for edge (dX, dY) of a triangle whose interior is on the positive side: a pixel centre is
// inside when E > bias, so one exactly on the edge (E = 0) only for a top or left edge, in raster space with
// y down: dY < 0, or dY = 0 with dX > 0.
inline std::int64_t topLeftBias(std::int64_t dX, std::int64_t dY) { return (dY < 0 || (dY == 0 && dX > 0)) ? -1 : 0; }

// The edge functions of a raster record, from which every coverage decision is taken: edge i runs from
// vertex i to vertex i+1, E_i(X, Y) = dX_i·(Y − Y_i) − dY_i·(X − X_i) is 0 on it and positive inside, and a
// pixel centre is covered where E_i > bias_i for all three (topLeftBias).
struct EdgeFunctions {
  std::int64_t dX[3], dY[3], bias[3];
  explicit EdgeFunctions(const RasterTriangle& t) {
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      dX[i] = std::int64_t{t.X[j]} - t.X[i];
      dY[i] = std::int64_t{t.Y[j]} - t.Y[i];
      bias[i] = topLeftBias(dX[i], dY[i]);
    }
  }
};

// The range of each edge function of `t` over the pixel centres of the rectangle [x0, x1] × [y0, y1]
// (image pixels), widened by `reach` on every side, from its four corners (the functions are affine),
// against the top-left rule's bias: covered where E > bias, as rasterizeInTile decides.
struct EdgeRanges {
  std::int64_t lo[3], hi[3], bias[3];
  EdgeRanges(const RasterTriangle& t, int x0, int y0, int x1, int y1, int reach = 0) {
    using pipeline::kHalfPixel;
    using pipeline::kSubpixelScale;
    const std::int64_t X0 = std::int64_t{x0} * kSubpixelScale + kHalfPixel - reach;
    const std::int64_t X1 = std::int64_t{x1} * kSubpixelScale + kHalfPixel + reach;
    const std::int64_t Y0 = std::int64_t{y0} * kSubpixelScale + kHalfPixel - reach;
    const std::int64_t Y1 = std::int64_t{y1} * kSubpixelScale + kHalfPixel + reach;
    const EdgeFunctions edges(t);
    for (int i = 0; i < 3; ++i) {
      const std::int64_t dX = edges.dX[i], dY = edges.dY[i];
      bias[i] = edges.bias[i];
      const std::int64_t a = dX * (Y0 - t.Y[i]), b = dX * (Y1 - t.Y[i]), c = dY * (X0 - t.X[i]), d = dY * (X1 - t.X[i]);
      lo[i] = std::min(a, b) - std::max(c, d);
      hi[i] = std::max(a, b) - std::min(c, d);
    }
  }
  bool coversAll() const { return lo[0] > bias[0] && lo[1] > bias[1] && lo[2] > bias[2]; }
  bool coversNone() const { return hi[0] <= bias[0] || hi[1] <= bias[1] || hi[2] <= bias[2]; }
};

// Whether `t` covers no pixel centre (no sample, within `reach`) of the rectangle [x0, x1] × [y0, y1]
// (image pixels): the binning leaves such tiles out (a large triangle's bounding box touches many tiles it
// does not cover).
inline bool missesRectangle(const RasterTriangle& t, int x0, int y0, int x1, int y1, int reach = 0) {
  return x1 < t.minX || x0 > t.maxX || y1 < t.minY || y0 > t.maxY ||
         EdgeRanges(t, x0, y0, x1, y1, reach).coversNone();
}

// Whether rasterizeInTile(t, …) into a freshly cleared tile would cover and write every pixel of the
// rectangle [x0, x1] × [y0, y1] (image pixels): every centre inside by the same edge functions and top-left
// rule, and the depth test LESS against the cleared depth 1 passing everywhere. Then a tile with this one
// triangle needs no rasterization: every pixel shows it. The depth plane is affine too: its corner values
// are taken in double with a margin far above the float rounding of rasterizeInTile's z (a few units of
// 2^-24 of its terms' magnitudes). With `reach`, every sample of every pixel.
inline bool coversRectangle(const RasterTriangle& t, int x0, int y0, int x1, int y1, int reach = 0) {
  if (x0 < t.minX || x1 > t.maxX || y0 < t.minY || y1 > t.maxY) return false;
  if (!EdgeRanges(t, x0, y0, x1, y1, reach).coversAll()) return false;
  const double r = static_cast<double>(reach) / pipeline::kSubpixelScale;
  const double cx[2] = {x0 + 0.5 - r, x1 + 0.5 + r}, cy[2] = {y0 + 0.5 - r, y1 + 0.5 + r};
  // The largest z and the largest sum of its terms' magnitudes over the rectangle are at corners.
  double zMax = -1.0, magnitude = 0.0;
  for (double px : cx)
    for (double py : cy) {
      const double dx = px - t.xRef, dy = py - t.yRef;
      const double z = t.z + t.dzdx * dx + t.dzdy * dy;
      if (!std::isfinite(z)) return false;
      zMax = std::max(zMax, z);
      magnitude = std::max(magnitude, std::abs(double{t.z}) + std::abs(t.dzdx * dx) + std::abs(t.dzdy * dy));
    }
  return zMax + magnitude * 0x1p-20 < 1.0;
}

// rasterizeInTile's rows: one row of up to 8 pixels of a triangle in a tile, the coverage as a bit mask (a
// branch-free loop the compiler vectorizes), then the depth test LESS for the covered pixels only, writing
// depth and id where it passes.
class TileRowRasterizer {
 public:
  // (sx, sy): where the samples lie in their pixels, in pixels from the pixel's top-left corner (0.5 for
  // the centre).
  TileRowRasterizer(const RasterTriangle& t, std::uint32_t id, int tx, int ty, const std::int64_t* stepX,
                    const std::int64_t* bias, TileBuffers& tile, float sx = 0.5f, float sy = 0.5f)
      : t_(t), id_(id), tx_(tx), ty_(ty), sx_(sx), sy_(sy), stepX_(stepX), bias_(bias), tile_(&tile) {
#if defined(__AVX512F__)
    // Eight 64-bit lanes: the three edges' values along the row and their comparison, as one mask.
    const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
    for (int i = 0; i < 3; ++i) {
      off_[i] = _mm512_mullo_epi64(lane, _mm512_set1_epi64(stepX[i]));
      biasV_[i] = _mm512_set1_epi64(bias[i]);
    }
#elif defined(__AVX2__)
    // Two registers of four 64-bit lanes per edge.
    for (int i = 0; i < 3; ++i) {
      const std::int64_t d = stepX[i];
      off_[i][0] = _mm256_set_epi64x(3 * d, 2 * d, d, 0);
      off_[i][1] = _mm256_set_epi64x(7 * d, 6 * d, 5 * d, 4 * d);
      biasV_[i] = _mm256_set1_epi64x(bias[i]);
    }
#endif
  }

  // The row of n pixels starting at (rx0, y), whose edge functions at its first centre are e; `all`: the
  // block test found every centre inside, only the depth test remains.
  [[gnu::always_inline]] void operator()(int rx0, int n, int y, const std::int64_t* e, bool all) {
    std::uint32_t bits = ~0u;
    if (!all) bits = coverage(e);
    bits &= (1u << n) - 1;
    covered += static_cast<std::uint32_t>(__builtin_popcount(bits));
    float* depthRow = &tile_->depth[(y - ty_) * kTileSize + (rx0 - tx_)];
    std::uint32_t* idRow = &tile_->id[(y - ty_) * kTileSize + (rx0 - tx_)];
    // (y + sy and rx0 + sx are exact: integers below 2^19 plus multiples of 1/16.)
    const float zRow = t_.z + t_.dzdy * (static_cast<float>(y) + sy_ - t_.yRef);
    const float xStart = static_cast<float>(rx0) + sx_ - t_.xRef;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    // The depth test of the row's covered pixels at once: masked loads, compares and stores.
    // z = zRow + dzdx·(xStart + k), rounded exactly as the scalar loop below (no fused multiply-add).
    const __m256 z = _mm256_add_ps(
        _mm256_set1_ps(zRow),
        _mm256_mul_ps(_mm256_set1_ps(t_.dzdx),
                      _mm256_add_ps(_mm256_set1_ps(xStart), _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7))));
    const __mmask8 m = static_cast<__mmask8>(bits);
    const __m256 old = _mm256_mask_loadu_ps(_mm256_set1_ps(0.0f), m, depthRow);
    const __mmask8 pass = _mm256_mask_cmp_ps_mask(m, z, old, _CMP_LT_OQ);  // GL_LESS
    _mm256_mask_storeu_ps(depthRow, pass, z);
    _mm256_mask_storeu_epi32(idRow, pass, _mm256_set1_epi32(static_cast<int>(id_)));
    bits = 0;
#elif defined(__AVX2__) && defined(__FMA__)
    // The same with AVX2's masked moves. This target contracts the scalar loop's z to a fused multiply-add
    // (−mfma), and so does this: the same depths, the same bytes.
    const __m256 z = _mm256_fmadd_ps(_mm256_set1_ps(t_.dzdx),
                                     _mm256_add_ps(_mm256_set1_ps(xStart), _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7)),
                                     _mm256_set1_ps(zRow));
    // Masked stores are slow on AMD's cores (vmaskmovps: a third of the 4× torus's rasterization on Zen 3):
    // eight lanes are loaded, blended and stored back whole instead, which may reach 7 values past the
    // row (into the next row, or TileBuffers' padding), rewritten unchanged.
    const __m256i laneBit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    const __m256i m = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(bits)), laneBit), laneBit);
    const __m256 old = _mm256_loadu_ps(depthRow);
    const __m256 pass = _mm256_and_ps(_mm256_cmp_ps(z, old, _CMP_LT_OQ), _mm256_castsi256_ps(m));  // GL_LESS
    _mm256_storeu_ps(depthRow, _mm256_blendv_ps(old, z, pass));
    const __m256 oldIds = _mm256_loadu_ps(reinterpret_cast<const float*>(idRow));
    _mm256_storeu_ps(reinterpret_cast<float*>(idRow),
                     _mm256_blendv_ps(oldIds, _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int>(id_))), pass));
    bits = 0;
#endif
    for (; bits; bits &= bits - 1) {
      const int k = __builtin_ctz(bits);
      const float z = zRow + t_.dzdx * (xStart + static_cast<float>(k));
      if (z < depthRow[k]) {  // GL_LESS
        depthRow[k] = z;
        idRow[k] = id_;
      }
    }
  }

  // The rows that follow go into `tile`, with their samples at (sx, sy) (multisampling: the next sample).
  void retarget(TileBuffers& tile, float sx, float sy) {
    tile_ = &tile;
    sx_ = sx;
    sy_ = sy;
  }

  std::uint32_t covered = 0;  // pixels (samples) covered so far

 private:
  // Bit k: the centre k pixels right of the one whose edge functions are e is inside all three edges.
  [[gnu::always_inline]] std::uint32_t coverage(const std::int64_t* e) const {
#if defined(__AVX512F__)
    const __mmask8 m0 = _mm512_cmpgt_epi64_mask(_mm512_add_epi64(_mm512_set1_epi64(e[0]), off_[0]), biasV_[0]);
    const __mmask8 m1 = _mm512_cmpgt_epi64_mask(_mm512_add_epi64(_mm512_set1_epi64(e[1]), off_[1]), biasV_[1]);
    const __mmask8 m2 = _mm512_cmpgt_epi64_mask(_mm512_add_epi64(_mm512_set1_epi64(e[2]), off_[2]), biasV_[2]);
    return static_cast<std::uint32_t>(m0 & m1 & m2);
#elif defined(__AVX2__)
    __m256i lo = _mm256_set1_epi64x(-1), hi = lo;
    for (int i = 0; i < 3; ++i) {
      const __m256i ei = _mm256_set1_epi64x(e[i]);
      lo = _mm256_and_si256(lo, _mm256_cmpgt_epi64(_mm256_add_epi64(ei, off_[i][0]), biasV_[i]));
      hi = _mm256_and_si256(hi, _mm256_cmpgt_epi64(_mm256_add_epi64(ei, off_[i][1]), biasV_[i]));
    }
    return static_cast<std::uint32_t>(_mm256_movemask_pd(_mm256_castsi256_pd(lo)) |
                                      _mm256_movemask_pd(_mm256_castsi256_pd(hi)) << 4);
#else
    std::uint32_t bits = 0;
    for (int k = 0; k < kBlockSize; ++k)
      bits |= static_cast<std::uint32_t>((e[0] + k * stepX_[0] > bias_[0]) & (e[1] + k * stepX_[1] > bias_[1]) &
                                         (e[2] + k * stepX_[2] > bias_[2]))
              << k;
    return bits;
#endif
  }

  const RasterTriangle& t_;
  std::uint32_t id_;
  int tx_, ty_;
  float sx_, sy_;
  const std::int64_t* stepX_;
  const std::int64_t* bias_;
  TileBuffers* tile_;
#if defined(__AVX512F__)
  __m512i off_[3], biasV_[3];
#elif defined(__AVX2__)
  __m256i off_[3][2], biasV_[3];
#endif
};

namespace detail {

// The pixels [x0, x1] × [y0, y1] of the tile at (tx, ty) through `row`, the edge functions at the first
// one's sample being eOrigin: a small triangle's rectangle row by row, a larger one's 8×8 blocks
// rejected, accepted or tested per pixel.
[[gnu::always_inline]] inline void walkRectangle(TileRowRasterizer& row, int tx, int ty, int x0, int x1, int y0, int y1,
                                                 const std::int64_t* eOrigin, const std::int64_t* stepX,
                                                 const std::int64_t* stepY, const std::int64_t* bias) {
  // A small triangle (the common case in dense meshes): its rectangle row by row, no block hierarchy.
  if (x1 - x0 < kBlockSize && y1 - y0 < 2 * kBlockSize) {
    std::int64_t e[3] = {eOrigin[0], eOrigin[1], eOrigin[2]};
    for (int y = y0; y <= y1; ++y) {
      row(x0, x1 - x0 + 1, y, e, false);
      for (int i = 0; i < 3; ++i) e[i] += stepY[i];
    }
    return;
  }

  for (int by = y0 - ((y0 - ty) % kBlockSize); by <= y1; by += kBlockSize) {
    const int ry0 = std::max(by, y0), ry1 = std::min(by + kBlockSize - 1, y1);
    for (int bx = x0 - ((x0 - tx) % kBlockSize); bx <= x1; bx += kBlockSize) {
      const int rx0 = std::max(bx, x0), rx1 = std::min(bx + kBlockSize - 1, x1);
      // The block's corner pixel centres bound each edge function over the block (it is affine).
      bool reject = false, accept = true;
      std::int64_t eCorner[3];
      for (int i = 0; i < 3 && !reject; ++i) {
        eCorner[i] = eOrigin[i] + (rx0 - x0) * stepX[i] + (ry0 - y0) * stepY[i];
        const std::int64_t ex = (rx1 - rx0) * stepX[i], ey = (ry1 - ry0) * stepY[i];
        const std::int64_t lo = eCorner[i] + std::min<std::int64_t>(ex, 0) + std::min<std::int64_t>(ey, 0);
        const std::int64_t hi = eCorner[i] + std::max<std::int64_t>(ex, 0) + std::max<std::int64_t>(ey, 0);
        reject = hi <= bias[i];
        accept = accept && lo > bias[i];
      }
      if (reject) continue;

      // Each row of the block (blocks never cross the tile: rows of at most 8 pixels).
      std::int64_t e[3] = {eCorner[0], eCorner[1], eCorner[2]};
      for (int y = ry0; y <= ry1; ++y) {
        row(rx0, rx1 - rx0 + 1, y, e, accept);
        for (int i = 0; i < 3; ++i) e[i] += stepY[i];
      }
    }
  }
}

// Each edge function's change per pixel in x and in y.
inline void edgeSteps(const EdgeFunctions& edges, std::int64_t* stepX, std::int64_t* stepY) {
  for (int i = 0; i < 3; ++i) {
    stepX[i] = -edges.dY[i] * pipeline::kSubpixelScale;
    stepY[i] = edges.dX[i] * pipeline::kSubpixelScale;
  }
}

// Edge i's value at the point (X, Y) of the snapped raster space.
inline void edgesAt(const RasterTriangle& t, const EdgeFunctions& edges, std::int64_t X, std::int64_t Y,
                    std::int64_t* e) {
  for (int i = 0; i < 3; ++i) e[i] = edges.dX[i] * (Y - t.Y[i]) - edges.dY[i] * (X - t.X[i]);
}

}  // namespace detail

// Rasterizes `t` into the tile whose top-left pixel is (tx, ty): for each covered pixel, the depth test
// LESS against the tile's depth, then depth and `id` are written. Returns the number of covered pixels.
inline std::uint32_t rasterizeInTile(const RasterTriangle& t, std::uint32_t id, int tx, int ty, TileBuffers& tile) {
  using pipeline::kHalfPixel;
  using pipeline::kSubpixelScale;
  const int x0 = std::max(t.minX, tx), x1 = std::min(t.maxX, tx + kTileSize - 1);
  const int y0 = std::max(t.minY, ty), y1 = std::min(t.maxY, ty + kTileSize - 1);
  if (x0 > x1 || y0 > y1) return 0;

  // Edge i's value at the centre of pixel (x0, y0) and its steps per pixel in x and y.
  const EdgeFunctions edges(t);
  std::int64_t eOrigin[3], stepX[3], stepY[3];
  detail::edgeSteps(edges, stepX, stepY);
  detail::edgesAt(t, edges, std::int64_t{x0} * kSubpixelScale + kHalfPixel, std::int64_t{y0} * kSubpixelScale + kHalfPixel,
                  eOrigin);
  TileRowRasterizer row(t, id, tx, ty, stepX, edges.bias, tile);
  detail::walkRectangle(row, tx, ty, x0, x1, y0, y1, eOrigin, stepX, stepY, edges.bias);
  return row.covered;
}

// Multisampling: rasterizes `t` into each sample's buffers, planes[k] for pattern[k], the coverage and the
// depth taken at the sample's position in every pixel. The setup is shared; each sample walks only the
// pixels whose sample lies in the vertices' box (the record's box holds those of every sample). Returns
// the number of covered samples.
inline std::uint32_t rasterizeSamplesInTile(const RasterTriangle& t, std::uint32_t id, int tx, int ty,
                                            TileBuffers* const* planes, std::span<const SampleOffset> pattern) {
  using pipeline::kHalfPixel;
  using pipeline::kSubpixelScale;
  const int bx0 = std::max(t.minX, tx), bx1 = std::min(t.maxX, tx + kTileSize - 1);
  const int by0 = std::max(t.minY, ty), by1 = std::min(t.maxY, ty + kTileSize - 1);
  if (bx0 > bx1 || by0 > by1) return 0;
  const EdgeFunctions edges(t);
  std::int64_t stepX[3], stepY[3];
  detail::edgeSteps(edges, stepX, stepY);
  const std::int64_t minX = std::min({t.X[0], t.X[1], t.X[2]}), maxX = std::max({t.X[0], t.X[1], t.X[2]});
  const std::int64_t minY = std::min({t.Y[0], t.Y[1], t.Y[2]}), maxY = std::max({t.Y[0], t.Y[1], t.Y[2]});
  constexpr float kUnit = static_cast<float>(kSampleUnit) / kSubpixelScale;  // a pattern unit in pixels: 1/16
  TileRowRasterizer row(t, id, tx, ty, stepX, edges.bias, *planes[0]);
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    const std::int64_t ox = pattern[k].x * kSampleUnit, oy = pattern[k].y * kSampleUnit;
    const PixelBounds own = centreBounds(minX - ox, maxX - ox, minY - oy, maxY - oy, tx + kTileSize, ty + kTileSize);
    const int x0 = std::max(bx0, own.minX), x1 = std::min(bx1, own.maxX);
    const int y0 = std::max(by0, own.minY), y1 = std::min(by1, own.maxY);
    if (x0 > x1 || y0 > y1) continue;
    std::int64_t eOrigin[3];
    detail::edgesAt(t, edges, std::int64_t{x0} * kSubpixelScale + kHalfPixel + ox,
                    std::int64_t{y0} * kSubpixelScale + kHalfPixel + oy, eOrigin);
    row.retarget(*planes[k], 0.5f + pattern[k].x * kUnit, 0.5f + pattern[k].y * kUnit);
    detail::walkRectangle(row, tx, ty, x0, x1, y0, y1, eOrigin, stepX, stepY, edges.bias);
  }
  return row.covered;
}

}  // namespace phong::raster::tiled
