// The tiled renderer's shading record: what a visible pixel needs from its triangle, declared once.
//
// A shading mode interpolates an attribute set (the varyings it needs, 1/w first). From the set follow the
// record's layout (here), the setup of its planes (attribute_planes.h: each component's value at vertex 0
// and its gradient per pixel) and the interpolation at a pixel (tile_shading.cpp: plane(component) /
// plane(1/w)). Adding an attribute — texture coordinates, a vertex colour — is an enumerator, its
// component count and where a vertex keeps it (component()); the layout, the planes and the interpolation
// follow.
//
// A record, in floats:
//   [xRef, yRef]                 where the planes' values are taken (vertex 0, snapped)
//   3 per component of the set   value, d/dx, d/dy          (Heckbert and Moreton 1991)
//   Phong only: the face's cross product (3) and the normal sign (1): the fallback where the interpolated
//   normals cancel, normalised only where it is used (rarely).
#pragma once

#include "core/fast_path.h"

#include <array>
#include <cstdint>

#include "pipeline/viewport.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {  // one copy per SIMD target

using pipeline::ScreenVertex;

enum class Attribute : std::uint8_t {
  InvW,      // 1/w under perspective, 1 for screen-space interpolation: the divisor of every other plane
  Position,  // pWorld
  Normal,    // sign·nWorld (sign −1 for a back face lit from behind: the planes of −n are those of n negated)
  Color,     // Gouraud's clamped vertex colour (with maps: the primary colour)
  Secondary, // with maps: Gouraud's and flat's clamped secondary (specular) colour
  TexCoord,  // (u, v)
};

constexpr int componentCount(Attribute a) {
  return a == Attribute::InvW ? 1 : a == Attribute::TexCoord ? 2 : 3;
}

// Component c of attribute a at vertex s, as the planes take it: already multiplied by the vertex's 1/w
// (perspective) or by 1.
inline float component(const ScreenVertex& s, Attribute a, int c, float sign, bool perspective) {
  const float w = perspective ? s.invW : 1.0f;
  switch (a) {
    case Attribute::InvW: return w;
    case Attribute::Position: return s.v.pWorld[c] * w;
    case Attribute::Normal: return (sign * s.v.nWorld[c]) * w;
    case Attribute::Color: return s.v.color[c] * w;
    case Attribute::Secondary: return s.v.secondary[c] * w;
    case Attribute::TexCoord: return s.v.uv[c] * w;
  }
  return 0.0f;
}

// The attributes a shading mode interpolates, 1/w first.
struct AttributeSet {
  std::array<Attribute, 4> attributes{};
  int count = 0;
  bool faceNormal = false;  // the record also carries the face's cross product and the normal sign

  constexpr int components() const {
    int n = 0;
    for (int i = 0; i < count; ++i) n += componentCount(attributes[i]);
    return n;
  }
  // The index of attribute a's first component (1/w is 0), or −1 when the set lacks it.
  constexpr int first(Attribute a) const {
    int n = 0;
    for (int i = 0; i < count; ++i) {
      if (attributes[i] == a) return n;
      n += componentCount(attributes[i]);
    }
    return -1;
  }
  constexpr bool operator==(const AttributeSet&) const = default;
};

// Phong: per pixel, the model at the interpolated position with the interpolated normal.
inline constexpr AttributeSet kPhongAttributes{{Attribute::InvW, Attribute::Position, Attribute::Normal}, 3, true};
// Gouraud, and flat (whose colour is a constant plane over a constant 1/w of 1): the colour.
inline constexpr AttributeSet kColorAttributes{{Attribute::InvW, Attribute::Color}, 2, false};
// With texture maps, the same and the texture coordinates; Gouraud and flat keep OpenGL's primary and
// secondary colours apart (render/shading.h, SeparateColors); flat's are constant over the true 1/w, which
// the coordinates need.
inline constexpr AttributeSet kPhongTexturedAttributes{
    {Attribute::InvW, Attribute::Position, Attribute::Normal, Attribute::TexCoord}, 4, true};
inline constexpr AttributeSet kColorTexturedAttributes{
    {Attribute::InvW, Attribute::Color, Attribute::Secondary, Attribute::TexCoord}, 4, false};

// Where things are in a record of attribute set `set`.
struct RecordLayout {
  static constexpr int kXRef = 0, kYRef = 1;
  static constexpr int kPlanes = 2;  // component k's plane: kPlanes + 3k .. + 2
  int faceCross = -1;                // 3 floats, or −1
  int normalSign = -1;
  int floats = 0;

  static constexpr RecordLayout of(const AttributeSet& set) {
    RecordLayout r;
    r.floats = kPlanes + 3 * set.components();
    if (set.faceNormal) {
      r.faceCross = r.floats;
      r.normalSign = r.floats + 3;
      r.floats += 4;
    }
    return r;
  }
};

inline constexpr RecordLayout kPhongRecord = RecordLayout::of(kPhongAttributes);
inline constexpr RecordLayout kColorRecord = RecordLayout::of(kColorAttributes);
inline constexpr RecordLayout kPhongTexturedRecord = RecordLayout::of(kPhongTexturedAttributes);
inline constexpr RecordLayout kColorTexturedRecord = RecordLayout::of(kColorTexturedAttributes);

// A frame whose parts are all Gouraud or flat keeps its records this size, a Phong-shaded part makes every
// record kPhongRecord.floats, a textured part kTexturedRecordFloats: a colour record in one cache line moves
// half the memory.
inline constexpr int kColorRecordFloats = 16;
static_assert(kColorRecord.floats <= kColorRecordFloats && kColorRecordFloats * sizeof(float) == 64);
inline constexpr int kMaxRecordFloats = kPhongRecord.floats > kColorRecordFloats ? kPhongRecord.floats : kColorRecordFloats;
inline constexpr int kTexturedRecordFloats =
    kPhongTexturedRecord.floats > kColorTexturedRecord.floats ? kPhongTexturedRecord.floats : kColorTexturedRecord.floats;

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
