// Microfacet specular: Cook and Torrance's model (R. L. Cook, K. E. Torrance, "A Reflectance Model for
// Computer Graphics", ACM TOG 1982) with the GGX distribution and its Smith shadowing (B. Walter,
// S. R. Marschner, H. Li, K. E. Torrance, "Microfacet Models for Refraction through Rough Surfaces", EGSR
// 2007) and Schlick's Fresnel approximation (C. Schlick, "An Inexpensive BRDF Model for Physically-based
// Rendering", Eurographics 1994):
//
//   D = α²/(π·((N·H)²·(α² − 1) + 1)²)                 H = normalize(L + E), α the roughness
//   F = F0 + (1 − F0)·(1 − E·H)^5
//   G = G1(N·L)·G1(N·E),  G1(x) = 2x/(x + √(α² + (1 − α²)·x²))
//   BRDF = D·F·G/(4·(N·L)(N·E))
//
// OpenGL's diffuse term Ld·Md·(N·L) is Lambert's BRDF Md/π times π times the cosine; the specular weight
// is scaled the same way so that the two keep the paper's proportion: specular = π·BRDF·(N·L) =
// π·D·F·G/(4·N·E), 0 where N·L <= 0 or N·E <= 0. Ls·Ms colours it (Ms as the specular reflectance's
// colour; F0 its scalar strength at normal incidence). The diffuse weight is Lambert's. Msh is not used.
// Written without dividing by N·L or N·E: π·D = α²/d², G1(N·L) = 2(N·L)/(N·L + √…), G1(N·E)/(N·E) =
// 2/(N·E + √…), so specular = α²·F·(N·L)/(d²·(N·L + √…L)·(N·E + √…E)).
#pragma once

#include "lighting/model.h"

namespace phong::lighting::models {

struct CookTorrance {
  static constexpr std::string_view kTitle = "Cook–Torrance (GGX, Smith, Schlick)";
  static constexpr std::string_view kSource =
      "R. L. Cook, K. E. Torrance, A Reflectance Model for Computer Graphics (1982); B. Walter et al., "
      "Microfacet Models for Refraction through Rough Surfaces (2007); C. Schlick, An Inexpensive BRDF Model "
      "for Physically-based Rendering (1994)";
  static constexpr std::string_view kDiffuse = "max(N·L, 0)";
  static constexpr std::string_view kSpecular = "π·D·F·G/(4·N·E)";
  static constexpr std::string_view kDirection = "H";
  static constexpr bool kUsesShininess = false;
  static constexpr bool kPowerOfTwoLoops = false;
  static constexpr std::array<LightingModelParameter, 2> kParameters{{
      {"roughness", 0.3f, 0.001f, 1.0f, false, "Cook–Torrance: the GGX width α (not squared)"},
      {"f0", 0.04f, 0.0f, 1.0f, false, "Cook–Torrance: Schlick's F0, the Fresnel reflectance at normal incidence"},
  }};
  static constexpr std::array<LightingModelQuantity, 6> kQuantities{{
      {"N·H", "N·normalize(L + E)"},
      {"N·E", "cos θr"},
      {"E·H", "cos θd"},
      {"D", "α²/(π·((N·H)²·(α²−1) + 1)²)"},
      {"F", "F0 + (1 − F0)·(1 − E·H)^5"},
      {"G", "G1(N·L)·G1(N·E), G1(x) = 2x/(x + √(α² + (1−α²)·x²))"},
  }};

  static ModelConstants prepare(std::span<const float> p) { return {p[0] * p[0], p[1], 0.0f, 0.0f}; }

  // What depends on E only, once per point: N·E and 1/(N·E + √(α² + (1 − α²)(N·E)²)).
  template <class T>
  struct PerPoint {
    T NdotE, ne, rootE, invE;
  };
  template <class T>
  PHONG_LIGHTING_INLINE static PerPoint<T> perPoint(const Vec3<T>& N, const Vec3<T>& E, const ModelConstants& k) {
    using std::max;
    using std::sqrt;
    const T zero(0.0f), one(1.0f), a2(k[0]);
    const T NdotE = dot(N, E), ne = max(NdotE, zero);
    const T rootE = sqrt(a2 + (one - a2) * ne * ne);
    return {NdotE, ne, rootE, one / (ne + rootE)};
  }

  template <class T, class Power>
  PHONG_LIGHTING_INLINE static ModelTerms<T> terms(const LightGeometry<T>& g, const Vec3<T>&, const Vec3<T>& E,
                                                   const ModelConstants& k, const Power&, const PerPoint<T>& pp) {
    using std::max;
    using std::min;
    using std::sqrt;
    const T zero(0.0f), one(1.0f);
    const T a2(k[0]), F0(k[1]);
    ModelTerms<T> t;
    // H = (L + E)/|L + E| is not normalised for the weight: with s = |L + E|², N·H = (N·L + N·E)/√s,
    // E·H = √s/2 and d = (N·H)²·(α² − 1) + 1 = num/s, num = (N·L + N·E)²·(α² − 1) + s — a division and
    // two dot products fewer per light than through H. s from the vector toL + E·|LV| = |LV|·(L + E)
    // (not as 2 + 2·L·E, which loses s's digits where L ≈ −E: the paper's test at grazing incidence).
    const Vec3<T> Hraw = g.toL + E * g.lengthToL;
    const T s = dot(Hraw, Hraw) * (g.invLV * g.invLV);
    const T sum = g.NdotL + pp.NdotE;
    const T EdotH = min(T(0.5f) * sqrt(s), one);
    const T num = sum * sum * (a2 - one) + s;
    const T m = one - EdotH, m2 = m * m;
    const T F = F0 + (one - F0) * (m2 * m2 * m);
    const T nl = max(g.NdotL, zero);
    const T rootL = sqrt(a2 + (one - a2) * nl * nl);
    // The specular weight is linear in the reciprocal: a SIMD estimate of it only scales the colour.
    const T spec = a2 * F * nl * pp.invE * (s * s) * reciprocal(num * num * (nl + rootL));
    t.diffuse = nl;
    t.specular = select(g.NdotL > zero, select(pp.NdotE > zero, spec, zero), zero);
    // For explain (a light loop does not read them: they compile away).
    const T NdotH = sum * rsqrt(s);
    t.direction = normalize(Hraw);  // as Blinn-Phong's H
    t.RdotE = NdotH;
    t.q[0] = NdotH;
    t.q[1] = pp.NdotE;
    t.q[2] = EdotH;
    t.q[3] = a2 * (s * s) / (T(3.14159265358979f) * num * num);
    t.q[4] = F;
    t.q[5] = (T(2.0f) * nl / (nl + rootL)) * (T(2.0f) * pp.ne / (pp.ne + pp.rootE));
    return t;
  }
};

}  // namespace phong::lighting::models
