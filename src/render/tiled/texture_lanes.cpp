// The texture sampler on lanes (texture_lanes.h).
#include "render/tiled/texture_lanes.h"

namespace phong::render {
inline namespace PHONG_SIMD_NAMESPACE {

namespace {

// sampleLanes with its wrap mode and colour space: kCommon's copy has them as constants (repeat, linear:
// its switches folded away), the other reads them from the sampler. Out of line, each: inlined as one
// copy, the avx2 target was slower (docs/performance.md).
template <bool kCommon>
[[gnu::noinline]] lighting::Vec3<simd::Float> sampleIn(const texture::Sampler& s, const UvLanes& uv) {
  using simd::Float;
  using namespace texture_lanes;
  const TextureWrap wrapMode = kCommon ? TextureWrap::Repeat : s.wrap;
  const ColorSpace space = kCommon ? ColorSpace::Linear : s.space;
  const std::vector<MipLevel>& levels = *s.levels;
  texture_lanes::LevelLanes level;
  // The level of each lane: one for all of them (the common case) by broadcasts, else lane by lane.
  auto levelAt = [&](const Float& index) PHONG_SIMD_LAMBDA {
    const float first = index[0];
    if (simd::all(index == Float(first))) {
      const MipLevel& m = levels[static_cast<std::size_t>(first)];
      for (int l = 0; l < Float::kLanes; ++l) {
        level.texels[l] = m.texels.data();
        level.width[l] = m.width;
      }
      level.same = true;
      level.w = Float(static_cast<float>(m.width));
      level.h = Float(static_cast<float>(m.height));
      level.inverseW = Float(1.0f / static_cast<float>(m.width));
      level.inverseH = Float(1.0f / static_cast<float>(m.height));
      return;
    }
    float width[Float::kLanes], height[Float::kLanes];
    for (int l = 0; l < Float::kLanes; ++l) {
      const MipLevel& m = levels[static_cast<std::size_t>(index[l])];
      level.texels[l] = m.texels.data();
      level.width[l] = m.width;
      width[l] = static_cast<float>(m.width);
      height[l] = static_cast<float>(m.height);
    }
    level.same = false;
    level.w = Float::load(width);
    level.h = Float::load(height);
    level.inverseW = Float(1.0f) / level.w;
    level.inverseH = Float(1.0f) / level.h;
  };
  if (s.filter != TextureFilter::Trilinear) {
    levelAt(Float(0.0f));
    return filterLevel(wrapMode, space, level, uv, s.filter == TextureFilter::Nearest);
  }
  // λ = log2 ρ = ½·log2 ρ² (texture::levelOfDetail); λ <= 0 magnifies, λ >= q reads level q alone.
  const Float w0(static_cast<float>(levels[0].width)), h0(static_cast<float>(levels[0].height));
  const Float ax = uv.dudx * w0, bx = uv.dvdx * h0, ay = uv.dudy * w0, by = uv.dvdy * h0;
  const Float rho2 = simd::max(ax * ax + bx * bx, ay * ay + by * by);
  const Float raw = simd::map([](auto x) PHONG_SIMD_LAMBDA { return simd::log2(x); }, rho2) * Float(0.5f);
  const Float lod = simd::select(rho2 == rho2, raw, Float(0.0f));  // not a number: level 0, as the reference
  const Float q(static_cast<float>(levels.size() - 1));
  const Float clamped = simd::min(simd::max(lod, Float(0.0f)), q);
  const Float d1 = simd::floor(clamped);
  const Float f = simd::select(lod > Float(0.0f) && lod < q, clamped - d1, Float(0.0f));
  levelAt(d1);
  const lighting::Vec3<Float> t1 = filterLevel(wrapMode, space, level, uv, false);
  if (simd::all(f == Float(0.0f))) return t1;
  levelAt(simd::min(d1 + Float(1.0f), q));
  const lighting::Vec3<Float> t2 = filterLevel(wrapMode, space, level, uv, false);
  const Float one(1.0f);
  return t1 * (one - f) + t2 * f;
}

}  // namespace

lighting::Vec3<simd::Float> sampleLanes(const texture::Sampler& s, const UvLanes& uv) {
  if (s.wrap == TextureWrap::Repeat && s.space == ColorSpace::Linear) return sampleIn<true>(s, uv);
  return sampleIn<false>(s, uv);
}

}  // namespace PHONG_SIMD_NAMESPACE
}  // namespace phong::render
