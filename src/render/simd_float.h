// A SIMD float batch for the reflection model: the type lighting.h is instantiated with in the tiled
// renderer, so the fast path evaluates the very same equation as the reference.
//
// Built on std::experimental::simd (the Parallelism TS 2, shipped with GCC): native_simd<float> is 16 lanes
// when compiled for AVX-512, 8 for AVX2, 4 for SSE2 — the portable fallback is the same source compiled for
// another target. The wrapper lives in phong::simd so that the unqualified calls in lighting.h (sqrt, pow,
// max, min, select) find these overloads by argument-dependent lookup.
//
// pow is exp2(y·log2(x)) with polynomial approximations (relative error below 2e-6 over x in [0,1] and
// y in [0,128], far inside the 1/255 of an 8-bit channel; tests/unit/test_simd.cpp holds that), because
// the library pow of the TS is a scalar loop.
#pragma once

#include <cstdint>
#include <experimental/simd>

namespace phong::simd {

namespace stdx = std::experimental;

using NativeFloat = stdx::native_simd<float>;
using NativeInt = stdx::rebind_simd_t<std::int32_t, NativeFloat>;

struct Mask {
  NativeFloat::mask_type m;
  friend Mask operator&&(const Mask& a, const Mask& b) { return {a.m && b.m}; }
  friend Mask operator||(const Mask& a, const Mask& b) { return {a.m || b.m}; }
  friend Mask operator!(const Mask& a) { return {!a.m}; }
};

struct Float {
  static constexpr int kLanes = static_cast<int>(NativeFloat::size());
  NativeFloat v;

  Float() = default;
  Float(NativeFloat x) : v(x) {}
  explicit Float(float s) : v(s) {}
  template <class G>
  static Float generate(G&& g) {
    return Float(NativeFloat([&](auto i) { return g(static_cast<int>(i)); }));
  }
  float operator[](int i) const { return v[i]; }

  friend Float operator+(const Float& a, const Float& b) { return {a.v + b.v}; }
  friend Float operator-(const Float& a, const Float& b) { return {a.v - b.v}; }
  friend Float operator*(const Float& a, const Float& b) { return {a.v * b.v}; }
  friend Float operator/(const Float& a, const Float& b) { return {a.v / b.v}; }
  friend Float operator-(const Float& a) { return {-a.v}; }
  friend Mask operator<(const Float& a, const Float& b) { return {a.v < b.v}; }
  friend Mask operator<=(const Float& a, const Float& b) { return {a.v <= b.v}; }
  friend Mask operator>(const Float& a, const Float& b) { return {a.v > b.v}; }
  friend Mask operator>=(const Float& a, const Float& b) { return {a.v >= b.v}; }
  friend Mask operator==(const Float& a, const Float& b) { return {a.v == b.v}; }
};

inline Float select(const Mask& m, const Float& a, const Float& b) {
  NativeFloat r = b.v;
  stdx::where(m.m, r) = a.v;
  return {r};
}
inline Float max(const Float& a, const Float& b) { return {stdx::max(a.v, b.v)}; }
inline Float min(const Float& a, const Float& b) { return {stdx::min(a.v, b.v)}; }
inline Float sqrt(const Float& a) { return {stdx::sqrt(a.v)}; }
inline Float floor(const Float& a) { return {stdx::floor(a.v)}; }

// log2 for x > 0 (normal numbers): x = m·2^e with m in [√½, √2), then log2 m = (2/ln 2)·atanh(t),
// t = (m−1)/(m+1), |t| <= 0.1716, by its odd series to t^9 (truncation below 1e-8).
inline Float log2(const Float& x) {
  const NativeInt bits = stdx::__proposed::simd_bit_cast<NativeInt>(x.v);
  NativeFloat e = stdx::static_simd_cast<NativeFloat>(((bits >> 23) & 0xFF) - 127);
  NativeInt mBits = (bits & 0x007FFFFF) | 0x3F800000;  // m in [1, 2)
  NativeFloat m = stdx::__proposed::simd_bit_cast<NativeFloat>(mBits);
  const auto big = m > NativeFloat(1.41421356f);       // fold [√2, 2) to [√½, 1)
  stdx::where(big, m) = m * 0.5f;
  stdx::where(big, e) = e + 1.0f;
  const NativeFloat t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  const NativeFloat series =
      t * (1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f + t2 * (1.0f / 9.0f)))));
  return {e + series * 2.88539008f};  // 2/ln 2
}

// exp2 for any x: 2^n · 2^f with n = floor(x), f in [0,1), 2^f by its degree-7 Taylor polynomial in f·ln 2
// (error below 3e-6); x is clamped to [−126, 127] so the result stays a normal float (or 0 after 2^−126).
inline Float exp2(const Float& xIn) {
  NativeFloat x = stdx::min(stdx::max(xIn.v, NativeFloat(-126.0f)), NativeFloat(127.0f));
  const NativeFloat n = stdx::floor(x);
  const NativeFloat f = (x - n) * 0.693147181f;  // ln 2
  const NativeFloat p =
      1.0f + f * (1.0f + f * (1.0f / 2 + f * (1.0f / 6 + f * (1.0f / 24 + f * (1.0f / 120 + f * (1.0f / 720 + f * (1.0f / 5040)))))));
  const NativeInt scale = (stdx::static_simd_cast<NativeInt>(n) + 127) << 23;
  return {p * stdx::__proposed::simd_bit_cast<NativeFloat>(scale)};
}

// x^y for x >= 0, y >= 0, with 0^0 = 1 (OpenGL's shininess 0) and 0^y = 0 for y > 0.
inline Float pow(const Float& x, const Float& y) {
  const Float r = exp2(y * log2(max(x, Float(1.17549435e-38f))));
  return select(x > Float(0.0f), r, select(y == Float(0.0f), Float(1.0f), Float(0.0f)));
}

}  // namespace phong::simd
