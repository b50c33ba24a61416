// The tiled frame's shading stage (tile_shading.h).
#include "render/tiled/tile_shading.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "lighting/lighting.h"
#include "render/resolve.h"
#include "render/shading.h"
#include "render/tiled/lanes.h"
#include "render/tiled/light_loops.h"
#include "render/tiled/pixel_packing.h"
#include "render/tiled/texture_lanes.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

namespace {

using raster::tiled::kNoTriangle;
using raster::tiled::kTileSize;
using simd::Float;
using V3 = lighting::Vec3<Float>;

// Phong shading's normal at the lanes: N_X renormalised (unless render.normalize is off); where the
// interpolated normals cancel, the triangle's geometric normal, normalised here (not per triangle in the
// setup; (0, 0, 1) when degenerate) with its sign — render/scanline_frame.h's phongPixelNormal on lanes.
// `field(f)` reads float f of each lane's record (rare: lane by lane).
template <const RecordLayout& Layout = kPhongRecord, class Field>
[[gnu::always_inline]] inline V3 phongNormal(const V3& n, bool normalize, Field&& field) {
  const Float len2 = lighting::dot(n, n);
  const simd::Mask usable = normalizable(len2);
  const Float inv = normalize ? rsqrtFinite(len2) : Float(1.0f);  // lanes not usable are replaced
  const V3 N(n.x * inv, n.y * inv, n.z * inv);
  if (simd::all(usable)) return N;
  const V3 g(field(Layout.faceCross), field(Layout.faceCross + 1), field(Layout.faceCross + 2));
  const Float sign = field(Layout.normalSign);
  const Float g2 = lighting::dot(g, g);
  const simd::Mask gUsable = normalizable(g2);
  const Float gInv = rsqrt(g2);
  const V3 nGeometric(simd::select(gUsable, g.x * gInv, Float(0.0f)), simd::select(gUsable, g.y * gInv, Float(0.0f)),
                      simd::select(gUsable, g.z * gInv, Float(1.0f)));
  return V3(simd::select(usable, N.x, nGeometric.x * sign), simd::select(usable, N.y, nGeometric.y * sign),
            simd::select(usable, N.z, nGeometric.z * sign));
}

}  // namespace

// A segment's interpolated components of the set but 1/w (Phong: P xyz, the signed n xyz; Gouraud and
// flat: the colour rgb; with maps Gouraud's and flat's secondary colour too, and every textured set's u, v
// last), into out[0 .. components − 2]. They are evaluated with the record's fields
// broadcast: once when one triangle covers every lane, otherwise once per distinct triangle of the
// segment (a few) and blended into its lanes, rather than loading every field lane by lane. Each lane gets
// exactly the arithmetic it would get alone. Lanes not shaded take the first shaded lane's triangle
// (finite math).
//
// A textured set also gives the lanes' (u, v) derivatives from the same 1/w (uv): ∂u/∂x = (∂U/∂x −
// u·∂W/∂x)/W with U = u/w, W = 1/w (texture/sampling.h), u and v being out's.
template <const AttributeSet& Set, class At>
[[gnu::always_inline]] inline void TileShader::interpolate(const std::uint32_t* ids, std::uint32_t lanes, const At& at,
                                                            Float* out, UvLanes* uv) const {
  constexpr int kValues = Set.components() - 1;
  constexpr int kW = RecordLayout::kPlanes;  // the plane of 1/w, then the others'
  constexpr bool kTextured = Set.first(Attribute::TexCoord) >= 0;
  constexpr int kU = kTextured ? Set.first(Attribute::TexCoord) - 1 : 0;  // u, v in values
  constexpr int kUv = RecordLayout::kPlanes + 3 * (kU + 1);               // their planes in the record
  const Float cx = at.x(), cy = at.y();
  // The derivatives in the order of UvLanes' fields: ∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y.
  constexpr int kDerivatives = kTextured ? 4 : 0;
  auto evaluate = [&](const float* rec, Float* values, Float* d) PHONG_SIMD_LAMBDA {
    const Float dx = cx - Float(rec[RecordLayout::kXRef]), dy = cy - Float(rec[RecordLayout::kYRef]);
    auto planeAt = [&](int f) PHONG_SIMD_LAMBDA { return Float(rec[f]) + Float(rec[f + 1]) * dx + Float(rec[f + 2]) * dy; };
    const Float invW = Float(1.0f) / planeAt(kW);
    for (int c = 0; c < kValues; ++c) values[c] = planeAt(kW + 3 * (c + 1)) * invW;
    if constexpr (kTextured) {
      const Float &u = values[kU], &v = values[kU + 1];
      d[0] = (Float(rec[kUv + 1]) - u * Float(rec[kW + 1])) * invW;
      d[1] = (Float(rec[kUv + 4]) - v * Float(rec[kW + 1])) * invW;
      d[2] = (Float(rec[kUv + 2]) - u * Float(rec[kW + 2])) * invW;
      d[3] = (Float(rec[kUv + 5]) - v * Float(rec[kW + 2])) * invW;
    }
  };
  Float derivatives[kDerivatives > 0 ? kDerivatives : 1];
  const std::uint32_t firstId = ids[__builtin_ctz(lanes)];
  evaluate(bins_.record(firstId), out, derivatives);
  std::uint32_t remaining = lanes & ~sameId(ids, firstId);
  while (remaining) {
    const std::uint32_t id = ids[__builtin_ctz(remaining)];
    const std::uint32_t m = sameId(ids, id) & remaining;
    remaining &= ~m;
    Float values[kValues], d[kDerivatives > 0 ? kDerivatives : 1];
    evaluate(bins_.record(id), values, d);
    for (int i = 0; i < kValues; ++i) blendLanes(m, values[i], out[i]);
    for (int i = 0; i < kDerivatives; ++i) blendLanes(m, d[i], derivatives[i]);
  }
  if constexpr (kTextured) *uv = UvLanes{out[kU], out[kU + 1], derivatives[0], derivatives[1], derivatives[2], derivatives[3]};
}

