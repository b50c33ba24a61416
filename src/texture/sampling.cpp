// The reference texture sampler (texture/sampling.h).
#include "texture/sampling.h"

#include <algorithm>
#include <cmath>

#include "texture/color_space.h"

namespace phong::texture {

namespace {

// OpenGL 4.6 table 8.20: the texel index i of a level `size` texels wide, wrapped.
int wrapIndex(int i, int size, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat: {
      const int m = i % size;
      return m < 0 ? m + size : m;
    }
    case TextureWrap::Clamp: return std::clamp(i, 0, size - 1);
    case TextureWrap::Mirror: {
      int m = i % (2 * size);
      if (m < 0) m += 2 * size;
      const int a = m - size;
      return (size - 1) - (a >= 0 ? a : -(1 + a));
    }
  }
  return 0;
}

// floor(x) as an int; not-a-number and coordinates beyond ±2^30 texels (where a float has no fraction left)
// are held at 0 and ±2^30, so that no index overflows.
int floorIndex(float x) {
  if (!(x == x)) return 0;
  return static_cast<int>(std::floor(std::clamp(x, -1073741824.0f, 1073741824.0f)));
}

glm::vec3 texel(const MipLevel& level, int x, int y, ColorSpace space) {
  const std::uint32_t t = level.at(x, y);
  const auto& v = texelValues().value[static_cast<std::size_t>(space)];
  return {v[t & 0xffu], v[(t >> 8) & 0xffu], v[(t >> 16) & 0xffu]};
}

// GL_NEAREST on one level (equation 8.x: i = floor(u·w)).
glm::vec3 nearest(const Sampler& s, const MipLevel& level, glm::vec2 uv, SampleTrace* trace, int slot) {
  const int x = wrapIndex(floorIndex(uv.x * static_cast<float>(level.width)), level.width, s.wrap);
  const int y = wrapIndex(floorIndex(uv.y * static_cast<float>(level.height)), level.height, s.wrap);
  if (trace) {
    trace->x[slot][0] = trace->x[slot][1] = x;
    trace->y[slot][0] = trace->y[slot][1] = y;
    trace->alpha[slot] = trace->beta[slot] = 0.0f;
  }
  return texel(level, x, y, s.space);
}

// GL_LINEAR on one level: the four texels around (u·w − 1/2, v·h − 1/2), weighted by the fractions.
glm::vec3 bilinear(const Sampler& s, const MipLevel& level, glm::vec2 uv, SampleTrace* trace, int slot) {
  const float xs = uv.x * static_cast<float>(level.width) - 0.5f;
  const float ys = uv.y * static_cast<float>(level.height) - 0.5f;
  const int xi = floorIndex(xs), yi = floorIndex(ys);
  const float alpha = xs - std::floor(xs), beta = ys - std::floor(ys);
  const float a = std::isfinite(alpha) ? alpha : 0.0f, b = std::isfinite(beta) ? beta : 0.0f;
  const int x0 = wrapIndex(xi, level.width, s.wrap), x1 = wrapIndex(xi + 1, level.width, s.wrap);
  const int y0 = wrapIndex(yi, level.height, s.wrap), y1 = wrapIndex(yi + 1, level.height, s.wrap);
  if (trace) {
    trace->x[slot][0] = x0;
    trace->x[slot][1] = x1;
    trace->y[slot][0] = y0;
    trace->y[slot][1] = y1;
    trace->alpha[slot] = a;
    trace->beta[slot] = b;
  }
  const glm::vec3 t00 = texel(level, x0, y0, s.space), t10 = texel(level, x1, y0, s.space);
  const glm::vec3 t01 = texel(level, x0, y1, s.space), t11 = texel(level, x1, y1, s.space);
  return (1.0f - a) * (1.0f - b) * t00 + a * (1.0f - b) * t10 + (1.0f - a) * b * t01 + a * b * t11;
}

}  // namespace

MaterialMaps prepareMaps(const Material& material, ColorSpace space) {
  auto sampler = [&](const TextureMap& map) {
    Sampler s;
    if (map.texture) s.levels = &map.texture->levels(space);
    s.wrap = material.textureWrap;
    s.filter = material.textureFilter;
    s.space = space;
    return s;
  };
  MaterialMaps maps;
  maps.kd = sampler(material.diffuseMap);
  maps.ka = material.ambientMap.texture ? sampler(material.ambientMap) : maps.kd;
  maps.ks = sampler(material.specularMap);
  maps.ke = sampler(material.emissionMap);
  return maps;
}

std::string mapsProblem(const Material& material, const Mesh& mesh, const std::string& meshName) {
  if (!material.textured()) return {};
  if (!mesh.hasUvs())
    return "material \"" + material.name + "\" has texture maps but " + (meshName.empty() ? "the mesh" : meshName) +
           " has no texture coordinates";
  for (const TextureMap* map : {&material.diffuseMap, &material.ambientMap, &material.specularMap, &material.emissionMap})
    if (map->present() && !map->texture)
      return "material \"" + material.name + "\": the map \"" + map->path + "\" is not loaded";
  return {};
}

