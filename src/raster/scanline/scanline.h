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
// - Multisampling (the frame's, render/scanline_frame.h): the same walk at a sample position instead of the
//   centre (ScanlineTriangle::drawSample: every row and column position shifted by the sample's offset, the
//   crossings and the top-left rule still exact on the integers), and the attributes at a pixel centre the
//   triangle may not cover (ScanlineTriangle::atCentre: the edges and the span extended).
//
// The rasterizer knows nothing of lights: a Sink receives each covered pixel. It must provide
//   bool test(int x, int y, float z);                       // e.g. the depth test; false skips the pixel
//   void write(int x, int y, float z, const Varyings& v);   // interpolated attributes of the pixel
// and, to be walked at a sample position (drawSample),
//   void sample(int x, int y, float z);                     // a covered sample of pixel (x, y), its depth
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
// q = v and the weight is 1. V: the attributes interpolated, Varyings or a part of them (a type made from
// Varyings with the same operations, component by component: each component of it gets exactly the
// arithmetic it gets in Varyings).
template <class V>
struct BasicEdge {
  std::int64_t X0, Y0, dX, dY;  // fixed point; dY > 0
  V q0, q1;
  float w0, w1;                 // 1/w (or 1)
  float z0, z1;

  int from = 0, to = 0;          // the end vertices, 0 = A, 1 = B, 2 = C (for explaining a pixel)

  BasicEdge(const ScreenVertex& top, const ScreenVertex& bottom, Interpolation mode, int from_, int to_)
      : X0(top.X), Y0(top.Y), dX(bottom.X - top.X), dY(bottom.Y - top.Y), z0(top.z), z1(bottom.z),
        from(from_), to(to_) {
    const bool perspective = mode == Interpolation::Perspective;
    w0 = perspective ? top.invW : 1.0f;
    w1 = perspective ? bottom.invW : 1.0f;
    q0 = V(top.v) * w0;
    q1 = V(bottom.v) * w1;
  }

  // The first sub-pixel x at or right of the edge's crossing of row centre Yc: ceil(X0 + (Yc−Y0)·dX/dY).
  std::int64_t crossingCeil(std::int64_t Yc) const { return X0 + ceilDiv((Yc - Y0) * dX, dY); }
};

// The interpolated quantities on one side of a span: the edge's values at the row (e.g. N_A-B).
template <class V>
struct BasicSpanEnd {
  double x;     // pixels, where the edge crosses the row centre
  V q;          // attribute (/w)
  float w;      // 1/w (or 1)
  float z;
};

using Edge = BasicEdge<Varyings>;
using SpanEnd = BasicSpanEnd<Varyings>;