// Shades the lanes `lanes` (a bit mask) of the segment of pixels (px + l, py), all of one material
// group, whose triangle ids are ids[l]; writes their RGB8 into out[3l..3l+2].
template <class At>
void TileShader::shadeLanes(std::uint32_t group, const std::uint32_t* ids, std::uint32_t lanes, const At& at,
                            std::uint8_t* out, PhongQueue* queue) const {
  const PreparedPart& part = scene_.parts[group / 2];
  if (part.textured()) return shadeTexturedLanes(group, ids, lanes, at, out);
  const ColorSpace space = scene_.settings.colorSpace;
  if (part.shading != Shading::Phong) {
    Float a[kColorAttributes.components() - 1];
    interpolate<kColorAttributes>(ids, lanes, at, a);
    return writePixelsIn(space, V3(a[0], a[1], a[2]), lanes, out);
  }
  // Without a queue, a queue of this one batch.
  PhongQueue single;
  PhongQueue& q = queue ? *queue : single;
  if (q.count > 0 && q.group != group) flush(q);
  const int b = q.count++;
  q.group = group;
  q.lanes[b] = lanes;
  q.out[b] = out;
  phongPoints(contextOf(group), ids, lanes, at, q.P[b], q.N[b], q.E[b]);
  if (!queue || q.count == kMaxPointBatches) flush(q);
}

void TileShader::flush(PhongQueue& queue) const {
  if (queue.count == 0) return;
  V3 totals[kMaxPointBatches];
  totalOf(queue.group)(contextOf(queue.group), queue.count, queue.P, queue.N, queue.E, totals);
  for (int b = 0; b < queue.count; ++b) writePixelsIn(scene_.settings.colorSpace, totals[b], queue.lanes[b], queue.out[b]);
  queue.count = 0;
}

