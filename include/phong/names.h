// phong/names.h — the names the scene format gives the enumerated settings and the primitives
// (docs/scene-format.md), and the rasterizers' and SIMD targets' (`--rasterizer`, `--simd`), in one place: the parser reads them, the
// scene writer, the CLI, explain and the viewer write or offer them.
#pragma once

#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "phong/mesh.h"
#include "phong/render.h"
#include "phong/scene.h"

namespace phong {

// EnumNames<E>::kind is what the value is called in messages; names lists every value with its name.
template <class E>
struct EnumNames;

#define PHONG_ENUM_NAMES(Type, kindName, ...)                                   \
  template <>                                                                   \
  struct EnumNames<Type> {                                                      \
    static constexpr std::string_view kind = kindName;                          \
    static constexpr std::pair<std::string_view, Type> names[] = {__VA_ARGS__}; \
  }

PHONG_ENUM_NAMES(Shading, "shading", {"flat", Shading::Flat}, {"gouraud", Shading::Gouraud},
                 {"phong", Shading::Phong});
#define PHONG_MODEL_NAME(Type, name) {name, LightingModel::Type},
template <>
struct EnumNames<LightingModel> {
  static constexpr std::string_view kind = "lighting model";
  static constexpr std::pair<std::string_view, LightingModel> names[] = {
      PHONG_LIGHTING_MODELS(PHONG_MODEL_NAME)};
};
#undef PHONG_MODEL_NAME
PHONG_ENUM_NAMES(Interpolation, "interpolation", {"perspective", Interpolation::Perspective},
                 {"screen", Interpolation::Screen});
PHONG_ENUM_NAMES(Viewer, "viewer", {"local", Viewer::Local}, {"infinite", Viewer::Infinite});
PHONG_ENUM_NAMES(CullMode, "cull mode", {"back", CullMode::Back}, {"front", CullMode::Front},
                 {"none", CullMode::None});
PHONG_ENUM_NAMES(NormalMode, "normal mode", {"auto", NormalMode::Auto}, {"file", NormalMode::File},
                 {"average", NormalMode::Average}, {"area", NormalMode::Area}, {"angle", NormalMode::Angle});
PHONG_ENUM_NAMES(Projection, "projection", {"perspective", Projection::Perspective},
                 {"orthographic", Projection::Orthographic});
PHONG_ENUM_NAMES(CameraConvention, "camera convention", {"opengl", CameraConvention::OpenGL},
                 {"opencv", CameraConvention::OpenCV});
PHONG_ENUM_NAMES(LightType, "light type", {"point", LightType::Point}, {"directional", LightType::Directional},
                 {"spot", LightType::Spot});
PHONG_ENUM_NAMES(PrimitiveKind, "primitive", {"sphere", PrimitiveKind::Sphere}, {"cube", PrimitiveKind::Cube},
                 {"plane", PrimitiveKind::Plane}, {"torus", PrimitiveKind::Torus});
PHONG_ENUM_NAMES(Rasterizer, "rasterizer", {"tiled", Rasterizer::Tiled}, {"scanline", Rasterizer::Scanline});
PHONG_ENUM_NAMES(SimdTarget, "SIMD target", {"scalar", SimdTarget::Scalar}, {"sse4", SimdTarget::Sse4},
                 {"avx2", SimdTarget::Avx2}, {"avx512", SimdTarget::Avx512}, {"neon", SimdTarget::Neon},
                 {"simd128", SimdTarget::Simd128}, {"native", SimdTarget::Native});
PHONG_ENUM_NAMES(TextureWrap, "texture wrap", {"repeat", TextureWrap::Repeat}, {"clamp", TextureWrap::Clamp},
                 {"mirror", TextureWrap::Mirror});
PHONG_ENUM_NAMES(TextureFilter, "texture filter", {"trilinear", TextureFilter::Trilinear},
                 {"bilinear", TextureFilter::Bilinear}, {"nearest", TextureFilter::Nearest});
PHONG_ENUM_NAMES(ColorSpace, "colour space", {"linear", ColorSpace::Linear}, {"srgb", ColorSpace::Srgb});

#undef PHONG_ENUM_NAMES

// The format's name of a value ("?" for a value outside the enumeration).
template <class E>
constexpr std::string_view nameOf(E value) {
  for (const auto& [name, v] : EnumNames<E>::names)
    if (v == value) return name;
  return "?";
}

// The value with that name, if any.
template <class E>
std::optional<E> fromName(std::string_view name) {
  for (const auto& [n, v] : EnumNames<E>::names)
    if (n == name) return v;
  return std::nullopt;
}

// "unknown shading 'x' (expected flat, gouraud or phong)": what a name that is none of E's gets.
template <class E>
std::string unknownNameMessage(std::string_view name) {
  std::string expected;
  constexpr std::size_t n = std::size(EnumNames<E>::names);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) expected += i + 1 == n ? " or " : ", ";
    expected += EnumNames<E>::names[i].first;
  }
  return "unknown " + std::string(EnumNames<E>::kind) + " '" + std::string(name) + "' (expected " + expected + ")";
}

// Name → value, e.g. for a command-line parser's checked transformer.
template <class E>
std::map<std::string, E> nameMap() {
  std::map<std::string, E> m;
  for (const auto& [n, v] : EnumNames<E>::names) m.emplace(std::string(n), v);
  return m;
}

}  // namespace phong
