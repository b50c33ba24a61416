// An explanation as text (the source text's symbols) and as JSON (docs/explain.md): formatting only.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "phong/explain.h"
#include "phong/lighting_models.h"
#include "phong/names.h"

namespace phong {

namespace {

using Json = nlohmann::ordered_json;

template <class E>
const char* nameText(E v) {
  return nameOf(v).data();  // phong/names.h: the names are string literals
}
const char* shadingName(Shading s) { return nameText(s); }
const char* lightingName(LightingModel m) { return nameText(m); }
const char* lightTypeName(LightType t) { return nameText(t); }
const char* interpolationName(Interpolation i) { return nameText(i); }
const char* viewerName(Viewer v) { return nameText(v); }

// ---- JSON --------------------------------------------------------------------------------------------

Json vec(const glm::vec3& v) { return Json::array({v.x, v.y, v.z}); }
Json vec2(const glm::vec2& v) { return Json::array({v.x, v.y}); }

Json texturesJson(const PixelExplanation& e) {
  Json maps = Json::array();
  for (const TexelExplanation& t : e.texels) {
    Json levels = Json::array();
    for (int l = 0; l < t.levels; ++l) {
      const TexelExplanation::Footprint& f = t.footprint[l];
      Json texels = Json::array();
      for (const glm::vec3& v : f.texels) texels.push_back(vec(v));
      levels.push_back(Json{{"level", t.level[l]},
                            {"x", Json::array({f.x0, f.x1})},
                            {"y", Json::array({f.y0, f.y1})},
                            {"alpha", f.alpha},
                            {"beta", f.beta},
                            {"texels", texels}});
    }
    maps.push_back(Json{{"map", t.map},
                        {"image", t.image},
                        {"size", Json::array({t.width, t.height})},
                        {"filter", nameText(t.filter)},
                        {"wrap", nameText(t.wrap)},
                        {"lod", t.lod},
                        {"levelWeight", t.levelWeight},
                        {"levels", levels},
                        {"value", vec(t.value)}});
  }
  Json j{{"uv", vec2(e.uv)}, {"dUVdx", vec2(e.uvdx)}, {"dUVdy", vec2(e.uvdy)}, {"maps", maps},
         {"kd", vec(e.kd)}, {"ka", vec(e.ka)}, {"ks", vec(e.ks)}, {"ke", vec(e.ke)}};
  if (e.shading != Shading::Phong) {
    j["primary"] = vec(e.primary);
    j["secondary"] = vec(e.secondary);
  }
  return j;
}

Json lightJson(const LightExplanation& l, LightingModel model) {
  Json j;
  j["index"] = l.index;
  j["type"] = lightTypeName(l.type);
  j["La"] = vec(l.La);
  j["Ld"] = vec(l.Ld);
  j["Ls"] = vec(l.Ls);
  j["kc"] = l.kc;
  j["kl"] = l.kl;
  j["kq"] = l.kq;
  j["L"] = vec(l.L);
  j["LV"] = l.LV;
  j["att"] = l.att;
  j["spot"] = l.spot;
  j["NdotL"] = l.NdotL;
  j["NdotLClamped"] = l.NdotLClamped;
  // The model's vector under its own name: H and N·H for a half-vector model (blinn-phong, cook-torrance),
  // else R and R·E (zero where the model has no vector).
  const bool half = lightingModelInfo(model).direction == "H";
  j[half ? "H" : "R"] = vec(l.R);
  j[half ? "NdotH" : "RdotE"] = l.RdotE;
  j[half ? "NdotHClamped" : "RdotEClamped"] = l.RdotEClamped;
  j["specularFactor"] = l.specularFactor;
  j["diffuseFactor"] = l.diffuseFactor;
  Json quantities = Json::object();
  for (const ModelQuantityExplanation& q : l.quantities) quantities[q.name] = q.value;
  j["model"] = quantities;
  j["ambient"] = vec(l.ambient);
  j["diffuse"] = vec(l.diffuse);
  j["specular"] = vec(l.specular);
  return j;
}

Json termsJson(const ShadingPointExplanation& p) {
  Json t;
  t["emission"] = vec(p.emission);
  t["globalAmbient"] = vec(p.globalAmbient);
  t["ambient"] = vec(p.ambient);
  t["diffuse"] = vec(p.diffuse);
  t["specular"] = vec(p.specular);
  t["sum"] = vec(p.sum);
  t["clamped"] = vec(p.clamped);
  return t;
}

Json materialJson(const ShadingPointExplanation& p) {
  Json j{{"Ma", vec(p.Ma)}, {"Md", vec(p.Md)}, {"Ms", vec(p.Ms)}, {"Me", vec(p.Me)}, {"Msh", p.Msh}};
  if (!p.parameters.empty()) {
    Json parameters = Json::object();
    for (const ModelParameterExplanation& q : p.parameters) parameters[q.name] = q.value;
    j["parameters"] = parameters;
  }
  return j;
}

// P, N, E, the material, the lights and the terms of one evaluation, into `j`.
void pointJson(Json& j, const ShadingPointExplanation& p, LightingModel model) {
  j["P"] = vec(p.P);
  j["N"] = vec(p.N);
  j["E"] = vec(p.E);
  j["material"] = materialJson(p);
  j["Ga"] = vec(p.Ga);
  Json lights = Json::array();
  for (const LightExplanation& l : p.lights) lights.push_back(lightJson(l, model));
  j["lights"] = lights;
  j["terms"] = termsJson(p);
}

Json edgeJson(const EdgeExplanation& e) {
  return Json{{"edge", e.name}, {"x", e.x}, {"P", vec(e.P)}, {"N", vec(e.N)}, {"color", vec(e.color)},
              {"weight", e.weight}};
}

Json rgb8(const std::array<std::uint8_t, 3>& c) { return Json::array({c[0], c[1], c[2]}); }

// ---- text --------------------------------------------------------------------------------------------

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string v3(const glm::vec3& v) { return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")"; }
std::string bytes(const std::array<std::uint8_t, 3>& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}

// One light's model lines. Phong, Blinn-Phong and Lambert (the models without quantities of their own) keep
// the explanation's original lines, which name the power (R·E)^Msh; a model with quantities prints each as
// `name = formula = value`, then its two weights with the formulas of LightingModelInfo.
void lightModelText(std::string& out, const LightExplanation& l, const LightingModelInfo& model, const std::string& in) {
  const bool half = model.direction == "H";
  const std::string behind = l.NdotL <= 0 ? "   (0: N·L <= 0, the light is behind the surface)" : "";
  if (!model.direction.empty())
    out += in + (half ? "H = normalize(L + E) = " : "R = 2N(N·L) − L = ") + v3(l.R) + "\n";
  if (model.quantities.empty()) {
    const std::string power = half ? "(N·H)^Msh" : "(R·E)^Msh";
    if (model.specular == "0") {
      out += in + std::string(model.name) + ": no specular term\n";
    } else {
      out += in + (half ? "N·H = " : "R·E = ") + num(l.RdotE) + "   max(·, 0) = " + num(l.RdotEClamped) + "   " +
             power + " = " + num(l.specularFactor) + behind + "\n";
    }
    out += in + "I_la = att·spot·La·Ma = " + v3(l.ambient) + "\n";
    out += in + "I_ld = att·spot·Ld·Md·max(N·L,0) = " + v3(l.diffuse) + "\n";
    out += in + "I_ls = att·spot·Ls·Ms·" + power + " = " + v3(l.specular) + "\n";
    return;
  }
  // (The vector's dot product, N·H or R·E, is among the model's quantities.)
  for (const ModelQuantityExplanation& q : l.quantities) {
    out += in + q.name;
    if (q.formula != q.name) out += " = " + q.formula;
    out += " = " + num(q.value) + "\n";
  }
  const std::string diffuse(model.diffuse), specular(model.specular);
  out += in + "diffuse = " + diffuse + " = " + num(l.diffuseFactor) + "\n";
  if (specular == "0")
    out += in + std::string(model.name) + ": no specular term\n";
  else
    out += in + "specular = " + specular + " = " + num(l.specularFactor) + (l.specularFactor == 0 ? behind : "") +
           "\n";
  out += in + "I_la = att·spot·La·Ma = " + v3(l.ambient) + "\n";
  out += in + "I_ld = att·spot·Ld·Md·" + diffuse + " = " + v3(l.diffuse) + "\n";
  out += in + "I_ls = att·spot·Ls·Ms·" + specular + " = " + v3(l.specular) + "\n";
}

void pointText(std::string& out, const ShadingPointExplanation& p, LightingModel model, const std::string& indent) {
  const LightingModelInfo& info = lightingModelInfo(model);
  out += indent + "P = " + v3(p.P) + "   N = " + v3(p.N) + "   E = " + v3(p.E) + "\n";
  out += indent + "material: Ma = " + v3(p.Ma) + "  Md = " + v3(p.Md) + "  Ms = " + v3(p.Ms) + "  Me = " +
         v3(p.Me) + "  Msh = " + num(p.Msh);
  for (const ModelParameterExplanation& q : p.parameters)
    out += "  " + q.name + " = " + num(q.value) + (q.isDefault ? " (default)" : "");
  out += "\n";
  out += indent + "I_ga = Ga·Ma = " + v3(p.Ga) + "·" + v3(p.Ma) + " = " + v3(p.globalAmbient) + "\n";
  for (const LightExplanation& l : p.lights) {
    out += indent + "light " + std::to_string(l.index) + " (" + lightTypeName(l.type) + "): La = " + v3(l.La) +
           "  Ld = " + v3(l.Ld) + "  Ls = " + v3(l.Ls) + "\n";
    const std::string in = indent + "  ";
    out += in + "L = " + v3(l.L) + "   |LV| = " + num(l.LV) + "\n";
    out += in + "att = 1/(kc + kl·|LV| + kq·|LV|²) = 1/(" + num(l.kc) + " + " + num(l.kl) + "·" + num(l.LV) +
           " + " + num(l.kq) + "·" + num(l.LV * l.LV) + ") = " + num(l.att) + "   spot = " + num(l.spot) + "\n";
    out += in + "N·L = " + num(l.NdotL) + "   max(N·L, 0) = " + num(l.NdotLClamped) + "\n";
    lightModelText(out, l, info, in);
  }
  out += indent + "Me = " + v3(p.emission) + "   Σ I_la = " + v3(p.ambient) + "   Σ I_ld = " + v3(p.diffuse) +
         "   Σ I_ls = " + v3(p.specular) + "\n";
  out += indent + "I = Me + I_ga + Σ(I_la + I_ld + I_ls) = " + v3(p.sum) + "\n";
  out += indent + "clamped to [0, 1] = " + v3(p.clamped) + "\n";
}


// The fields of the surface seen (object, triangle, vertices, the walk, the model), into j.
void surfaceJson(Json& j, const PixelExplanation& e) {
  j["object"] = Json{{"index", e.object}, {"name", e.objectName}, {"part", e.part}};
  j["triangle"] = e.triangle;
  j["clipped"] = e.clipped;
  j["backFace"] = e.backFace;
  j["shading"] = shadingName(e.shading);
  j["lighting"] = lightingName(e.lighting);
  j["interpolation"] = interpolationName(e.interpolation);
  j["viewer"] = viewerName(e.viewer);
  j["normalize"] = e.normalize;
  Json vertices = Json::array();
  for (const VertexExplanation& v : e.vertices)
    vertices.push_back(Json{{"name", std::string(1, v.name)},
                            {"meshIndex", v.meshIndex},
                            {"P", vec(v.P)},
                            {"N", vec(v.N)},
                            {"color", vec(v.color)},
                            {"raster", Json::array({v.X, v.Y})},
                            {"z", v.z},
                            {"invW", v.invW}});
  j["vertices"] = vertices;
  j["depth"] = e.depth;
  j["scanline"] = Json{{"row", e.y},
                       {"left", edgeJson(e.left)},
                       {"right", edgeJson(e.right)},
                       {"t", e.spanT},
                       {"weight", e.weight},
                       {"NX", vec(e.NX)},
                       {"NXlength", e.NXlength},
                       {"NXunit", vec(e.NXunit)}};
  if (e.sampleCount > 1) j["scanline"]["centreInside"] = e.centreInside;
  j["barycentric"] = vec(e.barycentric);
  switch (e.shading) {
    case Shading::Phong:
      j["evaluatedAt"] = "pixel";
      pointJson(j, e.point, e.lighting);
      break;
    case Shading::Flat:
      j["evaluatedAt"] = "centroid";
      j["flat"] = Json{{"centroid", vec(e.centroid)}, {"faceNormal", vec(e.faceNormal)}};
      pointJson(j, e.point, e.lighting);
      break;
    case Shading::Gouraud: {
      j["evaluatedAt"] = "vertices";
      Json points = Json::array();
      for (const ShadingPointExplanation& p : e.vertexShading) {
        Json pj;
        pj["meshIndex"] = p.meshVertex;
        pointJson(pj, p, e.lighting);
        points.push_back(pj);
      }
      j["gouraud"] = Json{{"vertexShading", points}};
      break;
    }
  }
  if (e.textured) j["textures"] = texturesJson(e);
  j["color"] = vec(e.color);
  if (e.sampleCount > 1) {
    j["surfaceRgb8"] = rgb8(e.surfaceRgb8);
    j["surfaceSamples"] = e.surfaceSamples;
  }
}

// Multisampling: the samples, the resolve and the other surfaces, into j.
void samplesJson(Json& j, const PixelExplanation& e) {
  j["sampleCount"] = e.sampleCount;
  Json samples = Json::array();
  for (const SampleExplanation& s : e.samples) {
    Json sj{{"index", s.index}, {"offset", Json::array({s.offset.x, s.offset.y})}, {"background", s.background}};
    if (!s.background) {
      sj["surface"] = s.surface;
      sj["object"] = Json{{"index", s.object}, {"name", s.objectName}, {"part", s.part}};
      sj["triangle"] = s.triangle;
    }
    sj["depth"] = s.depth;
    sj["rgb8"] = rgb8(s.rgb8);
    samples.push_back(sj);
  }
  j["samples"] = samples;
  j["resolve"] = Json{{"colorSpace", nameText(e.resolve.colorSpace)}, {"mean", vec(e.resolve.mean)},
                      {"rgb8", rgb8(e.resolve.rgb8)}};
  Json surfaces = Json::array();
  for (const PixelExplanation& s : e.surfaces) {
    Json sj;
    surfaceJson(sj, s);
    surfaces.push_back(sj);
  }
  j["surfaces"] = surfaces;
}

}  // namespace

std::string explanationJson(const PixelExplanation& e) {
  Json j;
  j["pixel"] = Json::array({e.x, e.y});
  j["background"] = e.background;
  if (e.background) {
    j["color"] = vec(e.backgroundColor);
    j["rgb8"] = rgb8(e.rgb8);
    j["rgb8Tiled"] = rgb8(e.rgb8Tiled);
    if (e.sampleCount > 1) samplesJson(j, e);
    return j.dump(2);
  }
  surfaceJson(j, e);
  j["rgb8"] = rgb8(e.rgb8);
  j["rgb8Tiled"] = rgb8(e.rgb8Tiled);
  if (e.sampleCount > 1) samplesJson(j, e);
  return j.dump(2);
}

void texturesText(std::string& out, const PixelExplanation& e) {
  out += "texture maps at (u, v) = (" + num(e.uv.x) + ", " + num(e.uv.y) + "), ∂(u,v)/∂x = (" + num(e.uvdx.x) + ", " +
         num(e.uvdx.y) + "), ∂(u,v)/∂y = (" + num(e.uvdy.x) + ", " + num(e.uvdy.y) + "):\n";
  for (const TexelExplanation& t : e.texels) {
    out += "  " + t.map + " \"" + t.image + "\" " + std::to_string(t.width) + "×" + std::to_string(t.height) + ", " +
           nameText(t.filter) + ", " + nameText(t.wrap) +
           (t.filter == TextureFilter::Trilinear ? ", λ = " + num(t.lod) : std::string()) + "\n";
    for (int l = 0; l < t.levels; ++l) {
      const TexelExplanation::Footprint& f = t.footprint[l];
      out += "    level " + std::to_string(t.level[l]) +
             (t.levels == 2 ? " (weight " + num(l == 0 ? 1.0f - t.levelWeight : t.levelWeight) + ")" : std::string()) +
             ": texels x " + std::to_string(f.x0) + "," + std::to_string(f.x1) + "  y " + std::to_string(f.y0) + "," +
             std::to_string(f.y1) + "  α = " + num(f.alpha) + "  β = " + num(f.beta) + "\n      τ00 = " +
             v3(f.texels[0]) + "  τ10 = " + v3(f.texels[1]) + "  τ01 = " + v3(f.texels[2]) + "  τ11 = " +
             v3(f.texels[3]) + "\n";
    }
    out += "    = " + v3(t.value) + "\n";
  }
  out += "  kd = " + v3(e.kd) + "  ka = " + v3(e.ka) + "  ks = " + v3(e.ks) + "  ke = " + v3(e.ke) + "\n";
  if (e.shading == Shading::Phong)
    out += "  (the terms above are each multiplied by their map's factor: Me·ke, I_ga·ka, I_la·ka, I_ld·kd, I_ls·ks)\n";
  else
    out += "  P = " + v3(e.primary) + "  S = " + v3(e.secondary) + "  (clamped where lit, interpolated)\n" +
           "  I = clamp(Me·ke + kd·P + ks·S)\n";
}

namespace {

// The surface's lines, from ": object ..." (after "pixel (x, y)") to the colour written.
void surfaceText(std::string& out, const PixelExplanation& e) {
  out += ": object " + std::to_string(e.object) + " \"" + e.objectName + "\"";
  if (e.part > 0) out += " part " + std::to_string(e.part);
  out += ", triangle " + std::to_string(e.triangle) + (e.backFace ? ", back face (two-sided: −N, back material)" : "") +
         (e.clipped ? ", clipped (A, B, C are the piece's vertices)" : "") + "\n";
  out += std::string("shading ") + shadingName(e.shading) + ", lighting " + lightingName(e.lighting) +
         ", interpolation " + interpolationName(e.interpolation) + ", viewer " + viewerName(e.viewer) +
         (e.normalize ? "" : ", N_X not renormalised") + "\n";
  out += "vertices sorted by y (the scanline algorithm's A, B, C):\n";
  for (const VertexExplanation& v : e.vertices)
    out += std::string("  ") + v.name + (v.meshIndex >= 0 ? "  mesh vertex " + std::to_string(v.meshIndex) : "  (from clipping)") +
           "   P = " + v3(v.P) + "   N_" + v.name + " = " + v3(v.N) + "\n     raster (" + num(v.X) + ", " + num(v.Y) +
           ")  z = " + num(v.z) + "  1/w = " + num(v.invW) +
           (e.shading == Shading::Gouraud ? "  colour = " + v3(v.color) : "") + "\n";
  out += "depth z = " + num(e.depth) + "\n";
  out += "scanline walk at row y = " + std::to_string(e.y) + " (centre " + num(e.y + 0.5) + "):\n";
  if (!e.centreInside)
    out += "  (the centre is outside the triangle, which covers samples of the pixel: multisampling shades it at\n"
           "   the centre anyway, the edges followed along their lines to the row and t not clamped)\n";
  auto edge = [&](const char* side, const EdgeExplanation& d) {
    out += std::string("  ") + side + " edge " + d.name + " crosses the row at x = " + num(d.x) + ":  N_" + d.name +
           " = " + v3(d.N) + "   P = " + v3(d.P) +
           (e.interpolation == Interpolation::Perspective ? "   1/w = " + num(d.weight) : "") + "\n";
  };
  edge("left ", e.left);
  edge("right", e.right);
  out += "  t = (x + 0.5 − x_left)/(x_right − x_left) = (" + num(e.x + 0.5) + " − " + num(e.left.x) + ")/(" +
         num(e.right.x) + " − " + num(e.left.x) + ") = " + num(e.spanT) +
         (e.interpolation == Interpolation::Perspective ? "   1/w at the pixel = " + num(e.weight) : "") + "\n";
  out += "  N_X = " + v3(e.NX) + "   |N_X| = " + num(e.NXlength) + "   N_X/|N_X| = " + v3(e.NXunit) + "\n";
  out += "barycentric weights of A, B, C" +
         std::string(e.interpolation == Interpolation::Perspective ? " (perspective-corrected)" : "") + " = " +
         v3(e.barycentric) + "\n";
  switch (e.shading) {
    case Shading::Phong:
      out += "phong shading: the model at the pixel, with N = " + std::string(e.normalize ? "N_X/|N_X|" : "N_X") +
             (e.backFace ? " negated" : "") + ":\n";
      pointText(out, e.point, e.lighting, "  ");
      break;
    case Shading::Flat:
      out += "flat shading: the model once for the triangle, at its centroid with the face normal:\n";
      out += "  centroid = " + v3(e.centroid) + "   face normal = " + v3(e.faceNormal) + "\n";
      pointText(out, e.point, e.lighting, "  ");
      break;
    case Shading::Gouraud:
      out += "gouraud shading: the model at the three vertices, the clamped colours interpolated:\n";
      for (int i = 0; i < 3; ++i) {
        const bool sorted = !e.clipped || e.vertexShading[i].meshVertex == e.vertices[i].meshIndex;
        out += "  " + (sorted ? std::string("vertex ") + e.vertices[i].name : "triangle vertex " + std::to_string(i + 1)) +
               " (mesh vertex " + std::to_string(e.vertexShading[i].meshVertex) + "):\n";
        pointText(out, e.vertexShading[i], e.lighting, "    ");
      }
      out += "  interpolated colour of A, B, C at the pixel (the walk's value)\n";
      break;
  }
  if (e.textured) texturesText(out, e);
  out += "colour written = " + v3(e.color) + "\n";
}

// Multisampling: the samples, the resolve and the other surfaces.
void samplesText(std::string& out, const PixelExplanation& e) {
  const std::string n = std::to_string(e.sampleCount);
  if (!e.background)
    out += "8-bit = " + bytes(e.surfaceRgb8) + ": the bytes of the " + std::to_string(e.surfaceSamples) + " of " + n +
           " samples this triangle holds (no triangle holds more: of those tied, the first in sample order)\n";
  out += "multisampling, " + n + " samples (offsets from the centre in 1/16 pixel, y down):\n";
  for (const SampleExplanation& s : e.samples) {
    out += "  sample " + std::to_string(s.index) + " at (" + std::to_string(s.offset.x) + ", " + std::to_string(s.offset.y) +
           "): ";
    if (s.background)
      out += "background";
    else
      out += "object " + std::to_string(s.object) + " \"" + s.objectName + "\"" +
             (s.part > 0 ? " part " + std::to_string(s.part) : std::string()) + ", triangle " +
             std::to_string(s.triangle) + (s.surface > 0 ? " (surface " + std::to_string(s.surface) + " below)" : "") +
             ", depth " + num(s.depth);
    out += "   bytes " + bytes(s.rgb8) + "\n";
  }
  if (e.resolve.colorSpace == ColorSpace::Srgb)
    out += "resolve (srgb): the bytes decoded to linear light, averaged: " + v3(e.resolve.mean) + ", encoded = " +
           bytes(e.resolve.rgb8) + "\n";
  else
    out += "resolve (linear): the bytes' mean " + v3(e.resolve.mean) + ", rounded half up = " + bytes(e.resolve.rgb8) +
           "\n";
  out += "pixel = " + bytes(e.rgb8) + "   (reference renderer; the fast renderer writes " + bytes(e.rgb8Tiled) + ")\n";
  for (std::size_t i = 0; i < e.surfaces.size(); ++i) {
    const PixelExplanation& s = e.surfaces[i];
    out += "\nsurface " + std::to_string(i + 1) + ", also shaded at the centre of pixel (" + std::to_string(s.x) + ", " +
           std::to_string(s.y) + ")";
    surfaceText(out, s);
    out += "8-bit = " + bytes(s.surfaceRgb8) + ": the bytes of the " + std::to_string(s.surfaceSamples) + " of " + n +
           " samples it holds\n";
  }
}

}  // namespace

std::string explanationText(const PixelExplanation& e) {
  std::string out = "pixel (" + std::to_string(e.x) + ", " + std::to_string(e.y) + ")";
  if (e.background) {
    out += ": background, no surface is visible here\n";
    out += "colour = " + v3(e.backgroundColor) + "   8-bit = " + bytes(e.rgb8) + "\n";
    if (e.sampleCount > 1) samplesText(out, e);
    return out;
  }
  surfaceText(out, e);
  if (e.sampleCount > 1) {
    samplesText(out, e);
    return out;
  }
  out += "8-bit = round(255·colour) = " + bytes(e.rgb8) + "   (reference renderer; the fast renderer writes " +
         bytes(e.rgb8Tiled) + ")\n";
  return out;
}

}  // namespace phong