// Phong shading's P, N and E at the lanes, from the untextured record (kPhongAttributes).
template <class At>
[[gnu::always_inline]] inline void TileShader::phongPoints(const ShadeContext& ctx, const std::uint32_t* ids,
                                                           std::uint32_t lanes, const At& at, V3& P, V3& N,
                                                           V3& E, const float* rowBase) const {
  Float a[kPhongAttributes.components() - 1];
  if (rowBase) {
    // One triangle on every lane of a row: its planes' a + c·dy once per row (rowBase), + b·dx here.
    const float* rec = bins_.record(ids[0]);
    const Float dx = at.x() - Float(rec[RecordLayout::kXRef]);
    constexpr int kW = RecordLayout::kPlanes;
    const Float invW = Float(1.0f) / (Float(rowBase[0]) + Float(rec[kW + 1]) * dx);
    for (int c = 0; c < kPhongAttributes.components() - 1; ++c)
      a[c] = (Float(rowBase[c + 1]) + Float(rec[kW + 3 * (c + 1) + 1]) * dx) * invW;
  } else {
    interpolate<kPhongAttributes>(ids, lanes, at, a);
  }
  constexpr int kP = kPhongAttributes.first(Attribute::Position) - 1, kN = kPhongAttributes.first(Attribute::Normal) - 1;
  P = V3(a[kP], a[kP + 1], a[kP + 2]);
  N = phongNormal(V3(a[kN], a[kN + 1], a[kN + 2]), scene_.settings.normalize, [&](int f) {
    const int first = __builtin_ctz(lanes);
    return Float::generate([&](int l) { return bins_.record(ids[(lanes >> l & 1) ? l : first])[f]; });
  });
  E = ctx.viewer == Viewer::Local ? lighting::normalize(V3::from(ctx.eyeWorld) - P) : V3::from(ctx.backwardWorld);
}

// The texels of the lanes: the maps sampled on SIMD lanes (texture_lanes.h); 1 for a map the material
// lacks, ka the diffuse map's when there is no ambient map.
void TileShader::sampleLanes(const texture::MaterialMaps& maps, const UvLanes& uv, V3 (&k)[4]) const {
  const V3 one(Float(1.0f), Float(1.0f), Float(1.0f));
  k[2] = maps.kd ? render::sampleLanes(maps.kd, uv) : one;
  k[1] = !maps.ka ? one : maps.ka.levels == maps.kd.levels ? k[2] : render::sampleLanes(maps.ka, uv);
  k[3] = maps.ks ? render::sampleLanes(maps.ks, uv) : one;
  k[0] = maps.ke ? render::sampleLanes(maps.ke, uv) : one;
}

// shadeLanes for a textured part: Phong's model per pixel with the texels applied to its terms
// (lighting::Reflection::modulated); Gouraud's and flat's primary and secondary colours modulated as
// render/shading.h's modulateSeparate.
template <class At>
void TileShader::shadeTexturedLanes(std::uint32_t group, const std::uint32_t* ids, std::uint32_t lanes, const At& at,
                                    std::uint8_t* out) const {
  const PreparedPart& part = scene_.parts[group / 2];
  const ShadeContext& ctx = contextOf(group);
  const ColorSpace space = scene_.settings.colorSpace;
  V3 k[4];  // ke, ka, kd, ks
  if (part.shading != Shading::Phong) {
    Float a[kColorTexturedAttributes.components() - 1];
    UvLanes uv;
    interpolate<kColorTexturedAttributes>(ids, lanes, at, a, &uv);
    sampleLanes(ctx.maps, uv, k);
    const V3 P(a[0], a[1], a[2]), S(a[3], a[4], a[5]);
    const V3 I = V3::from(ctx.material.Me) * k[0] + k[2] * P + k[3] * S;
    return writePixelsIn(space, lighting::clampColor(I), lanes, out);
  }
  Float a[kPhongTexturedAttributes.components() - 1];
  UvLanes uv;
  interpolate<kPhongTexturedAttributes>(ids, lanes, at, a, &uv);
  sampleLanes(ctx.maps, uv, k);
  constexpr int kP = kPhongTexturedAttributes.first(Attribute::Position) - 1;
  constexpr int kN = kPhongTexturedAttributes.first(Attribute::Normal) - 1;
  const V3 P(a[kP], a[kP + 1], a[kP + 2]);
  const V3 N = phongNormal<kPhongTexturedRecord>(V3(a[kN], a[kN + 1], a[kN + 2]), scene_.settings.normalize, [&](int f) {
    const int first = __builtin_ctz(lanes);
    return Float::generate([&](int l) { return bins_.record(ids[(lanes >> l & 1) ? l : first])[f]; });
  });
  const V3 E = ctx.viewer == Viewer::Local ? lighting::normalize(V3::from(ctx.eyeWorld) - P) : V3::from(ctx.backwardWorld);
  writePixelsIn(space, lighting::clampColor(texturedTotal(ctx, P, N, E, SimdTexels{k[0], k[1], k[2], k[3]})), lanes, out);
}

