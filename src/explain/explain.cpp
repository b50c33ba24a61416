// Explaining one pixel (include/phong/explain.h): the reference frame (render/scanline_frame.h) runs with
// an observer that keeps what is finally written at the pixel, then each term is evaluated again by the
// same functions (lighting::evaluateLight / evaluate, render::shadePoint) with the same inputs.
#include "phong/explain.h"

#include <algorithm>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>

#include "phong/error.h"
#include "phong/render.h"
#include "render/prepared_scene.h"
#include "render/resolve.h"
#include "render/scanline_frame.h"
#include "texture/color_space.h"

namespace phong {

namespace {

using lighting::Vec3;
using render::PreparedPart;
using render::PreparedScene;
using render::ShadeContext;
using render::TriangleConstants;

glm::vec3 toGlm(const Vec3<float>& v) { return {v.x, v.y, v.z}; }

// What the observer keeps of the last write at the pixel (the walk's state is copied: its pointers live
// only while the triangle is rasterized).
struct Captured {
  bool hit = false;
  std::size_t part = 0, triangle = 0;
  TriangleConstants k;
  float z = 1;
  pipeline::Varyings v{};
  glm::vec3 N{0.0f}, color{0.0f};
  pipeline::ScreenVertex sorted[3]{};
  int leftFrom = 0, leftTo = 0, rightFrom = 0, rightTo = 0;
  raster::detail::SpanEnd l{}, r{};
  double s = 0;
  float w = 1;
  texture::Texels texels;  // the maps' factors the renderer used
};

struct PixelObserver {
  int x, y;
  Captured captured;  // the last write at the pixel
  // Multisampling: every shading of a piece at the pixel's centre, in order, and per sample the shading whose
  // bytes it finally holds (−1: none, the background) with its depth.
  std::vector<Captured> shadings;
  struct SampleHit {
    int shading = -1;
    float z = 1.0f;
  };
  std::vector<SampleHit> sampleHits;
  std::size_t part = 0, index = 0;  // the triangle being drawn
  TriangleConstants k;

