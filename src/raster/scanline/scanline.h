// The reference rasterizer: the scanline algorithm of the project's source text, done right.
//
// The text (Phong shading): sort the triangle's vertices A, B, C by y; before drawing row y, interpolate the
// attributes along the edges A–B and A–C at that row (the normals N_A-B and N_A-C), then across the span
// for each pixel (N_X). Below B the edge B–C takes the place of A–B. This file does exactly that, for every
// attribute (world position, normal, colour, depth), and adds what a teaching rasterizer usually misses:
//
// - Coverage is decided exactly, on the snapped fixed-point vertices (1/256 pixel, viewport.h): a pixel is
//   drawn when its centre (x + 0.5, y + 0.5) is inside the triangle, and a centre exactly on an edge follows
//   the top-left rule (Direct3D 10 / OpenGL's convention): on a left or a horizontal top edge it is drawn, on
//   a right or a bottom edge it is not. Each span end is an exact integer ceiling of the edge's crossing, so
//   two triangles sharing an edge split its pixels with no gap and no pixel drawn twice (the classic failure
//   of this method, tinyrenderer's issue #32, comes from rounding the crossings in floating point).
//   This is the same set of pixels an edge-function rasterizer with the same rule draws; a test holds that.
// - Perspective-correct interpolation (Heckbert and Moreton 1991): attribute/w and 1/w are interpolated
//   linearly in screen space and divided per pixel; `Interpolation::Screen` interpolates the attributes
//   themselves (Gouraud's and Phong's original 1971/1975 scheme). Depth (z/w) is linear in screen space and
//   is interpolated as is in both modes.
// - Only pixels inside the image are produced.
//
// The rasterizer knows nothing of lights: a Sink receives each covered pixel. It must provide
//   bool test(int x, int y, float z);                       // e.g. the depth test; false skips the pixel
//   void write(int x, int y, float z, const Varyings& v);   // interpolated attributes of the pixel
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>

#include "phong/scene.h"
#include "pipeline/vertex_stage.h"
#include "pipeline/viewport.h"

namespace phong::raster {

using pipeline::ScreenVertex;
using pipeline::Varyings;

// floor(a / b) and ceil(a / b) for b > 0 (C++ division truncates toward zero).
inline std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && (a < 0)); }
inline std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }

namespace detail {

// An edge from its upper vertex (smaller Y) to its lower one, with the interpolated quantities at both ends.
// In perspective mode the attributes are stored divided by w (q = v/w) with 1/w beside them; in screen mode
// q = v and the weight is 1.
struct Edge {
  std::int64_t X0, Y0, dX, dY;  // fixed point; dY > 0
  Varyings q0, q1;
  float w0, w1;                 // 1/w (or 1)
  float z0, z1;

  int from = 0, to = 0;          // the end vertices, 0 = A, 1 = B, 2 = C (for explaining a pixel)

  Edge(const ScreenVertex& top, const ScreenVertex& bottom, Interpolation mode, int from_, int to_)
      : X0(top.X), Y0(top.Y), dX(bottom.X - top.X), dY(bottom.Y - top.Y), z0(top.z), z1(bottom.z),
        from(from_), to(to_) {
    const bool perspective = mode == Interpolation::Perspective;
    w0 = perspective ? top.invW : 1.0f;
    w1 = perspective ? bottom.invW : 1.0f;
    q0 = top.v * w0;
    q1 = bottom.v * w1;
  }

  // The first sub-pixel x at or right of the edge's crossing of row centre Yc: ceil(X0 + (Yc−Y0)·dX/dY).
  std::int64_t crossingCeil(std::int64_t Yc) const { return X0 + ceilDiv((Yc - Y0) * dX, dY); }
};

// The interpolated quantities on one side of a span: the edge's values at the row (e.g. N_A-B).
struct SpanEnd {
  double x;     // pixels, where the edge crosses the row centre
  Varyings q;   // attribute (/w)
  float w;      // 1/w (or 1)
  float z;
};

inline SpanEnd atRow(const Edge& e, std::int64_t Yc) {
  const double t = static_cast<double>(Yc - e.Y0) / static_cast<double>(e.dY);
  const float tf = static_cast<float>(t);
  return {(static_cast<double>(e.X0) + t * static_cast<double>(e.dX)) / pipeline::kSubpixelScale,
          pipeline::lerp(e.q0, e.q1, tf), e.w0 + (e.w1 - e.w0) * tf, e.z0 + (e.z1 - e.z0) * tf};
}

}  // namespace detail

// The state of the walk at one pixel, for a sink that explains pixels (an optional `void span(const
// SpanState&)`, called before each write()).
struct SpanState {
  const ScreenVertex* sorted[3];  // A, B, C: the vertices sorted by y (then x)
  const detail::Edge* left;       // the span's edges at this row (A-B or B-C, and A-C)
  const detail::Edge* right;
  detail::SpanEnd l, r;           // their attributes at the row (N_A-B, N_A-C)
  double s;                       // the pixel's position across the span, in [0, 1]
  float w;                        // 1/w at the pixel (1 in screen mode)
};