// A segment of n pixels that shows more than one triangle, of several material groups: each group's lanes
// shaded on their own.
template <class At>
void TileShader::shadeMixedSegment(const std::uint32_t* ids, int n, const At& at, std::uint8_t* out,
                                   PhongQueue* queue) const {
  std::uint32_t group[kLanes];
  std::uint32_t pending = 0;  // lanes still to shade
  for (int l = 0; l < n; ++l) {
    if (ids[l] == kNoTriangle) continue;
    group[l] = (l > 0 && ids[l] == ids[l - 1] && (pending >> (l - 1) & 1)) ? group[l - 1] : bins_.group(ids[l]);
    pending |= 1u << l;
  }
  while (pending) {
    const std::uint32_t g = group[__builtin_ctz(pending)];
    std::uint32_t lanes = 0;
    for (int l = 0; l < n; ++l)
      if ((pending >> l & 1) && group[l] == g) lanes |= 1u << l;
    pending &= ~lanes;
    shadeLanes(g, ids, lanes, at, out, queue);
  }
}

void TileShader::shadeCovered(std::uint32_t id, int tx, int ty, int tw, int th, const ImageView& image) const {
  std::uint32_t ids[kLanes];
  std::fill(ids, ids + kLanes, id);
  const std::uint32_t g = bins_.group(id);
  const PreparedPart& part = scene_.parts[g / 2];
  const bool phong = part.shading == Shading::Phong && !part.textured();
  // Flat and untextured: every pixel is the face's colour (constant planes, exactly: makeRecord), so the
  // first row's bytes are every row's — copied, not shaded again (the flat wall: the packing was half its
  // frame).
  const bool sameRows = part.shading == Shading::Flat && !part.textured();
  const ShadeContext& ctx = contextOf(g);
  const TotalFn total = totalOf(g);
  for (int y = 0; y < th; ++y) {
    std::uint8_t* row = image.pixel(tx, ty + y);
    // The image's lines are first touched here (no background is written under such a tile): ask for
    // the next row's for writing, one row ahead (2 threads: 6% of the 8-light plane).
    if (y + 1 < th) prefetchForWriting(image.pixel(tx, ty + y + 1), 3 * tw);
    if (sameRows && y > 0) {
      std::memcpy(row, image.pixel(tx, ty), 3 * static_cast<std::size_t>(tw));
      continue;
    }
    if (!phong) {
      for (int x0 = 0; x0 < tw; x0 += kLanes)
        shadeLanes(g, ids, lanesBelow(std::min(kLanes, tw - x0)), RowCentres{tx + x0, ty + y}, row + 3 * x0);
      continue;
    }
    // Phong: the row's batches through the light loop together (lighting::evaluateTotals), their points
    // first, in a loop of their own (measured: faster than PhongQueue's batch by batch).
    const float* rec = bins_.record(id);
    const float dy = (static_cast<float>(ty + y) + 0.5f) - rec[RecordLayout::kYRef];
    float rowBase[kPhongAttributes.components()];
    for (int c = 0; c < kPhongAttributes.components(); ++c)
      rowBase[c] = rec[RecordLayout::kPlanes + 3 * c] + rec[RecordLayout::kPlanes + 3 * c + 2] * dy;
    for (int x0 = 0; x0 < tw; x0 += kLanes * kMaxPointBatches) {
      V3 P[kMaxPointBatches], N[kMaxPointBatches], E[kMaxPointBatches], totals[kMaxPointBatches];
      const int count = std::min(kMaxPointBatches, (tw - x0 + kLanes - 1) / kLanes);
      for (int b = 0; b < count; ++b) {
        const int x = x0 + b * kLanes;
        phongPoints(ctx, ids, lanesBelow(std::min(kLanes, tw - x)), RowCentres{tx + x, ty + y}, P[b], N[b], E[b],
                    rowBase);
      }
      total(ctx, count, P, N, E, totals);
      for (int b = 0; b < count; ++b) {
        const int x = x0 + b * kLanes;
        writePixelsIn(scene_.settings.colorSpace, totals[b], lanesBelow(std::min(kLanes, tw - x)), row + 3 * x);
      }
    }
  }
}

