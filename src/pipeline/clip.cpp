// Homogeneous clipping (see clip.h).
#include "pipeline/clip.h"

#include <cmath>

namespace phong::pipeline {

namespace {

// Signed distances to the six planes; a vertex is inside a plane when its distance is >= 0. Fused
// multiply-adds, spelled out: insideClipVolume and the SIMD vertex stage compute the same values.
struct PlaneDistances {
  float d[6];
};

PlaneDistances distances(const glm::vec4& p, float g) {
  return {{
      p.z + p.w,      // near:   z >= −w
      p.w - p.z,      // far:    z <=  w
      std::fma(g, p.w, p.x),   // left:   x >= −g·w
      std::fma(g, p.w, -p.x),  // right:  x <=  g·w
      std::fma(g, p.w, p.y),   // bottom: y >= −g·w
      std::fma(g, p.w, -p.y),  // top:    y <=  g·w
  }};
}

float distance(const glm::vec4& p, int plane, float g) { return distances(p, g).d[plane]; }

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  ClipVertex r;
  r.pClip = a.pClip + t * (b.pClip - a.pClip);
  r.v.pWorld = a.v.pWorld + t * (b.v.pWorld - a.v.pWorld);
  r.v.nWorld = a.v.nWorld + t * (b.v.nWorld - a.v.nWorld);
  r.v.color = a.v.color + t * (b.v.color - a.v.color);
  r.v.secondary = a.v.secondary + t * (b.v.secondary - a.v.secondary);
  r.v.uv = a.v.uv + t * (b.v.uv - a.v.uv);
  return r;
}

// The point where edge (inside, outside) crosses the plane. It is always computed from the inside vertex
// toward the outside one, whichever order the edge has in its triangle, so the two triangles sharing an
// edge get bit-identical new vertices and no crack can open between them.
ClipVertex intersect(const ClipVertex& inside, float dIn, const ClipVertex& outside, float dOut) {
  return lerp(inside, outside, dIn / (dIn - dOut));
}

}  // namespace

ClipResult clipTriangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, float guardBand,
                        ClippedPolygon& out) {
  // A non-finite position cannot be clipped meaningfully (its plane distances are NaN): drop the triangle.
  for (const ClipVertex* v : {&a, &b, &c})
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(v->pClip[i])) {
        out.count = 0;
        return ClipResult::Outside;
      }
  const PlaneDistances da = distances(a.pClip, guardBand), db = distances(b.pClip, guardBand),
                       dc = distances(c.pClip, guardBand);
  // NaN positions compare false everywhere; treat them as outside so they can never reach the rasterizer.
  auto inside = [](float d) { return d >= 0.0f; };
  bool allInside = true;
  for (int p = 0; p < 6; ++p) {
    if (!inside(da.d[p]) && !inside(db.d[p]) && !inside(dc.d[p])) {
      out.count = 0;
      return ClipResult::Outside;
    }
    allInside = allInside && inside(da.d[p]) && inside(db.d[p]) && inside(dc.d[p]);
  }
  out.v[0] = a;
  out.v[1] = b;
  out.v[2] = c;
  out.count = 3;
  if (allInside) return ClipResult::Inside;

  // A convex polygon gains at most one vertex per plane; rounding can in theory break convexity slightly,
  // so the scratch space has room for twice that and an overflowing polygon (never seen) is dropped.
  ClipVertex scratch[2 * kMaxClipVertices];
  for (int plane = 0; plane < 6; ++plane) {
    int n = 0;
    for (int i = 0; i < out.count; ++i) {
      const ClipVertex& cur = out.v[i];
      const ClipVertex& next = out.v[(i + 1) % out.count];
      const float dCur = distance(cur.pClip, plane, guardBand);
      const float dNext = distance(next.pClip, plane, guardBand);
      if (inside(dCur)) {
        scratch[n++] = cur;
        if (!inside(dNext)) scratch[n++] = intersect(cur, dCur, next, dNext);
      } else if (inside(dNext)) {
        scratch[n++] = intersect(next, dNext, cur, dCur);
      }
    }
    if (n > kMaxClipVertices) n = 0;
    for (int i = 0; i < n; ++i) out.v[i] = scratch[i];
    out.count = n;
    if (n < 3) {
      out.count = 0;
      return ClipResult::Outside;
    }
  }
  return ClipResult::Clipped;
}

}  // namespace phong::pipeline