  void triangle(std::size_t p, std::size_t t, const TriangleConstants& constants) {
    part = p;
    index = t;
    k = constants;
  }
  void fragment(int, int) {}
  void write(int px, int py, float z, const pipeline::Varyings& v, const glm::vec3& N, const glm::vec3& color,
             const raster::SpanState& span, const texture::Texels& texels) {
    if (px != x || py != y) return;
    Captured& c = captured;
    c.hit = true;
    c.part = part;
    c.triangle = index;
    c.k = k;
    c.z = z;
    c.v = v;
    c.N = N;
    c.color = color;
    for (int i = 0; i < 3; ++i) c.sorted[i] = *span.sorted[i];
    c.leftFrom = span.left->from;
    c.leftTo = span.left->to;
    c.rightFrom = span.right->from;
    c.rightTo = span.right->to;
    c.l = span.l;
    c.r = span.r;
    c.s = span.s;
    c.w = span.w;
    c.texels = texels;
    shadings.push_back(c);
  }
  void sample(int px, int py, int s, float z, const std::uint8_t*) {
    if (px != x || py != y) return;
    sampleHits[static_cast<std::size_t>(s)] = {static_cast<int>(shadings.size()) - 1, z};
  }
};

// The model at one point, term by term, by the functions that render it.
// `material`: the scene's material drawn (for the model's parameters as set), or nullptr for the default
// material.
ShadingPointExplanation explainPoint(const PreparedScene& scene, const ShadeContext& ctx, const Material* material,
                                     const glm::vec3& P, const glm::vec3& N) {
  ShadingPointExplanation e;
  const LightingModelInfo& model = lightingModelInfo(ctx.model);
  e.P = P;
  e.N = N;
  e.E = render::eyeDirection(ctx, P);
  e.Ma = ctx.material.Ma;
  e.Md = ctx.material.Md;
  e.Ms = ctx.material.Ms;
  e.Me = ctx.material.Me;
  e.Msh = ctx.material.Msh;
  for (const LightingModelParameter& parameter : model.parameters) {
    ModelParameterExplanation q;
    q.name = parameter.name;
    q.value = parameter.defaultValue;
    if (material)
      if (const auto it = material->parameters.find(parameter.name); it != material->parameters.end()) {
        q.value = it->second;
        q.isDefault = false;
      }
    e.parameters.push_back(q);
  }
  e.Ga = ctx.Ga;
  const Vec3<float> p = render::toLighting(P), n = render::toLighting(N), eye = render::toLighting(e.E);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const lighting::LightSource& light = scene.lights[i];
    const lighting::LightTerms<float> t = lighting::evaluateLight<float>(ctx.model, light, ctx.material, p, n, eye);
    LightExplanation l;
    l.index = static_cast<int>(i);
    l.type = light.type;
    l.La = light.La;
    l.Ld = light.Ld;
    l.Ls = light.Ls;
    l.kc = light.kc;
    l.kl = light.kl;
    l.kq = light.kq;
    l.L = toGlm(t.L);
    l.LV = t.LV;
    l.att = t.att;
    l.spot = t.spot;
    l.NdotL = t.NdotL;
    l.NdotLClamped = std::max(t.NdotL, 0.0f);
    l.R = toGlm(t.R);
    l.RdotE = t.RdotE;
    l.RdotEClamped = std::max(t.RdotE, 0.0f);
    l.specularFactor = t.f;
    l.diffuseFactor = t.diffuseWeight;
    for (std::size_t q = 0; q < model.quantities.size(); ++q)
      l.quantities.push_back({std::string(model.quantities[q].name), std::string(model.quantities[q].formula),
                              t.quantities[q]});
    l.ambient = toGlm(t.ambient);
    l.diffuse = toGlm(t.diffuse);
    l.specular = toGlm(t.specular);
    e.lights.push_back(l);
  }
  const lighting::Reflection<float> r = render::reflectionAt(ctx, P, N);  // the renderer's own copy
  e.emission = toGlm(r.emission);
  e.globalAmbient = toGlm(r.globalAmbient);
  e.ambient = toGlm(r.ambient);
  e.diffuse = toGlm(r.diffuse);
  e.specular = toGlm(r.specular);
  e.sum = toGlm(r.total());
  e.clamped = toGlm(lighting::clampColor(r.total()));
  return e;
}

const char kVertexNames[3] = {'A', 'B', 'C'};

// Each map's lookup at the pixel, by the renderer's sampler with its trace (texture/sampling.h); the
// factors are the ones the renderer used (captured).
void explainTexels(const ShadeContext& ctx, const Material& material, const Captured& c, Interpolation interpolation,
                   PixelExplanation& e) {
  e.textured = true;
  e.uv = c.v.uv;
  const texture::UvDerivatives d = texture::derivativesAt(
      render::screenUvPlanes(c.sorted[0], c.sorted[1], c.sorted[2], interpolation == Interpolation::Perspective),
      static_cast<float>(e.x) + 0.5f, static_cast<float>(e.y) + 0.5f);
  e.uvdx = d.dx;
  e.uvdy = d.dy;
  e.kd = c.texels.kd;
  e.ka = c.texels.ka;
  e.ks = c.texels.ks;
  e.ke = c.texels.ke;
  const std::pair<const char*, const texture::Sampler*> maps[] = {
      {"diffuseMap", &ctx.maps.kd}, {"ambientMap", &ctx.maps.ka}, {"specularMap", &ctx.maps.ks}, {"emissionMap", &ctx.maps.ke}};
  const TextureMap* sources[] = {&material.diffuseMap, &material.ambientMap, &material.specularMap, &material.emissionMap};
  const auto& values = texelValues().value[static_cast<std::size_t>(ctx.maps.kd ? ctx.maps.kd.space : ColorSpace::Linear)];
  for (int m = 0; m < 4; ++m) {
    const texture::Sampler& s = *maps[m].second;
    if (!s) continue;
    TexelExplanation t;
    t.map = maps[m].first;
    const TextureMap& source = m == 1 && !material.ambientMap.texture ? material.diffuseMap : *sources[m];
    if (m == 1 && !material.ambientMap.texture) t.map = "ambientMap (the diffuse map)";
    t.image = source.texture ? source.texture->name() : source.path;
    t.width = (*s.levels)[0].width;
    t.height = (*s.levels)[0].height;
    t.filter = s.filter;
    t.wrap = s.wrap;
    texture::SampleTrace trace;
    t.value = texture::sample(s, c.v.uv, d, &trace);
    t.lod = trace.lod;
    t.levels = trace.levels;
    t.levelWeight = trace.levelWeight;
    for (int l = 0; l < trace.levels; ++l) {
      t.level[l] = trace.level[l];
      TexelExplanation::Footprint& f = t.footprint[l];
      f.x0 = trace.x[l][0];
      f.x1 = trace.x[l][1];
      f.y0 = trace.y[l][0];
      f.y1 = trace.y[l][1];
      f.alpha = trace.alpha[l];
      f.beta = trace.beta[l];
      const MipLevel& level = (*s.levels)[static_cast<std::size_t>(trace.level[l])];
      const int xs[4] = {f.x0, f.x1, f.x0, f.x1}, ys[4] = {f.y0, f.y0, f.y1, f.y1};
      for (int q = 0; q < 4; ++q) {
        const std::uint32_t texel = level.at(xs[q], ys[q]);
        f.texels[q] = glm::vec3(values[texel & 0xffu], values[(texel >> 8) & 0xffu], values[(texel >> 16) & 0xffu]);
      }
    }
    e.texels.push_back(t);
  }
}

// Phong shading with maps: each term times its factor, as the renderer sums them
// (lighting::Reflection::modulated).
void modulatePoint(ShadingPointExplanation& p, const PixelExplanation& e) {
  for (LightExplanation& l : p.lights) {
    l.ambient *= e.ka;
    l.diffuse *= e.kd;
    l.specular *= e.ks;
  }
  lighting::Reflection<float> r;
  r.emission = render::toLighting(p.emission);
  r.globalAmbient = render::toLighting(p.globalAmbient);
  r.ambient = render::toLighting(p.ambient);
  r.diffuse = render::toLighting(p.diffuse);
  r.specular = render::toLighting(p.specular);
  const Vec3<float> sum = r.modulated(render::toLighting(e.ke), render::toLighting(e.ka), render::toLighting(e.kd),
                                      render::toLighting(e.ks));
  p.emission *= e.ke;
  p.globalAmbient *= e.ka;
  p.ambient *= e.ka;
  p.diffuse *= e.kd;
  p.specular *= e.ks;
  p.sum = toGlm(sum);
  p.clamped = toGlm(lighting::clampColor(sum));
}

EdgeExplanation explainEdge(int from, int to, const raster::detail::SpanEnd& end) {
  EdgeExplanation e;
  e.name = std::string(1, kVertexNames[from]) + "-" + kVertexNames[to];
  e.x = end.x;
  const float inv = 1.0f / end.w;  // the edge's attributes are v/w (perspective) or v (screen, w = 1)
  e.P = end.q.pWorld * inv;
  e.N = end.q.nWorld * inv;
  e.color = end.q.color * inv;
  e.weight = end.w;
  return e;
}

// The pixel's barycentric weights of A, B, C (perspective-corrected in perspective mode), from the pixel
// centre and the snapped raster positions, in double.
glm::vec3 barycentricAt(const pipeline::ScreenVertex* sorted, int x, int y, Interpolation interpolation) {
  const double px = x + 0.5, py = y + 0.5;
  const pipeline::ScreenVertex &a = sorted[0], &b = sorted[1], &cc = sorted[2];
  auto edge = [](double x0, double y0, double x1, double y1, double qx, double qy) {
    return (x1 - x0) * (qy - y0) - (y1 - y0) * (qx - x0);
  };
  const double area = edge(a.x, a.y, b.x, b.y, cc.x, cc.y);
  double l[3] = {edge(b.x, b.y, cc.x, cc.y, px, py) / area, edge(cc.x, cc.y, a.x, a.y, px, py) / area,
                 edge(a.x, a.y, b.x, b.y, px, py) / area};
  if (interpolation == Interpolation::Perspective) {
    const double wa = l[0] * a.invW, wb = l[1] * b.invW, wc = l[2] * cc.invW, sum = wa + wb + wc;
    l[0] = wa / sum;
    l[1] = wb / sum;
    l[2] = wc / sum;
  }
  return glm::vec3(static_cast<float>(l[0]), static_cast<float>(l[1]), static_cast<float>(l[2]));
}

// The piece's vertices A, B, C as the walk sorted them, each with its mesh index where it is one of the
// triangle's (a clipped piece's new vertices are not).
void explainVertices(const Captured& c, const std::vector<pipeline::ClipVertex>& vertices,
                     const std::uint32_t* meshIndex, std::array<VertexExplanation, 3>& out) {
  for (int i = 0; i < 3; ++i) {
    const pipeline::ScreenVertex& s = c.sorted[i];
    VertexExplanation& v = out[i];
    v.name = kVertexNames[i];
    v.P = s.v.pWorld;
    v.N = s.v.nWorld;
    v.color = s.v.color;
    v.X = s.x;
    v.Y = s.y;
    v.z = s.z;
    v.invW = s.invW;
    for (int m = 0; m < 3; ++m)
      if (vertices[meshIndex[m]].v.pWorld == s.v.pWorld) v.meshIndex = meshIndex[m];
  }
}

// The evaluation(s) of the model that made the pixel's colour: Phong at the pixel, flat at the centroid,
// Gouraud at the three vertices. `vertices`: the part's, world space; meshIndex: the triangle's.
void explainShading(const PreparedScene& prepared, const PreparedPart& part, const Material* material,
                    const Captured& c, const std::vector<pipeline::ClipVertex>& vertices,
                    const std::uint32_t* meshIndex, PixelExplanation& e) {
  const ShadeContext ctx = prepared.shadeContext(part, c.k.back);
  switch (part.shading) {
    case Shading::Phong: e.point = explainPoint(prepared, ctx, material, c.v.pWorld, c.N); break;
    case Shading::Flat: {
      const render::FlatPoint f = render::flatPoint(vertices[meshIndex[0]].v.pWorld, vertices[meshIndex[1]].v.pWorld,
                                                    vertices[meshIndex[2]].v.pWorld, c.k.normalSign);
      e.centroid = f.pWorld;
      e.faceNormal = f.nWorld;
      e.point = explainPoint(prepared, ctx, material, e.centroid, e.faceNormal);
      break;
    }
    case Shading::Gouraud: {
      // In the order A, B, C (as `vertices` and `barycentric`) when the piece's vertices are the mesh's;
      // a clipped piece's are not, then in the triangle's own order.
      const bool sorted = e.vertices[0].meshIndex >= 0 && e.vertices[1].meshIndex >= 0 && e.vertices[2].meshIndex >= 0;
      for (int m = 0; m < 3; ++m) {
        const std::uint32_t v = sorted ? static_cast<std::uint32_t>(e.vertices[m].meshIndex) : meshIndex[m];
        e.vertexShading[m] = explainPoint(prepared, ctx, material, vertices[v].v.pWorld, c.k.normalSign * vertices[v].v.nWorld);
        e.vertexShading[m].meshVertex = v;
      }
      break;
    }
  }
}

// The surface of one captured shading into e (whose pixel and modes are set): its object and triangle, the
// vertices, the walk at the pixel, the model's terms and the colour.
void explainSurface(const Scene& scene, const PreparedScene& prepared, const Captured& c, PixelExplanation& e) {
  e.background = false;

  // Which object, part and triangle.
  const PreparedPart& part = prepared.parts[c.part];
  e.object = static_cast<int>(part.object);
  e.objectName = scene.objects[part.object].name;
  e.part = static_cast<int>(part.partInObject);
  e.triangle = part.firstTriangle + static_cast<std::uint32_t>(c.triangle);
  e.shading = part.shading;
  e.lighting = part.lighting;
  e.clipped = c.k.clipped;
  e.backFace = c.k.back;
  e.depth = c.z;

  // The triangle's mesh vertices in world space, as the vertex stage computes them.
  const std::vector<std::uint32_t>& indices = part.mesh->indices;
  const std::uint32_t meshIndex[3] = {indices[3 * c.triangle], indices[3 * c.triangle + 1],
                                      indices[3 * c.triangle + 2]};
  std::vector<pipeline::ClipVertex> vertices(part.mesh->positions.size());
  std::vector<glm::vec3> noBackColors;
  render::processVertices(prepared, part, 0, vertices.size(), vertices, noBackColors, false);

  explainVertices(c, vertices, meshIndex, e.vertices);

  // The walk: the two edges at the row, the position across the span, N_X.
  e.left = explainEdge(c.leftFrom, c.leftTo, c.l);
  e.right = explainEdge(c.rightFrom, c.rightTo, c.r);
  e.spanT = c.s;
  e.weight = c.w;
  e.NX = c.v.nWorld;
  e.NXlength = glm::length(c.v.nWorld);
  e.NXunit = e.NXlength > 0.0f ? c.v.nWorld / e.NXlength : glm::vec3(0.0f);
  e.centreInside = raster::ScanlineTriangle(c.sorted[0], c.sorted[1], c.sorted[2], e.interpolation)
                       .atCentre(e.x, e.y)
                       .inside;

  e.barycentric = barycentricAt(c.sorted, e.x, e.y, e.interpolation);

  // The material drawn (the back one for a back face); none: the default material.
  const int m = scene.objects[part.object].parts[part.partInObject].material;
  const int back = scene.objects[part.object].backMaterial.value_or(m);
  const int used = c.k.back ? back : m;
  const Material* material =
      used >= 0 && used < static_cast<int>(scene.materials.size()) ? &scene.materials[used] : nullptr;
  explainShading(prepared, part, material, c, vertices, meshIndex, e);
  const ShadeContext ctx = prepared.shadeContext(part, c.k.back);
  if (ctx.maps.any()) {
    explainTexels(ctx, material ? *material : scene.materials[0], c, e.interpolation, e);
    if (part.shading == Shading::Phong) modulatePoint(e.point, e);
    e.primary = part.shading == Shading::Flat ? c.k.flatColor : c.v.color;
    e.secondary = part.shading == Shading::Flat ? c.k.flatSecondary : c.v.secondary;
  }
  e.color = c.color;
  const ColorSpace space = prepared.settings.colorSpace;
  e.surfaceRgb8 = {render::outputByte(c.color.r, space), render::outputByte(c.color.g, space),
                   render::outputByte(c.color.b, space)};
}

// Multisampling: the pixel's samples, which shading each holds, the resolve; the surface covering the most
// samples into e itself, the others into e.surfaces.
void explainSamples(const Scene& scene, const PreparedScene& prepared, const PixelObserver& observer,
                    const std::uint8_t* background, PixelExplanation& e) {
  const std::span<const raster::SampleOffset> pattern = raster::samplePattern(prepared.settings.samples);
  const int n = static_cast<int>(pattern.size());
  e.sampleCount = n;

  // The shadings that hold samples, in the order of their first sample, with their counts; the one with
  // the most (the first of those tied) is explained in e itself.
  std::vector<int> order, count;
  for (const PixelObserver::SampleHit& hit : observer.sampleHits) {
    if (hit.shading < 0) continue;
    const auto it = std::find(order.begin(), order.end(), hit.shading);
    if (it == order.end()) {
      order.push_back(hit.shading);
      count.push_back(1);
    } else {
      ++count[static_cast<std::size_t>(it - order.begin())];
    }
  }
  if (!order.empty()) {
    const std::size_t most = static_cast<std::size_t>(std::max_element(count.begin(), count.end()) - count.begin());
    std::rotate(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(most), order.begin() + static_cast<std::ptrdiff_t>(most) + 1);
    std::rotate(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(most), count.begin() + static_cast<std::ptrdiff_t>(most) + 1);
  }
  std::vector<std::array<std::uint8_t, 3>> bytes(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    PixelExplanation& target = i == 0 ? e : e.surfaces.emplace_back();
    if (i > 0) {
      target.x = e.x;
      target.y = e.y;
      target.backgroundColor = e.backgroundColor;
      target.interpolation = e.interpolation;
      target.viewer = e.viewer;
      target.normalize = e.normalize;
    }
    explainSurface(scene, prepared, observer.shadings[static_cast<std::size_t>(order[i])], target);
    target.surfaceSamples = count[i];
    target.sampleCount = n;
    bytes[i] = target.surfaceRgb8;
  }

  std::vector<std::uint8_t> sampleBytes(static_cast<std::size_t>(n) * 3);
  for (int s = 0; s < n; ++s) {
    const PixelObserver::SampleHit& hit = observer.sampleHits[static_cast<std::size_t>(s)];
    SampleExplanation se;
    se.index = s;
    se.offset = {pattern[s].x, pattern[s].y};
    se.depth = hit.z;
    se.rgb8 = {background[0], background[1], background[2]};
    if (hit.shading >= 0) {
      const std::size_t i = static_cast<std::size_t>(std::find(order.begin(), order.end(), hit.shading) - order.begin());
      const PixelExplanation& surface = i == 0 ? e : e.surfaces[i - 1];
      se.background = false;
      se.surface = static_cast<int>(i);
      se.object = surface.object;
      se.objectName = surface.objectName;
      se.part = surface.part;
      se.triangle = surface.triangle;
      se.rgb8 = bytes[i];
    }
    std::copy(se.rgb8.begin(), se.rgb8.end(), &sampleBytes[3 * static_cast<std::size_t>(s)]);
    e.samples.push_back(se);
  }

  // The resolve, by the renderer's rule (render/resolve.h), and the mean it rounds or encodes.
  ResolveExplanation& r = e.resolve;
  r.colorSpace = prepared.settings.colorSpace;
  const auto& decode = texelValues().value[1];
  for (int c = 0; c < 3; ++c) {
    float sum = 0.0f;
    for (int s = 0; s < n; ++s) {
      const std::uint8_t b = sampleBytes[3 * static_cast<std::size_t>(s) + c];
      sum += r.colorSpace == ColorSpace::Srgb ? decode[b] : static_cast<float>(b);
    }
    r.mean[c] = sum / static_cast<float>(n);
    r.rgb8[c] = render::resolveChannel(&sampleBytes[c], 3, n, r.colorSpace);
  }
}

}  // namespace

