// lighting/vec3.h — the number-type-generic 3-vector the reflection models are written with
// (lighting.h, lighting/models/): float and double for the reference, a SIMD batch for the fast renderer.
#pragma once

#include <cmath>

#include <glm/vec3.hpp>

// The fast renderer evaluates these on SIMD batches: everything must inline into the pixel loop, or the
// intermediate vectors go through memory.
#if defined(__GNUC__)
#define PHONG_LIGHTING_INLINE [[gnu::always_inline]] inline
#define PHONG_LIGHTING_LAMBDA __attribute__((always_inline))
#else
#define PHONG_LIGHTING_INLINE inline
#define PHONG_LIGHTING_LAMBDA
#endif

namespace phong::lighting {

// ---- a minimal 3-vector over any number type ---------------------------------------------------------

template <class T>
struct Vec3 {
  T x, y, z;

  Vec3() = default;
  constexpr Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  // Broadcast a float vector (a light's or material's parameter) into T.
  static Vec3 from(const glm::vec3& v) { return Vec3(T(v.x), T(v.y), T(v.z)); }

  friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
  friend Vec3 operator*(const Vec3& a, T s) { return {a.x * s, a.y * s, a.z * s}; }
  friend Vec3 operator*(T s, const Vec3& a) { return {a.x * s, a.y * s, a.z * s}; }
  friend Vec3 operator/(const Vec3& a, T s) {
    const T inv = T(1.0f) / s;  // one division, not three
    return {a.x * inv, a.y * inv, a.z * inv};
  }
  friend Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
  Vec3& operator+=(const Vec3& b) {
    x = x + b.x;
    y = y + b.y;
    z = z + b.z;
    return *this;
  }
};

// select, rsqrt, rsqrtFinite and reciprocal for scalars (SIMD types bring their own blend and fast
// reciprocals).
inline float select(bool mask, float a, float b) { return mask ? a : b; }
inline double select(bool mask, double a, double b) { return mask ? a : b; }
inline float rsqrt(float x) { return 1.0f / std::sqrt(x); }
inline double rsqrt(double x) { return 1.0 / std::sqrt(x); }
inline float rsqrtFinite(float x) { return rsqrt(x); }
inline double rsqrtFinite(double x) { return rsqrt(x); }
inline float reciprocal(float x) { return 1.0f / x; }
inline double reciprocal(double x) { return 1.0 / x; }

template <class T>
PHONG_LIGHTING_INLINE T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
PHONG_LIGHTING_INLINE T length(const Vec3<T>& a) {
  using std::sqrt;
  return sqrt(dot(a, a));
}

template <class T>
PHONG_LIGHTING_INLINE Vec3<T> normalize(const Vec3<T>& a) {
  return a * rsqrt(dot(a, a));
}


}  // namespace phong::lighting