namespace detail {

template <class Sink>
concept ExplainingSink = requires(Sink& sink, const SpanState& state) { sink.span(state); };

// Draws the rows whose centres lie in [Ytop, Ybottom) between a left and a right edge.
template <class Sink>
void drawSpans(const Edge& left, const Edge& right, std::int64_t Ytop, std::int64_t Ybottom, int width,
               int height, const ScreenVertex* const* sorted, Sink& sink) {
  using pipeline::kHalfPixel;
  using pipeline::kSubpixelScale;
  // Rows y with Ytop <= 256y + 128 < Ybottom: a horizontal top edge is inside, a bottom edge is not.
  const std::int64_t yBegin = std::max<std::int64_t>(ceilDiv(Ytop - kHalfPixel, kSubpixelScale), 0);
  const std::int64_t yEnd = std::min<std::int64_t>(ceilDiv(Ybottom - kHalfPixel, kSubpixelScale), height);
  for (std::int64_t y = yBegin; y < yEnd; ++y) {
    const std::int64_t Yc = y * kSubpixelScale + kHalfPixel;
    // Pixels x with left crossing <= 256x + 128 < right crossing: a centre on the left edge is drawn, one on
    // the right edge is not (the top-left rule).
    const std::int64_t xBegin =
        std::max<std::int64_t>(ceilDiv(left.crossingCeil(Yc) - kHalfPixel, kSubpixelScale), 0);
    const std::int64_t xEnd =
        std::min<std::int64_t>(ceilDiv(right.crossingCeil(Yc) - kHalfPixel, kSubpixelScale), width);
    if (xBegin >= xEnd) continue;

    // The attributes along the two edges at this row (the text's N_A-B and N_A-C) ...
    const SpanEnd l = atRow(left, Yc), r = atRow(right, Yc);
    const double spanWidth = r.x - l.x;
    for (std::int64_t x = xBegin; x < xEnd; ++x) {
      // ... and across the span at the pixel centre (the text's N_X).
      double s = spanWidth > 0.0 ? (static_cast<double>(x) + 0.5 - l.x) / spanWidth : 0.0;
      s = std::clamp(s, 0.0, 1.0);
      const float sf = static_cast<float>(s);
      const float z = l.z + (r.z - l.z) * sf;
      const int xi = static_cast<int>(x), yi = static_cast<int>(y);
      if (!sink.test(xi, yi, z)) continue;
      const float w = l.w + (r.w - l.w) * sf;
      if constexpr (ExplainingSink<Sink>) sink.span(SpanState{{sorted[0], sorted[1], sorted[2]}, &left, &right, l, r, s, w});
      sink.write(xi, yi, z, pipeline::lerp(l.q, r.q, sf) * (1.0f / w));
    }
  }
}

}  // namespace detail

// Rasterizes one triangle (any winding; culling is the caller's). Degenerate triangles draw nothing.
template <class Sink>
void rasterizeScanline(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                       Interpolation mode, int width, int height, Sink& sink) {
  // Sort by y (then x): A is the top vertex, C the bottom one.
  const ScreenVertex *A = &v0, *B = &v1, *C = &v2;
  auto above = [](const ScreenVertex* p, const ScreenVertex* q) {
    return p->Y < q->Y || (p->Y == q->Y && p->X < q->X);
  };
  if (above(B, A)) std::swap(A, B);
  if (above(C, B)) std::swap(B, C);
  if (above(B, A)) std::swap(A, B);

  // Which side of the long edge A–C is B on? (positive: B is left of it, in raster space with y down)
  const std::int64_t cross = (C->X - A->X) * (B->Y - A->Y) - (C->Y - A->Y) * (B->X - A->X);
  if (cross == 0) return;  // zero area on the sub-pixel grid
  const bool bLeft = cross > 0;

  const ScreenVertex* const sorted[3] = {A, B, C};
  const detail::Edge AC(*A, *C, mode, 0, 2);
  if (A->Y != B->Y) {  // the upper half: between A–B and A–C
    const detail::Edge AB(*A, *B, mode, 0, 1);
    detail::drawSpans(bLeft ? AB : AC, bLeft ? AC : AB, A->Y, B->Y, width, height, sorted, sink);
  }
  if (B->Y != C->Y) {  // the lower half: between B–C and A–C
    const detail::Edge BC(*B, *C, mode, 1, 2);
    detail::drawSpans(bLeft ? BC : AC, bLeft ? AC : BC, B->Y, C->Y, width, height, sorted, sink);
  }
}

}  // namespace phong::raster