PixelExplanation explainPixel(const Scene& scene, int x, int y) {
  if (x < 0 || y < 0 || x >= scene.image.width || y >= scene.image.height)
    throw Error(ErrorCode::Usage, "", "--pixel",
                "pixel " + std::to_string(x) + "," + std::to_string(y) + " is outside the " +
                    std::to_string(scene.image.width) + "x" + std::to_string(scene.image.height) + " image");
  const PreparedScene prepared = render::prepareScene(scene);

  PixelExplanation e;
  e.x = x;
  e.y = y;
  e.backgroundColor = scene.image.background;
  e.interpolation = prepared.settings.interpolation;
  e.viewer = prepared.settings.viewer;
  e.normalize = prepared.settings.normalize;
  e.shading = prepared.settings.shading;
  e.lighting = prepared.settings.lighting;

  // The reference frame, watched at (x, y).
  Image image;
  image.resize(scene.image.width, scene.image.height);
  render::ScanlineBuffers buffers;
  RenderStats stats;
  PixelObserver observer{x, y, {}, {}, {}, 0, 0, {}};
  observer.sampleHits.resize(raster::samplePattern(prepared.settings.samples).size());
  render::drawScanlineFrame(prepared, image.view(), buffers, stats, observer);
  const std::uint8_t* written = image.pixel(x, y);
  e.rgb8 = {written[0], written[1], written[2]};
  {
    Renderer fast(scene, RenderOptions{Rasterizer::Tiled, 0, std::nullopt});
    const std::uint8_t* p = fast.render().pixel(x, y);
    e.rgb8Tiled = {p[0], p[1], p[2]};
  }
  if (prepared.settings.samples > 1) {
    const std::uint8_t background[3] = {lighting::quantize(scene.image.background.r),
                                        lighting::quantize(scene.image.background.g),
                                        lighting::quantize(scene.image.background.b)};
    explainSamples(scene, prepared, observer, background, e);
    if (e.background) e.color = scene.image.background;
    return e;
  }
  const Captured& c = observer.captured;
  if (!c.hit) {
    e.background = true;
    e.color = scene.image.background;
    return e;
  }
  explainSurface(scene, prepared, c, e);
  return e;
}

}  // namespace phong
