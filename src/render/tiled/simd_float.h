// A SIMD float batch for the reflection model: the type lighting.h is instantiated with in the tiled
// renderer, so the fast path evaluates the very same equation as the reference.
//
// Built on std::experimental::simd (the Parallelism TS 2, shipped with GCC): native_simd<float> is 16 lanes
// when compiled for AVX-512, 8 for AVX2, 4 for SSE4 and NEON, and one lane (simd_abi::scalar) for the scalar
// target — every target is this same source compiled with its own flags (cmake/PhongSimd.cmake). A batch is
// kRegisters native registers side by side, to give the out-of-order core independent work when the
// model's dependency chain (dot, rsqrt, dot, the power) is the limit; one register measured fastest (two:
// register pressure; std::experimental::fixed_size_simd<float, 32> compiled its bit casts to scalar code),
// docs/performance.md.
//
// The wrapper lives in phong::simd so that the unqualified calls in lighting.h (sqrt, pow, max, min,
// select) find these overloads by argument-dependent lookup.
//
// pow is exp2(y·log2(x)) with polynomial approximations (absolute error below 2e-5 over x in [0,1] and
// y in [0,128], far inside the 1/255 of an 8-bit channel; tests/kernels/test_tiled_kernels.cpp holds that), because
// the TS's pow is a scalar loop.
#pragma once

#include "core/fast_path.h"

#include <cstdint>
#include <version>  // names the standard library
#if defined(_LIBCPP_VERSION)
// libc++ (Emscripten's: the web build) declares the TS but implements none of it: simd_one_lane.h stands in
// for the scalar target, simd_wasm128.h for WebAssembly's SIMD128.
#if defined(PHONG_SIMD_SCALAR)
#include "render/tiled/simd_one_lane.h"
#elif defined(__wasm_simd128__)
#include "render/tiled/simd_wasm128.h"
#else
#error "libc++ has no std::experimental::simd: build the scalar or the simd128 target (PHONG_SIMD_TARGETS)"
#endif
#else
#include <experimental/simd>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

// The wrappers must disappear into the code that uses them: without this GCC keeps some as calls.
#define PHONG_SIMD_INLINE [[gnu::always_inline]] inline
// ... and so must the lambdas they are written with (GCC otherwise outlines e.g. max as a call per use).
#define PHONG_SIMD_LAMBDA __attribute__((always_inline))

namespace phong::simd {

#if defined(_LIBCPP_VERSION) && defined(PHONG_SIMD_SCALAR)
namespace stdx = one_lane;
#elif defined(_LIBCPP_VERSION)
namespace stdx = wasm128;
#else
namespace stdx = std::experimental;
#endif

#if defined(PHONG_SIMD_SCALAR)
using NativeFloat = stdx::simd<float, stdx::simd_abi::scalar>;  // the scalar target: one lane
#else
using NativeFloat = stdx::native_simd<float>;  // the widest the target's flags allow
#endif
using NativeInt = stdx::rebind_simd_t<std::int32_t, NativeFloat>;
using NativeMask = NativeFloat::mask_type;
inline constexpr int kRegisters = 1;
inline constexpr int kNativeLanes = static_cast<int>(NativeFloat::size());

struct Mask {
  NativeMask m[kRegisters];
};

struct Float {
  static constexpr int kLanes = kRegisters * kNativeLanes;
  NativeFloat v[kRegisters];