template <class V>
BasicSpanEnd<V> atRow(const BasicEdge<V>& e, std::int64_t Yc) {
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

// A covered position's place across the span from l to r, px its x in pixels: in [0, 1] (clamped against the
// rounding of the ends).
template <class V>
double spanPosition(const BasicSpanEnd<V>& l, const BasicSpanEnd<V>& r, double px) {
  const double spanWidth = r.x - l.x;
  return std::clamp(spanWidth > 0.0 ? (px - l.x) / spanWidth : 0.0, 0.0, 1.0);
}

// The walk's window depth, 1/w (or 1) and attributes at place sf across the span from l to r: the text's N_X.
template <class V>
float depthAt(const BasicSpanEnd<V>& l, const BasicSpanEnd<V>& r, float sf) {
  return l.z + (r.z - l.z) * sf;
}
template <class V>
float weightAt(const BasicSpanEnd<V>& l, const BasicSpanEnd<V>& r, float sf) {
  return l.w + (r.w - l.w) * sf;
}
template <class V>
V attributesAt(const BasicSpanEnd<V>& l, const BasicSpanEnd<V>& r, float sf, float w) {
  return pipeline::lerp(l.q, r.q, sf) * (1.0f / w);
}

template <class Sink>
concept ExplainingSink = requires(Sink& sink, const SpanState& state) { sink.span(state); };

// The walk of the rows whose sample positions lie in [Ytop, Ybottom) between a left and a right edge. The
// positions are the pixel centres shifted by (ox, oy) sub-pixel units: (0, 0) for the text's walk, a sample's
// offset (raster/sample_pattern.h) for multisampling, where the same exact crossings and the same top-left rule
// decide which samples are covered. Calls visit(x, y, l, r, s) for each covered position, s its place across
// the span in [0, 1].
template <class V, class Visit>
void walkSpans(const BasicEdge<V>& left, const BasicEdge<V>& right, std::int64_t Ytop, std::int64_t Ybottom, int width, int height,
               std::int64_t ox, std::int64_t oy, Visit&& visit) {
  using pipeline::kHalfPixel;
  using pipeline::kSubpixelScale;
  // Rows y with Ytop <= 256y + 128 + oy < Ybottom: a horizontal top edge is inside, a bottom edge is not.
  const std::int64_t yBegin = std::max<std::int64_t>(ceilDiv(Ytop - kHalfPixel - oy, kSubpixelScale), 0);
  const std::int64_t yEnd = std::min<std::int64_t>(ceilDiv(Ybottom - kHalfPixel - oy, kSubpixelScale), height);
  const double sampleX = static_cast<double>(ox) / kSubpixelScale;  // exact: a multiple of 1/256
  for (std::int64_t y = yBegin; y < yEnd; ++y) {
    const std::int64_t Yc = y * kSubpixelScale + kHalfPixel + oy;
    // Pixels x with left crossing <= 256x + 128 + ox < right crossing: a position on the left edge is drawn,
    // one on the right edge is not (the top-left rule).
    const std::int64_t xBegin =
        std::max<std::int64_t>(ceilDiv(left.crossingCeil(Yc) - kHalfPixel - ox, kSubpixelScale), 0);
    const std::int64_t xEnd =
        std::min<std::int64_t>(ceilDiv(right.crossingCeil(Yc) - kHalfPixel - ox, kSubpixelScale), width);
    if (xBegin >= xEnd) continue;

    // The attributes along the two edges at this row (the text's N_A-B and N_A-C) ...
    const BasicSpanEnd<V> l = atRow(left, Yc), r = atRow(right, Yc);
    for (std::int64_t x = xBegin; x < xEnd; ++x)  // ... and across the span at the position (the text's N_X)
      visit(static_cast<int>(x), static_cast<int>(y), l, r, spanPosition(l, r, static_cast<double>(x) + 0.5 + sampleX));
  }
}

}  // namespace detail

// What the walk knows at a pixel centre that is not necessarily covered (multisampling shades a triangle at
// the centre of every pixel it covers a sample of): see ScanlineTriangle::atCentre.
struct CentreState {
  SpanState span;  // the edges used, their values at the centre's row, s and 1/w at the centre
  float z = 0;     // window depth at the centre
  Varyings v{};    // the attributes at the centre
  bool inside = false;  // the centre itself is covered: then all of the above is what the one-sample walk has
};

// One triangle set up for the walk: its vertices sorted A, B, C by y (then x), its edges A–B, A–C, B–C and on
// which side B lies. It refers to the vertices it was made from, which must outlive it. V: the attributes
// interpolated (detail::BasicEdge): Varyings (ScanlineTriangle), or a part of them for a caller that needs
// no more (draw and coveredRow; explaining and multisampling, atCentre, are the Varyings' own).
template <class V>
class BasicScanlineTriangle {
  using Edge = detail::BasicEdge<V>;
  using SpanEnd = detail::BasicSpanEnd<V>;

 public:
  // The walk at one row of pixel centres (coveredRow): the edges' values there.
  struct CoveredRow {
    SpanEnd l, r;
  };

  BasicScanlineTriangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2, Interpolation mode)
      : A_(sortedTop(v0, v1, v2, 0)), B_(sortedTop(v0, v1, v2, 1)), C_(sortedTop(v0, v1, v2, 2)),
        perspective_(mode == Interpolation::Perspective), AB_(*A_, *B_, mode, 0, 1), AC_(*A_, *C_, mode, 0, 2),
        BC_(*B_, *C_, mode, 1, 2) {
    // Which side of the long edge A–C is B on? (positive: B is left of it, in raster space with y down)
    const std::int64_t cross = (C_->X - A_->X) * (B_->Y - A_->Y) - (C_->Y - A_->Y) * (B_->X - A_->X);
    empty_ = cross == 0;  // zero area on the sub-pixel grid
    bLeft_ = cross > 0;
  }

  // The text's walk at the pixel centres: sink.test(x, y, z), then for a pixel that passes sink.write(x, y, z,
  // attributes) (and sink.span(state) before it, for a sink that explains pixels).
  template <class Sink>
  void draw(int width, int height, Sink& sink) const {
    const ScreenVertex* const sorted[3] = {A_, B_, C_};
    forEachHalf([&](const Edge& left, const Edge& right, std::int64_t Ytop, std::int64_t Ybottom) {
      detail::walkSpans(left, right, Ytop, Ybottom, width, height, 0, 0,
                        [&](int x, int y, const SpanEnd& l, const SpanEnd& r, double s) {
                          const float sf = static_cast<float>(s);
                          const float z = detail::depthAt(l, r, sf);
                          if (!sink.test(x, y, z)) return;
                          const float w = detail::weightAt(l, r, sf);
                          if constexpr (detail::ExplainingSink<Sink>)
                            sink.span(SpanState{{sorted[0], sorted[1], sorted[2]}, &left, &right, l, r, s, w});
                          sink.write(x, y, z, detail::attributesAt(l, r, sf, w));
                        });
    });
  }

  // The same walk at one sample position, offset (ox, oy) sub-pixel units from each pixel centre
  // (kSampleUnit·SampleOffset, raster/sample_pattern.h): sink.sample(x, y, z) for each covered sample, z the
  // window depth interpolated at the sample. Coverage and depth only: the colour is the pixel centre's.
  template <class Sink>
  void drawSample(int width, int height, std::int64_t ox, std::int64_t oy, Sink& sink) const {
    forEachHalf([&](const Edge& left, const Edge& right, std::int64_t Ytop, std::int64_t Ybottom) {
      detail::walkSpans(left, right, Ytop, Ybottom, width, height, ox, oy,
                        [&](int x, int y, const SpanEnd& l, const SpanEnd& r, double s) {
                          sink.sample(x, y, detail::depthAt(l, r, static_cast<float>(s)));
                        });
    });
  }

  // The attributes at the centre of pixel (x, y), covered or not. Where the centre is covered, exactly the
  // walk's values. Where it is not (only samples of the pixel are), the text's interpolation extended, as
  // OpenGL extrapolates the attributes to a centre outside the primitive (OpenGL 4.6 section 14.6, "Polygon
  // Multisample Rasterization": without sample shading one set of attributes serves every sample, evaluated
  // anywhere in the pixel, and inputs without the centroid qualifier are evaluated at the centre): the edges
  // of the half the centre's row belongs to (the upper half
  // above B, the lower one below; beyond the triangle's rows the nearer half) are followed along their lines
  // to that row, and s across the span is not clamped to [0, 1]. Attributes (attribute/w and 1/w in
  // perspective mode) are affine in the screen position, so this is the plane through the three vertices.
  // On the one row where the span has no width (through the vertex where its two edges meet) s is measured
  // against the triangle's widest span, from B to A–C at B's row, instead. Should 1/w not stay positive that
  // far out (a piece reaching almost to the eye plane), s is clamped as on a covered pixel.
  CentreState atCentre(int x, int y) const {
    using pipeline::kHalfPixel;
    using pipeline::kSubpixelScale;
    const std::int64_t Xc = x * kSubpixelScale + kHalfPixel, Yc = y * kSubpixelScale + kHalfPixel;
    const bool upper = A_->Y != B_->Y && (Yc < B_->Y || B_->Y == C_->Y);
    const Edge& side = upper ? AB_ : BC_;
    const Edge& left = bLeft_ ? side : AC_;
    const Edge& right = bLeft_ ? AC_ : side;
    const std::int64_t Ytop = upper ? A_->Y : B_->Y, Ybottom = upper ? B_->Y : C_->Y;

    CentreState c;
    c.inside = Ytop <= Yc && Yc < Ybottom && left.crossingCeil(Yc) <= Xc && Xc < right.crossingCeil(Yc);
    SpanEnd l = detail::atRow(left, Yc), r = detail::atRow(right, Yc);
    const double px = static_cast<double>(x) + 0.5;
    double s;
    if (c.inside) {  // as walkSpans computes it
      s = detail::spanPosition(l, r, px);
    } else if (r.x != l.x) {
      s = (px - l.x) / (r.x - l.x);
    } else {  // the widest span's direction: its far end one widest span to the right of l
      const float wB = perspective_ ? B_->invW : 1.0f;
      const SpanEnd b{static_cast<double>(B_->X) / kSubpixelScale, V(B_->v) * wB, wB, B_->z};
      const SpanEnd m = detail::atRow(AC_, B_->Y);
      r = {l.x + (m.x - b.x), l.q + (m.q - b.q), l.w + (m.w - b.w), l.z + (m.z - b.z)};
      s = (px - l.x) / (r.x - l.x);
    }
    float sf = static_cast<float>(s);
    float w = detail::weightAt(l, r, sf);
    if (!(w > 0.0f)) {
      s = std::clamp(s, 0.0, 1.0);
      sf = static_cast<float>(s);
      w = detail::weightAt(l, r, sf);
    }
    c.z = detail::depthAt(l, r, sf);
    c.v = detail::attributesAt(l, r, sf, w);
    c.span = SpanState{{A_, B_, C_}, &left, &right, l, r, s, w};
    return c;
  }

  // For a caller that knows which pixels the triangle covers (the tiled frame's geometry pass, which has its
  // own coverage, on the same integers): the walk's edges at row y, which must hold a covered pixel centre,
  // then at a covered pixel x of it the depth and attributes — exactly draw()'s values there.
  CoveredRow coveredRow(int y) const {
    const std::int64_t Yc = y * pipeline::kSubpixelScale + pipeline::kHalfPixel;
    const Edge& side = Yc < B_->Y ? AB_ : BC_;  // the upper half's rows lie above B, as forEachHalf's
    return {detail::atRow(bLeft_ ? side : AC_, Yc), detail::atRow(bLeft_ ? AC_ : side, Yc)};
  }
  static void atCovered(const CoveredRow& row, int x, float& z, V& v) {
    const float sf = static_cast<float>(detail::spanPosition(row.l, row.r, static_cast<double>(x) + 0.5));
    z = detail::depthAt(row.l, row.r, sf);
    v = detail::attributesAt(row.l, row.r, sf, detail::weightAt(row.l, row.r, sf));
  }

  bool empty() const { return empty_; }

 private:
  // The i-th of the three vertices sorted by y, then x (A is the top one, C the bottom one).
  static const ScreenVertex* sortedTop(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                                       int i) {
    const ScreenVertex *A = &v0, *B = &v1, *C = &v2;
    auto above = [](const ScreenVertex* p, const ScreenVertex* q) {
      return p->Y < q->Y || (p->Y == q->Y && p->X < q->X);
    };
    if (above(B, A)) std::swap(A, B);
    if (above(C, B)) std::swap(B, C);
    if (above(B, A)) std::swap(A, B);
    return i == 0 ? A : i == 1 ? B : C;
  }

  // f(left, right, Ytop, Ybottom) for the upper half (between A–B and A–C) and the lower one (between B–C and
  // A–C), those that have rows.
  template <class F>
  void forEachHalf(F&& f) const {
    if (empty_) return;
    if (A_->Y != B_->Y) f(bLeft_ ? AB_ : AC_, bLeft_ ? AC_ : AB_, A_->Y, B_->Y);
    if (B_->Y != C_->Y) f(bLeft_ ? BC_ : AC_, bLeft_ ? AC_ : BC_, B_->Y, C_->Y);
  }

  const ScreenVertex *A_, *B_, *C_;
  bool perspective_;
  Edge AB_, AC_, BC_;  // A–B (B–C) is used only where A and B (B and C) are on different rows
  bool empty_ = false, bLeft_ = false;
};

using ScanlineTriangle = BasicScanlineTriangle<Varyings>;

// Rasterizes one triangle (any winding; culling is the caller's) at the pixel centres. Degenerate triangles
// draw nothing.
template <class Sink>
void rasterizeScanline(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                       Interpolation mode, int width, int height, Sink& sink) {
  ScanlineTriangle(v0, v1, v2, mode).draw(width, height, sink);
}

}  // namespace phong::raster