float levelOfDetail(const MipLevel& base, const UvDerivatives& d) {
  const float w = static_cast<float>(base.width), h = static_cast<float>(base.height);
  const float rx = std::sqrt((d.dx.x * w) * (d.dx.x * w) + (d.dx.y * h) * (d.dx.y * h));
  const float ry = std::sqrt((d.dy.x * w) * (d.dy.x * w) + (d.dy.y * h) * (d.dy.y * h));
  return std::log2(std::max(rx, ry));
}

glm::vec3 sample(const Sampler& s, glm::vec2 uv, const UvDerivatives& d, SampleTrace* trace) {
  const std::vector<MipLevel>& levels = *s.levels;
  if (trace) *trace = SampleTrace{};
  if (s.filter != TextureFilter::Trilinear) {
    if (trace) trace->levels = 1;
    return s.filter == TextureFilter::Nearest ? nearest(s, levels[0], uv, trace, 0) : bilinear(s, levels[0], uv, trace, 0);
  }
  // OpenGL 4.6 section 8.14.3: λ <= 0 magnifies (GL_LINEAR on level 0); above, GL_LINEAR_MIPMAP_LINEAR
  // between levels floor(λ) and floor(λ) + 1, or the last level alone from λ >= q on.
  const float lod = levelOfDetail(levels[0], d);
  const int q = static_cast<int>(levels.size()) - 1;
  if (trace) trace->lod = lod;
  if (!(lod > 0.0f)) {
    if (trace) trace->levels = 1;
    return bilinear(s, levels[0], uv, trace, 0);
  }
  if (lod >= static_cast<float>(q)) {
    if (trace) {
      trace->levels = 1;
      trace->level[0] = q;
    }
    return bilinear(s, levels[static_cast<std::size_t>(q)], uv, trace, 0);
  }
  const int d1 = static_cast<int>(std::floor(lod));
  const float f = lod - static_cast<float>(d1);
  if (trace) {
    trace->levels = 2;
    trace->level[0] = d1;
    trace->level[1] = d1 + 1;
    trace->levelWeight = f;
  }
  const glm::vec3 t1 = bilinear(s, levels[static_cast<std::size_t>(d1)], uv, trace, 0);
  const glm::vec3 t2 = bilinear(s, levels[static_cast<std::size_t>(d1 + 1)], uv, trace, 1);
  return (1.0f - f) * t1 + f * t2;
}

Texels sampleMaps(const MaterialMaps& maps, glm::vec2 uv, const UvDerivatives& d) {
  Texels t;
  if (maps.kd) t.kd = sample(maps.kd, uv, d);
  if (maps.ka) t.ka = maps.ka.levels == maps.kd.levels ? t.kd : sample(maps.ka, uv, d);
  if (maps.ks) t.ks = sample(maps.ks, uv, d);
  if (maps.ke) t.ke = sample(maps.ke, uv, d);
  return t;
}

UvPlanes uvPlanes(const glm::vec2 (&xy)[3], const float (&invW)[3], const glm::vec2 (&uv)[3]) {
  UvPlanes p;
  p.x0 = xy[0].x;
  p.y0 = xy[0].y;
  const double e1x = double(xy[1].x) - p.x0, e1y = double(xy[1].y) - p.y0;
  const double e2x = double(xy[2].x) - p.x0, e2y = double(xy[2].y) - p.y0;
  const double det = e1x * e2y - e2x * e1y;
  auto plane = [&](double q0, double q1, double q2, double (&out)[3]) {
    out[0] = q0;
    out[1] = det != 0.0 ? ((q1 - q0) * e2y - (q2 - q0) * e1y) / det : 0.0;
    out[2] = det != 0.0 ? ((q2 - q0) * e1x - (q1 - q0) * e2x) / det : 0.0;
  };
  plane(double(uv[0].x) * invW[0], double(uv[1].x) * invW[1], double(uv[2].x) * invW[2], p.U);
  plane(double(uv[0].y) * invW[0], double(uv[1].y) * invW[1], double(uv[2].y) * invW[2], p.V);
  plane(invW[0], invW[1], invW[2], p.W);
  return p;
}

UvDerivatives derivativesAt(const UvPlanes& p, float x, float y) {
  const double dx = double(x) - p.x0, dy = double(y) - p.y0;
  const double W = p.W[0] + p.W[1] * dx + p.W[2] * dy;
  if (!(W != 0.0)) return {};
  const double U = p.U[0] + p.U[1] * dx + p.U[2] * dy, V = p.V[0] + p.V[1] * dx + p.V[2] * dy;
  const double u = U / W, v = V / W;
  UvDerivatives d;
  d.dx = glm::vec2(static_cast<float>((p.U[1] - u * p.W[1]) / W), static_cast<float>((p.V[1] - v * p.W[1]) / W));
  d.dy = glm::vec2(static_cast<float>((p.U[2] - u * p.W[2]) / W), static_cast<float>((p.V[2] - v * p.W[2]) / W));
  return d;
}

}  // namespace phong::texture