  Float() = default;
  // A broadcast. With the x86 targets' intrinsic: in a large function GCC 12 stops inlining the TS's
  // broadcast, which then costs a call per lane (measured: half the time of the textured shading).
  PHONG_SIMD_INLINE explicit Float(float s) {
#if defined(PHONG_SIMD_SCALAR) || !(defined(__x86_64__) || defined(__i386__))
    for (int r = 0; r < kRegisters; ++r) v[r] = NativeFloat(s);
#elif defined(__AVX512F__)
    for (int r = 0; r < kRegisters; ++r) v[r] = NativeFloat(_mm512_set1_ps(s));
#elif defined(__AVX__)
    for (int r = 0; r < kRegisters; ++r) v[r] = NativeFloat(_mm256_set1_ps(s));
#else
    for (int r = 0; r < kRegisters; ++r) v[r] = NativeFloat(_mm_set1_ps(s));
#endif
  }
  template <class G>
  static Float generate(G&& g) {
    Float f;
    for (int r = 0; r < kRegisters; ++r)
      f.v[r] = NativeFloat([&](auto i) PHONG_SIMD_LAMBDA { return g(r * kNativeLanes + static_cast<int>(i)); });
    return f;
  }
  float operator[](int i) const { return v[i / kNativeLanes][i % kNativeLanes]; }
  // kLanes floats from memory: a vector load, where generate's lane-by-lane construction is not always
  // inlined (GCC 12 calls a generator per lane).
  PHONG_SIMD_INLINE static Float load(const float* p) {
    Float f;
    for (int r = 0; r < kRegisters; ++r) f.v[r].copy_from(p + r * kNativeLanes, stdx::element_aligned);
    return f;
  }
};

// Applies a native operation register by register.
template <class F>
PHONG_SIMD_INLINE Float map(F&& f, const Float& a) {
  Float r;
  for (int i = 0; i < kRegisters; ++i) r.v[i] = f(a.v[i]);
  return r;
}
template <class F>
PHONG_SIMD_INLINE Float map(F&& f, const Float& a, const Float& b) {
  Float r;
  for (int i = 0; i < kRegisters; ++i) r.v[i] = f(a.v[i], b.v[i]);
  return r;
}
template <class F>
PHONG_SIMD_INLINE Mask compare(F&& f, const Float& a, const Float& b) {
  Mask m;
  for (int i = 0; i < kRegisters; ++i) m.m[i] = f(a.v[i], b.v[i]);
  return m;
}

PHONG_SIMD_INLINE Float operator+(const Float& a, const Float& b) { return map([](auto x, auto y) PHONG_SIMD_LAMBDA { return x + y; }, a, b); }
PHONG_SIMD_INLINE Float operator-(const Float& a, const Float& b) { return map([](auto x, auto y) PHONG_SIMD_LAMBDA { return x - y; }, a, b); }
PHONG_SIMD_INLINE Float operator*(const Float& a, const Float& b) { return map([](auto x, auto y) PHONG_SIMD_LAMBDA { return x * y; }, a, b); }
PHONG_SIMD_INLINE Float operator/(const Float& a, const Float& b) { return map([](auto x, auto y) PHONG_SIMD_LAMBDA { return x / y; }, a, b); }
PHONG_SIMD_INLINE Float operator-(const Float& a) { return map([](auto x) PHONG_SIMD_LAMBDA { return -x; }, a); }
PHONG_SIMD_INLINE Mask operator<(const Float& a, const Float& b) { return compare([](auto x, auto y) PHONG_SIMD_LAMBDA { return x < y; }, a, b); }
PHONG_SIMD_INLINE Mask operator<=(const Float& a, const Float& b) { return compare([](auto x, auto y) PHONG_SIMD_LAMBDA { return x <= y; }, a, b); }
PHONG_SIMD_INLINE Mask operator>(const Float& a, const Float& b) { return compare([](auto x, auto y) PHONG_SIMD_LAMBDA { return x > y; }, a, b); }
PHONG_SIMD_INLINE Mask operator>=(const Float& a, const Float& b) { return compare([](auto x, auto y) PHONG_SIMD_LAMBDA { return x >= y; }, a, b); }
PHONG_SIMD_INLINE Mask operator==(const Float& a, const Float& b) { return compare([](auto x, auto y) PHONG_SIMD_LAMBDA { return x == y; }, a, b); }
PHONG_SIMD_INLINE Mask operator&&(const Mask& a, const Mask& b) {
  Mask m;
  for (int i = 0; i < kRegisters; ++i) m.m[i] = a.m[i] && b.m[i];
  return m;
}

// Whether every lane of the mask is set.
PHONG_SIMD_INLINE bool all(const Mask& m) {
  for (int i = 0; i < kRegisters; ++i)
    if (!stdx::all_of(m.m[i])) return false;
  return true;
}

PHONG_SIMD_INLINE Float select(const Mask& m, const Float& a, const Float& b) {
  Float r = b;
  for (int i = 0; i < kRegisters; ++i) stdx::where(m.m[i], r.v[i]) = a.v[i];
  return r;
}
// max and min are written out register by register: as lambdas through map, GCC outlined them (a call in
// the pixel loop, and every vector register spilled around it).
PHONG_SIMD_INLINE Float max(const Float& a, const Float& b) {
  Float r;
  for (int i = 0; i < kRegisters; ++i) r.v[i] = stdx::max(a.v[i], b.v[i]);
  return r;
}
PHONG_SIMD_INLINE Float min(const Float& a, const Float& b) {
  Float r;
  for (int i = 0; i < kRegisters; ++i) r.v[i] = stdx::min(a.v[i], b.v[i]);
  return r;
}
PHONG_SIMD_INLINE Float sqrt(const Float& a) { return map([](auto x) PHONG_SIMD_LAMBDA { return stdx::sqrt(x); }, a); }
PHONG_SIMD_INLINE Float floor(const Float& a) { return map([](auto x) PHONG_SIMD_LAMBDA { return stdx::floor(x); }, a); }

// log2 for x > 0 (normal numbers): x = m·2^e with m in [√½, √2) — e and m from the bits by integer
// arithmetic, (bits − bits(√½)) >> 23 and bits − (e << 23), with no compare or blend — and
// log2 m = u·q(u), u = m − 1, q a degree-6 polynomial fitted to log2(1+u)/u over u in [√½−1, √2−1] (near-
// minimax: relative error below 1.2e-6, absolute below 6e-7). Written as u·q(u), the error shrinks with
// log2 m itself, which is what pow needs: exp2(y·log2 x) turns a relative error δ of the logarithm into an
// absolute one below δ/e for every y. Measured against the atanh series it replaced (a division, then t to
// t^9): half the time per vector in isolation (docs/performance.md).
PHONG_SIMD_INLINE NativeFloat log2(const NativeFloat& x) {
  const NativeInt bits = stdx::__proposed::simd_bit_cast<NativeInt>(x);
  const NativeInt e = (bits - 0x3F3504F3) >> 23;  // 0x3F3504F3: √½
  const NativeFloat m = stdx::__proposed::simd_bit_cast<NativeFloat>(bits - (e << 23));
  const NativeFloat u = m - 1.0f, u2 = u * u, u4 = u2 * u2;
  // Estrin's scheme, not Horner's: the same terms in fewer dependent steps (the light loop waits on it).
  const NativeFloat q = ((1.44269633f + u * -0.721367717f) + u2 * (0.480648696f + u * -0.359184802f)) +
                        u4 * ((0.295099795f + u * -0.270977587f) + u2 * 0.176167130f);
  return stdx::static_simd_cast<NativeFloat>(e) + u * q;
}

// exp2 for any x: 2^n · 2^f with n = floor(x), f in [0,1), 2^f by a degree-5 polynomial 1 + f·r(f) fitted
// over [0, 1] (near-minimax relative error, below 1e-7; exactly 1 at f = 0, so that exp2 of an integer and
// pow(1, y) are exact); x is clamped to [−126, 127] so the result stays a normal
// float (or 0 after 2^−126).
PHONG_SIMD_INLINE NativeFloat exp2(const NativeFloat& xIn) {
#if defined(__AVX512F__)
  // vminps/vmaxps return their second operand for a NaN first one: NaN becomes 127 and the conversion
  // below never sees NaN (a C++ float-to-int cast of NaN is undefined).
  const NativeFloat x(_mm512_max_ps(_mm512_min_ps(static_cast<__m512>(xIn), _mm512_set1_ps(127.0f)),
                                    _mm512_set1_ps(-126.0f)));
#else
  NativeFloat x = xIn;
  stdx::where(!(x == x), x) = NativeFloat(0.0f);  // NaN
  x = stdx::min(stdx::max(x, NativeFloat(-126.0f)), NativeFloat(127.0f));
#endif
  const NativeFloat n = stdx::floor(x);
  const NativeFloat f = x - n, f2 = f * f, f4 = f2 * f2;
  // Estrin's scheme (as log2's): three independent pairs, then f² and f⁴ join them.
  const NativeFloat p = ((1.0f + f * 0.693151295f) + f2 * (0.240164444f + f * 0.0557999127f)) +
                        f4 * (0.00901702978f + f * 0.0018671304f);
  const NativeInt scale = (stdx::static_simd_cast<NativeInt>(n) + 127) << 23;
  return p * stdx::__proposed::simd_bit_cast<NativeFloat>(scale);
}

#if defined(__AVX512F__)
// The estimate y and its Newton–Raphson step y·(3/2 − ½·x·y²), written 3/2·y − ((x·y)·(½·y))·y: x·y
// first, so that a denormal x does not lose its bits to ½·x, and three steps after y, as many as the plain
// form.
PHONG_SIMD_INLINE __m512 rsqrtStep(__m512 xv, __m512 y) {
  const __m512 h = _mm512_mul_ps(_mm512_mul_ps(xv, y), _mm512_mul_ps(_mm512_set1_ps(0.5f), y));
  return _mm512_fnmadd_ps(h, y, _mm512_mul_ps(_mm512_set1_ps(1.5f), y));
}
#endif

// 1/√x. AVX-512: the hardware estimate rsqrt14 refined by one Newton–Raphson step to within 2 ulp of the
// correctly rounded value, instead of a square root and a division. Every other target: 1/sqrt(x), both
// correctly rounded (IEEE 754), so that the image is the same on every processor of the target: AVX's
// 12-bit rsqrt estimate is not specified to the bit, and AMD's, Intel's and QEMU's differ (the same AVX2
// build drew 6 of the demo's 518 400 pixels 1/255 apart on an AMD processor and under qemu-x86_64 -cpu max).
// The exact form also measured no slower on the AVX2 plane (docs/performance.md).
// The step turns the estimate's exact 0 (x = +inf) and ±inf (x = ±0) into NaN (0·inf); those lanes keep the
// estimate, which is then the scalar 1/√x. With AVX-512DQ they are found by classifying the estimate
// (vfpclassps, beside the step rather than after it: the light loop's dependency chain is the limit).
PHONG_SIMD_INLINE NativeFloat rsqrt(const NativeFloat& x) {
#if defined(__AVX512F__)  // native_simd<float> is then one __m512
  const __m512 xv = static_cast<__m512>(x);
  const __m512 y = _mm512_rsqrt14_ps(xv);
  const __m512 step = rsqrtStep(xv, y);
#if defined(__AVX512DQ__)
  const __mmask16 keep = _mm512_fpclass_ps_mask(y, 0x02 | 0x04 | 0x08 | 0x10);  // estimate ±0 or ±inf
#else
  const __mmask16 keep = _mm512_cmp_ps_mask(step, step, _CMP_UNORD_Q);  // the step's NaN
#endif
  return NativeFloat(_mm512_mask_mov_ps(step, keep, y));
#else
  return 1.0f / stdx::sqrt(x);
#endif
}
PHONG_SIMD_INLINE Float rsqrt(const Float& a) { return map([](auto x) PHONG_SIMD_LAMBDA { return rsqrt(x); }, a); }

// 1/√x for finite x > 0, as rsqrt; 0 and ±inf give NaN (the step's 0·inf), which saves the fix-up's two
// operations (classify, blend) where no caller needs those lanes: the light loop's 1/|LV| (|LV| and the
// attenuation are NaN there whatever it returns; lighting.h) and a normal whose length is checked anyway.
// Measured: 4% of the 8-light plane on one thread.
PHONG_SIMD_INLINE NativeFloat rsqrtFinite(const NativeFloat& x) {
#if defined(__AVX512F__)
  const __m512 xv = static_cast<__m512>(x);
  return NativeFloat(rsqrtStep(xv, _mm512_rsqrt14_ps(xv)));
#else
  return rsqrt(x);
#endif
}
PHONG_SIMD_INLINE Float rsqrtFinite(const Float& a) {
  return map([](auto x) PHONG_SIMD_LAMBDA { return rsqrtFinite(x); }, a);
}

// 1/x for the attenuation, 1/(kc + kl·|LV| + kq·|LV|²), once per light and pixel: the hardware estimate
// (AVX-512 rcp14) as it is, relative error below 2^-14. The attenuation scales a light's colour linearly,
// so this moves an 8-bit channel by at most 255·2^-14 ≈ 0.016 of a step (tests/kernels/test_tiled_kernels.cpp holds
// the model within one step of double precision); a Newton–Raphson step (to 2^-27) cost 8% of the 8-light
// plane, on the light loop's dependency chain. rcp14 is exact where it matters: 1/±0 = ±inf, 1/±inf = ±0.
PHONG_SIMD_INLINE NativeFloat reciprocal(const NativeFloat& x) {
#if defined(__AVX512F__)
  return NativeFloat(_mm512_rcp14_ps(static_cast<__m512>(x)));
#else
  return 1.0f / x;
#endif
}
PHONG_SIMD_INLINE Float reciprocal(const Float& a) { return map([](auto x) PHONG_SIMD_LAMBDA { return reciprocal(x); }, a); }

// x^y for x >= 0 and a uniform exponent y (a shininess, a spot exponent; Minnaert's k − 1 may be
// negative, and takes exp2(y·log2 x) as every non-integral one, for x > 0), with 0^0 = 1 (OpenGL's
// shininess 0) and 0 for x <= 0 otherwise. An integral exponent, the common case, is exact repeated squaring (at most 2·log2 y
// multiplications); any other goes through exp2(y·log2 x).
//
// Powers below 2^-50 are 0 here: far below what an 8-bit channel or the float sums can show. Left to the
// squarings, the power of a small base (R·E of most pixels, away from the highlight) becomes a denormal
// float, and each product with one costs the processor a microcode assist (measured: the 8-light plane at
// shininess 100, where R·E^64 is denormal at most pixels, 0.74 of the time without them). For an integral
// exponent n with 2^(L−1) <= n < 2^L, a base below kPowFloor[L] = 2^(−100/2^L) has a power below 2^-50
// and is set to 0; every other base keeps its squares and products at or above 2^-100, normal floats.
// exp2 never returns a denormal (its argument is clamped at −126); flushing its tiny results too was
// measured slower (shininess 12.5: 1.02), and the same floor in KnownFacts' squarings gained nothing (the
// Phong plane at 32: 0.97, Blinn-Phong's 1.04; their powers are rarely denormal).
inline constexpr float kPowFloor[12] = {0.0f,           0x1p-50f,       0x1p-25f,       0x1.6a09e6p-13f,
                                        0x1.ae89fap-7f, 0x1.d5818ep-4f, 0x1.5ab07ep-2f, 0x1.29e9e0p-1f,
                                        0x1.868d9ap-1f, 0x1.bf2c26p-1f, 0x1.de7d56p-1f, 0x1.eef617p-1f};
PHONG_SIMD_INLINE Float pow(const Float& xIn, float y) {
  if (y >= 0.0f && y <= 1024.0f && y == static_cast<float>(static_cast<int>(y))) {
    const int n = static_cast<int>(y);
    Float x = xIn;
    if (n > 0) {
      const float floor = kPowFloor[32 - __builtin_clz(static_cast<unsigned>(n))];  // index: n's bit length
      x = select(x < Float(floor), Float(0.0f), x);
    }
    if (n > 0 && (n & (n - 1)) == 0) {
      // A power of two (the usual shininess: 8, 16, 32, 64, 128): k squarings, entered at the right depth
      // of one straight-line chain. Measured: ~10% of the 8-light plane against the loop below, whose
      // branches split the light loop's body.
      Float b = x;
      switch (__builtin_ctz(static_cast<unsigned>(n))) {
        case 10: b = b * b; [[fallthrough]];
        case 9: b = b * b; [[fallthrough]];
        case 8: b = b * b; [[fallthrough]];
        case 7: b = b * b; [[fallthrough]];
        case 6: b = b * b; [[fallthrough]];
        case 5: b = b * b; [[fallthrough]];
        case 4: b = b * b; [[fallthrough]];
        case 3: b = b * b; [[fallthrough]];
        case 2: b = b * b; [[fallthrough]];
        case 1: b = b * b; [[fallthrough]];
        default: break;
      }
      return b;
    }
    Float result(1.0f), base = x;
    for (int n = static_cast<int>(y); n > 0; n >>= 1) {
      if (n & 1) result = result * base;
      if (n > 1) base = base * base;
    }
    return result;
  }
  Float r;
  for (int i = 0; i < kRegisters; ++i) {
    NativeFloat v = exp2(y * log2(stdx::max(xIn.v[i], NativeFloat(1.17549435e-38f))));
    stdx::where(!(xIn.v[i] > 0.0f), v) = NativeFloat(y == 0.0f ? 1.0f : 0.0f);
    r.v[i] = v;
  }
  return r;
}

}  // namespace phong::simd
