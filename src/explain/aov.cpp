// Per-term images (include/phong/aov.h): the reference frame (render/scanline_frame.h) with an observer
// that evaluates the equation's terms for each written pixel, by the same function that colours it
// (lighting::evaluate), at the same point with the same normal.
#include "phong/aov.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "phong/error.h"
#include "render/prepared_scene.h"
#include "render/scanline_frame.h"
#include "render/surface_geometry.h"

namespace phong {

namespace {

using lighting::Reflection;
using lighting::Vec3;
using render::PreparedPart;
using render::PreparedScene;
using render::ShadeContext;
using render::TriangleConstants;

glm::vec3 toGlm(const Vec3<float>& v) { return {v.x, v.y, v.z}; }

struct Terms {
  glm::vec3 emission{0.0f}, ambient{0.0f}, diffuse{0.0f}, specular{0.0f};
};

Terms termsAt(const ShadeContext& ctx, const glm::vec3& P, const glm::vec3& N) {
  const Reflection<float> r = render::reflectionAt(ctx, P, N);  // the renderer's own copy
  return {toGlm(r.emission), toGlm(r.globalAmbient + r.ambient), toGlm(r.diffuse), toGlm(r.specular)};
}

// The barycentric weights of P in the world-space triangle (a, b, c), in double (Gouraud's interpolated
// terms: the same weights the colours are interpolated with, whatever clipping did to the triangle).
glm::dvec3 barycentric(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::dvec3 v0 = glm::dvec3(b) - glm::dvec3(a), v1 = glm::dvec3(c) - glm::dvec3(a),
                   v2 = glm::dvec3(p) - glm::dvec3(a);
  const double d00 = glm::dot(v0, v0), d01 = glm::dot(v0, v1), d11 = glm::dot(v1, v1);
  const double d20 = glm::dot(v2, v0), d21 = glm::dot(v2, v1), den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0.0)) return {1.0, 0.0, 0.0};
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1.0 - v - w, v, w};
}

struct AovObserver {
  const PreparedScene& prepared;
  AovBuffers& out;

  std::size_t part = 0, index = 0;  // the triangle being drawn
  TriangleConstants k;
  Terms flat;  // flat: the terms at the triangle's flat point
  // Flat and Gouraud: the world-space vertices of part `verticesPart` (none yet: SIZE_MAX) and, for
  // Gouraud, the terms at every one of them, front and back.
  std::size_t verticesPart = SIZE_MAX;
  std::vector<pipeline::ClipVertex> vertices;
  std::vector<Terms> vertexTerms[2];
  std::vector<glm::vec3> noBackColors;

  AovObserver(const PreparedScene& p, AovBuffers& o) : prepared(p), out(o) {}

  const ShadeContext context(bool back) const { return prepared.shadeContext(prepared.parts[part], back); }

  void triangle(std::size_t p, std::size_t t, const TriangleConstants& constants) {
    part = p;
    index = t;
    k = constants;
    const PreparedPart& pp = prepared.parts[p];
    if (pp.shading == Shading::Phong) return;
    if (verticesPart != p) {
      verticesPart = p;
      vertices.resize(pp.mesh->positions.size());
      render::processVertices(prepared, pp, 0, vertices.size(), vertices, noBackColors, false);
      if (pp.shading == Shading::Gouraud) {
        for (int side = 0; side < 2; ++side) {
          const ShadeContext ctx = context(side == 1);
          vertexTerms[side].resize(vertices.size());
          for (std::size_t i = 0; i < vertices.size(); ++i)
            vertexTerms[side][i] =
                termsAt(ctx, vertices[i].v.pWorld, (side == 1 ? -1.0f : 1.0f) * vertices[i].v.nWorld);
        }
      }
    }
    if (pp.shading == Shading::Flat) {
      const std::uint32_t* idx = &pp.mesh->indices[3 * t];
      const render::FlatPoint f = render::flatPoint(vertices[idx[0]].v.pWorld, vertices[idx[1]].v.pWorld,
                                                    vertices[idx[2]].v.pWorld, k.normalSign);
      flat = termsAt(context(k.back), f.pWorld, f.nWorld);
    }
  }

  void fragment(int x, int y) { ++out.coverage[static_cast<std::size_t>(y) * out.width + x]; }
  void sample(int, int, int, float, const std::uint8_t*) {}  // never: renderAovs draws with one sample