// The n pixels (px + l, py) whose triangles are ids[l] (kNoTriangle: none, left as they are in out);
// returns how many were shaded.
template <class At>
[[gnu::always_inline]] inline std::uint32_t TileShader::shadeSegment(const std::uint32_t* ids, int n, const At& at,
                                                                     std::uint8_t* out, PhongQueue* queue) const {
  // The common case, a whole segment of one triangle: one comparison, one record lookup.
  if (n == kLanes && ids[0] != kNoTriangle && sameId(ids, ids[0]) == lanesBelow(kLanes)) {
    shadeLanes(bins_.group(ids[0]), ids, lanesBelow(kLanes), at, out, queue);
    return kLanes;
  }
  const std::uint32_t lanes = ~sameId(ids, kNoTriangle) & lanesBelow(n);
  if (!lanes) return 0;
  if (bins_.oneGroup)
    shadeLanes(*bins_.oneGroup, ids, lanes, at, out, queue);
  else
    shadeMixedSegment(ids, n, at, out, queue);
  return static_cast<std::uint32_t>(__builtin_popcount(lanes));
}

std::uint64_t TileShader::shadeVisible(const raster::tiled::TileBuffers& tile, const TileRect& rect, int tx, int ty,
                                       int tw, const ImageView& image) const {
  std::uint64_t shaded = 0;
  PhongQueue queue;
  for (int y = rect.y0; y < rect.y1; ++y) {
    std::uint8_t* row = image.pixel(tx, ty + y);
    for (int x0 = rect.x0; x0 < std::min(rect.x1, tw); x0 += kLanes)
      shaded += shadeSegment(&tile.id[y * kTileSize + x0], std::min(kLanes, tw - x0), RowCentres{tx + x0, ty + y},
                             row + 3 * x0, &queue);
  }
  flush(queue);
  return shaded;
}