  void write(int x, int y, float z, const pipeline::Varyings& v, const glm::vec3& N, const glm::vec3&,
             const raster::SpanState&, const texture::Texels& texels) {
    const std::size_t i = static_cast<std::size_t>(y) * out.width + x;
    const PreparedPart& pp = prepared.parts[part];
    Terms t;
    switch (pp.shading) {
      case Shading::Phong: t = termsAt(context(k.back), v.pWorld, N); break;
      case Shading::Flat: t = flat; break;
      case Shading::Gouraud: {
        const std::uint32_t* idx = &pp.mesh->indices[3 * index];
        const glm::dvec3 b = barycentric(v.pWorld, vertices[idx[0]].v.pWorld, vertices[idx[1]].v.pWorld,
                                         vertices[idx[2]].v.pWorld);
        const std::vector<Terms>& vt = vertexTerms[k.back ? 1 : 0];
        auto mix = [&](glm::vec3 Terms::*m) {
          return glm::vec3(b.x * glm::dvec3(vt[idx[0]].*m) + b.y * glm::dvec3(vt[idx[1]].*m) +
                           b.z * glm::dvec3(vt[idx[2]].*m));
        };
        t = {mix(&Terms::emission), mix(&Terms::ambient), mix(&Terms::diffuse), mix(&Terms::specular)};
        break;
      }
    }
    // With maps each term is scaled by its texel, as the colour is (lighting::Reflection::modulated;
    // Gouraud and flat: kd for all of the primary colour).
    const glm::vec3 ka = pp.shading == Shading::Phong ? texels.ka : texels.kd;
    out.emission[i] = t.emission * texels.ke;
    out.ambient[i] = t.ambient * ka;
    out.diffuse[i] = t.diffuse * texels.kd;
    out.specular[i] = t.specular * texels.ks;
    out.albedo[i] = context(k.back).material.Md * texels.kd;
    out.uv[i] = glm::vec3(v.uv, 0.0f);  // 0 on a mesh without coordinates
    // The geometry by the one function every frame's GeometryOutputs come from (render/surface_geometry.h).
    const render::SurfaceGeometry g = render::surfaceGeometry(prepared, pp, index, k, z, v.pWorld, v.nWorld);
    out.normal[i] = g.normal;
    out.depth[i] = g.windowDepth;
    out.viewDepth[i] = g.viewDepth;
    out.objectId[i] = g.objectId;
    out.triangleId[i] = g.triangleId;
    out.covered[i] = 1;
  }
};

// A colour per id (or count) that neighbours can tell apart: the golden-ratio hue sequence.
glm::vec3 idColor(std::uint32_t id) {
  const float h = std::fmod(static_cast<float>(id) * 0.61803398875f + 0.13f, 1.0f) * 6.0f;
  const float s = 0.65f + 0.35f * static_cast<float>((id >> 3) % 2), v = 0.75f + 0.25f * static_cast<float>((id >> 4) % 2);
  const int sector = static_cast<int>(h) % 6;
  const float f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f), r = v * (1 - s * (1 - f));
  switch (sector) {
    case 0: return {v, r, p};
    case 1: return {q, v, p};
    case 2: return {p, v, r};
    case 3: return {p, q, v};
    case 4: return {r, p, v};
    default: return {v, p, q};
  }
}

void put(Image& image, std::size_t i, const glm::vec3& c) {
  image.rgb[3 * i] = lighting::quantize(c.r);
  image.rgb[3 * i + 1] = lighting::quantize(c.g);
  image.rgb[3 * i + 2] = lighting::quantize(c.b);
}

void appendU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}

void appendFloat(std::vector<std::uint8_t>& out, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  appendU32(out, bits);
}

}  // namespace

std::optional<Aov> aovFromName(const std::string& name) {
  for (Aov a : kAllAovs)
    if (name == aovName(a)) return a;
  return std::nullopt;
}

std::string aovNameList() {
  std::string list;
  for (Aov a : kAllAovs) list += (list.empty() ? "" : ", ") + std::string(aovName(a));
  return list;
}

namespace {

bool isIdBuffer(Aov aov) { return aov == Aov::ObjectId || aov == Aov::TriangleId || aov == Aov::Coverage; }

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

std::string aovFormProblem(Aov aov, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png" || ext == ".pfm" || (ext == ".u32" && isIdBuffer(aov))) return "";
  if (ext == ".u32")
    return std::string("the raw .u32 form is for object-id, triangle-id and coverage, not ") + aovName(aov) +
           " (use .png or .pfm)";
  return std::string("an AOV ") + aovName(aov) + " is written as .png or .pfm" + (isIdBuffer(aov) ? " or .u32" : "") +
         ", not '" + ext + "'";
}

const char* aovName(Aov aov) {
  switch (aov) {
    case Aov::Ambient: return "ambient";
    case Aov::Diffuse: return "diffuse";
    case Aov::Specular: return "specular";
    case Aov::Emission: return "emission";
    case Aov::Normal: return "normal";
    case Aov::Depth: return "depth";
    case Aov::ObjectId: return "object-id";
    case Aov::TriangleId: return "triangle-id";
    case Aov::Coverage: return "coverage";
    case Aov::Albedo: return "albedo";
    case Aov::Uv: return "uv";
  }
  return "?";
}

AovBuffers renderAovs(const Scene& scene) {
  PreparedScene prepared = render::prepareScene(scene);
  // The AOVs are never blended: each pixel's come from the triangle covering its centre, as without
  // multisampling (docs/aov.md), so they are drawn with one sample whatever render.samples says.
  prepared.settings.samples = 1;
  AovBuffers out;
  out.width = scene.image.width;
  out.height = scene.image.height;
  const std::size_t n = static_cast<std::size_t>(out.width) * out.height;
  for (auto* v : {&out.ambient, &out.diffuse, &out.specular, &out.emission, &out.normal, &out.albedo, &out.uv})
    v->assign(n, glm::vec3(0.0f));
  out.depth.assign(n, 1.0f);
  out.viewDepth.assign(n, std::numeric_limits<float>::infinity());
  out.objectId.assign(n, kNoId);
  out.triangleId.assign(n, kNoId);
  out.coverage.assign(n, 0);
  out.covered.assign(n, 0);
  Image image;
  image.resize(out.width, out.height);
  render::ScanlineBuffers buffers;
  RenderStats stats;
  AovObserver observer(prepared, out);
  render::drawScanlineFrame(prepared, image.view(), buffers, stats, observer);
  return out;
}

bool isGeometricAov(Aov a) { return a == Aov::Normal || a == Aov::Depth || a == Aov::ObjectId || a == Aov::TriangleId; }

const Image& renderGeometryAovs(Renderer& renderer, int width, int height, AovBuffers& out) {
  out.width = width;
  out.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  out.depth.resize(n);
  out.viewDepth.resize(n);
  out.objectId.resize(n);
  out.triangleId.resize(n);
  out.normal.resize(n);
  const Image& image = renderer.render({out.viewDepth, out.objectId, out.triangleId, out.normal, out.depth});
  out.covered.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.covered[i] = out.objectId[i] != kNoId;
  return image;
}

const Image& renderImageAndAovs(Renderer& renderer, const Scene& scene, std::span<const Aov> wanted, AovBuffers& out) {
  if (!std::all_of(wanted.begin(), wanted.end(), isGeometricAov)) out = renderAovs(scene);
  return renderGeometryAovs(renderer, scene.image.width, scene.image.height, out);
}

AovBuffers renderAovs(const Scene& scene, std::span<const Aov> wanted) {
  if (wanted.empty() || !std::all_of(wanted.begin(), wanted.end(), isGeometricAov)) return renderAovs(scene);
  // The reference frame with its geometry beside its colours: surfaceGeometry's values, as renderAovs' own
  // observer writes them, at the triangle nearest at each pixel centre of the one-sample frame.
  Scene oneSample = scene;  // the geometry is the one-sample frame's: no colours of samples to draw beside it
  oneSample.render.samples = 1;
  Renderer reference(oneSample, {Rasterizer::Scanline, 1, std::nullopt});
  AovBuffers out;
  renderGeometryAovs(reference, scene.image.width, scene.image.height, out);
  return out;
}

Image aovImage(const AovBuffers& b, Aov aov) {
  Image image;
  image.resize(b.width, b.height);
  const std::size_t n = static_cast<std::size_t>(b.width) * b.height;
  float zMin = 1.0f, zMax = 0.0f;
  if (aov == Aov::Depth)
    for (std::size_t i = 0; i < n; ++i)
      if (b.covered[i]) zMin = std::min(zMin, b.depth[i]), zMax = std::max(zMax, b.depth[i]);
  for (std::size_t i = 0; i < n; ++i) {
    if (aov == Aov::Coverage) {
      // 0 black, 1 mid grey, 2 yellow, 3 and more red: a seam (0) or an overlap (2) stands out.
      const std::uint32_t c = b.coverage[i];
      put(image, i, c == 0 ? glm::vec3(0.0f) : c == 1 ? glm::vec3(0.5f) : c == 2 ? glm::vec3(1, 0.85f, 0) : glm::vec3(1, 0, 0));
      continue;
    }
    if (!b.covered[i]) continue;  // background: black
    switch (aov) {
      case Aov::Ambient: put(image, i, b.ambient[i]); break;
      case Aov::Diffuse: put(image, i, b.diffuse[i]); break;
      case Aov::Specular: put(image, i, b.specular[i]); break;
      case Aov::Emission: put(image, i, b.emission[i]); break;
      case Aov::Normal: put(image, i, 0.5f * (b.normal[i] + glm::vec3(1.0f))); break;
      case Aov::Depth: {
        // Nearest white, farthest 20% grey, so the farthest surface is still told from the background.
        const float t = zMax > zMin ? (b.depth[i] - zMin) / (zMax - zMin) : 0.0f;
        put(image, i, glm::vec3(1.0f - 0.8f * t));
        break;
      }
      case Aov::ObjectId: put(image, i, idColor(b.objectId[i])); break;
      case Aov::TriangleId: put(image, i, idColor(b.triangleId[i])); break;
      case Aov::Coverage: break;
      case Aov::Albedo: put(image, i, b.albedo[i]); break;
      case Aov::Uv: put(image, i, glm::vec3(glm::fract(glm::vec2(b.uv[i])), 0.0f)); break;
    }
  }
  return image;
}

void writeAov(const std::string& path, const AovBuffers& b, Aov aov) {
  if (const std::string problem = aovFormProblem(aov, path); !problem.empty())
    throw Error(ErrorCode::Output, path, "", problem);
  const std::string ext = lowerExtension(path);
  const std::size_t n = static_cast<std::size_t>(b.width) * b.height;
  if (ext == ".png") return writePng(path, aovImage(b, aov));
  std::vector<std::uint8_t> bytes;
  if (ext == ".pfm") {
    // Portable Float Map: "PF" (3 channels) or "Pf" (1), size, −1 = little-endian; rows bottom to top.
    const bool one = aov == Aov::Depth || isIdBuffer(aov);
    const std::string header = std::string(one ? "Pf" : "PF") + "\n" + std::to_string(b.width) + " " +
                               std::to_string(b.height) + "\n-1.0\n";
    bytes.assign(header.begin(), header.end());
    bytes.reserve(header.size() + n * (one ? 4 : 12));
    for (int y = b.height - 1; y >= 0; --y)
      for (int x = 0; x < b.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * b.width + x;
        switch (aov) {
          case Aov::Ambient:
          case Aov::Diffuse:
          case Aov::Specular:
          case Aov::Emission:
          case Aov::Normal:
          case Aov::Albedo:
          case Aov::Uv: {
            const glm::vec3& c = aov == Aov::Ambient    ? b.ambient[i]
                                 : aov == Aov::Diffuse  ? b.diffuse[i]
                                 : aov == Aov::Specular ? b.specular[i]
                                 : aov == Aov::Emission ? b.emission[i]
                                 : aov == Aov::Albedo   ? b.albedo[i]
                                 : aov == Aov::Uv       ? b.uv[i]
                                                        : b.normal[i];
            appendFloat(bytes, c.r);
            appendFloat(bytes, c.g);
            appendFloat(bytes, c.b);
            break;
          }
          case Aov::Depth: appendFloat(bytes, b.depth[i]); break;
          case Aov::ObjectId: appendFloat(bytes, b.objectId[i] == kNoId ? -1.0f : static_cast<float>(b.objectId[i])); break;
          case Aov::TriangleId: appendFloat(bytes, b.triangleId[i] == kNoId ? -1.0f : static_cast<float>(b.triangleId[i])); break;
          case Aov::Coverage: appendFloat(bytes, static_cast<float>(b.coverage[i])); break;
        }
      }
  } else {  // .u32 (aovFormProblem allows nothing else)
    const char magic[8] = {'P', 'H', 'O', 'N', 'G', 'U', '3', '2'};
    bytes.assign(magic, magic + 8);
    appendU32(bytes, static_cast<std::uint32_t>(b.width));
    appendU32(bytes, static_cast<std::uint32_t>(b.height));
    const std::vector<std::uint32_t>& v = aov == Aov::ObjectId ? b.objectId : aov == Aov::TriangleId ? b.triangleId : b.coverage;
    for (std::size_t i = 0; i < n; ++i) appendU32(bytes, v[i]);
  }
  writeFileAtomic(path, bytes);
}

}  // namespace phong