// Multisampled. A segment whose every sample shows what its first sample shows (the interior of a
// triangle, or background) is shaded as with one sample, from the first sample's buffer. Elsewhere the
// first sample's triangles are shaded the same way, straight into the image, and each other (pixel,
// triangle) a sample shows is shaded once — at the pixel centre, whichever samples it covers — packed
// kLanes at a time from all over the tile (most edge pixels show two triangles: shaded on their own
// segment's lanes they would leave the batch nearly empty). Then each edge pixel's samples are resolved
// (render/resolve.h).
std::uint64_t TileShader::shadeVisibleSamples(const raster::tiled::TileBuffers* const* planes, int samples,
                                              const TileRect& rect, int tx, int ty, int tw, const ImageView& image,
                                              const std::uint8_t* background, MultisampleScratch& scratch) const {
  const ColorSpace space = scene_.settings.colorSpace;
  const std::size_t perSample = static_cast<std::size_t>(samples);
  constexpr std::size_t kPixels = kTileSize * kTileSize;
  if (scratch.sources.size() < kPixels * perSample) {
    scratch.edges.resize(kPixels);
    scratch.sources.resize(kPixels * perSample);
    scratch.extra.resize(3 * (kPixels * perSample + 1) + 1);  // + 1: resolvePixel reads a word per sample
  }
  // Every sample's bytes come from a slot of `extra`: 0 the background, then as they are made, an edge
  // pixel's first sample's (copied from the image) and the extra shadings'.
  std::memcpy(scratch.extra.data(), background, 3);
  std::size_t edges = 0, slots = 1;
  std::uint64_t shaded = 0;
  // The queue of extra shadings: triangle, pixel centre, the slot its bytes go to; kMaxPointBatches
  // segments of kLanes, which go through the light loop together (PhongQueue).
  constexpr int kQueue = kMaxPointBatches * kLanes;
  std::uint32_t queueIds[kQueue];
  float queueX[kQueue], queueY[kQueue];
  std::uint32_t queueSlot[kQueue];
  int queued = 0;
  auto flushExtra = [&] {
    if (queued == 0) return;
    const int segments = (queued + kLanes - 1) / kLanes;
    for (int l = queued; l < segments * kLanes; ++l)
      queueIds[l] = kNoTriangle, queueX[l] = queueX[0], queueY[l] = queueY[0];
    std::uint8_t out[3 * kQueue];
    PhongQueue batches;
    for (int c = 0; c < segments; ++c) {
      const int k = c * kLanes;
      shaded += shadeSegment(&queueIds[k], std::min(kLanes, queued - k),
                             PackedCentres{Float::load(&queueX[k]), Float::load(&queueY[k])}, &out[3 * k], &batches);
    }
    flush(batches);
    for (int l = 0; l < queued; ++l) std::memcpy(&scratch.extra[3 * std::size_t{queueSlot[l]}], &out[3 * l], 3);
    queued = 0;
  };
  PhongQueue firstSamples;  // the first sample's shading, straight into the image
  for (int y = rect.y0; y < rect.y1; ++y) {
    std::uint8_t* row = image.pixel(tx, ty + y);
    for (int x0 = rect.x0; x0 < std::min(rect.x1, tw); x0 += kLanes) {
      const int n = std::min(kLanes, tw - x0);
      const std::size_t at = static_cast<std::size_t>(y) * kTileSize + x0;
      const std::uint32_t* first = &planes[0]->id[at];
      std::uint32_t edge = 0;  // lanes whose samples do not all show the same
      for (int s = 1; s < samples; ++s) edge |= ~sameIds(&planes[s]->id[at], first);
      edge &= lanesBelow(n);
      shaded += shadeSegment(first, n, RowCentres{tx + x0, ty + y}, row + 3 * x0, &firstSamples);
      for (std::uint32_t m = edge; m; m &= m - 1) {
        const int l = __builtin_ctz(m);
        scratch.edges[edges] = static_cast<std::uint16_t>(at + l);
        std::uint32_t* source = &scratch.sources[edges * perSample];
        ++edges;
        // The first sample's bytes (or the background) will be in the image: copied to the slot once the
        // first samples' queue is flushed.
        const std::uint32_t firstSlot = first[l] == kNoTriangle ? 0 : static_cast<std::uint32_t>(slots++);
        source[0] = firstSlot;
        for (int s = 1; s < samples; ++s) {
          const std::uint32_t id = planes[s]->id[at + l];
          if (id == first[l]) {
            source[s] = firstSlot;
            continue;
          }
          if (id == kNoTriangle) {
            source[s] = 0;
            continue;
          }
          int e = 1;
          while (e < s && planes[e]->id[at + l] != id) ++e;
          if (e < s) {
            source[s] = source[e];
            continue;
          }
          source[s] = static_cast<std::uint32_t>(slots++);
          queueIds[queued] = id;
          queueX[queued] = static_cast<float>(tx + x0 + l) + 0.5f;
          queueY[queued] = static_cast<float>(ty + y) + 0.5f;
          queueSlot[queued] = source[s];
          if (++queued == kQueue) flushExtra();
        }
      }
    }
  }
  flushExtra();
  flush(firstSamples);
  for (std::size_t i = 0; i < edges; ++i) {
    const std::uint32_t firstSlot = scratch.sources[i * perSample];
    if (firstSlot)
      std::memcpy(&scratch.extra[3 * std::size_t{firstSlot}],
                  image.pixel(tx + scratch.edges[i] % kTileSize, ty + scratch.edges[i] / kTileSize), 3);
  }
  const std::uint8_t* extra = scratch.extra.data();
  for (std::size_t i = 0; i < edges; ++i) {
    std::uint8_t* pixel = image.pixel(tx + scratch.edges[i] % kTileSize, ty + scratch.edges[i] / kTileSize);
    resolvePixel(extra, &scratch.sources[i * perSample], samples, space, pixel);
  }
  return shaded;
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
