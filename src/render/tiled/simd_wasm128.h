// The four-lane std::experimental::simd of WebAssembly SIMD128, for the web build's simd128 target (docs/web.md):
// libc++ has no Parallelism TS (simd_one_lane.h says more), so simd_float.h takes native_simd<float> and
// native_simd<int32_t> from here when compiled with -msimd128 (cmake/PhongSimd.cmake).
//
// The same subset as simd_one_lane.h, each operation on four lanes exactly as the one-lane version does on
// one: IEEE 754 add, subtract, multiply, divide and square root (correctly rounded, no fused multiply-add:
// SIMD128 has none), floor, truncating conversions; min and max are f32x4.pmin / pmax, which are std::min and
// std::max lane by lane (b < a ? b : a and a < b ? b : a, so NaN goes where std::min sends it, not IEEE's
// minimum). So a lane computes the very floats the scalar target does, and the images are the same bytes
// (the native sse4 and scalar targets, which relate the same way, are held identical by
// SimdTargets.EveryTargetDrawsTheSameImages; the web test compares this target with `phong render`).
#pragma once

#include "core/fast_path.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include <wasm_simd128.h>

#if !defined(__wasm_simd128__)
#error "simd_wasm128.h needs -msimd128"
#endif

// Every operation must vanish into the code that uses it, as the TS's do.
#define PHONG_WASM128 __attribute__((always_inline)) inline
#define PHONG_WASM128_OP friend __attribute__((always_inline))
// The lanes' operation `op` for the lane type: f32x4 for float, i32x4 for int32_t.
#define PHONG_LANES(op, a, b) (kFloat ? wasm_f32x4_##op(a, b) : wasm_i32x4_##op(a, b))

namespace phong::simd::wasm128 {

struct element_aligned_tag {};
inline constexpr element_aligned_tag element_aligned{};

namespace simd_abi {
struct simd128 {};
}  // namespace simd_abi

template <class T, class Abi = simd_abi::simd128>
class simd;

// Four lanes of all-ones or all-zeros bits, as SIMD128's comparisons give them.
template <class T, class Abi = simd_abi::simd128>
class simd_mask {
 public:
  simd_mask() = default;
  PHONG_WASM128 explicit simd_mask(v128_t bits) : m_(bits) {}
  PHONG_WASM128 bool operator[](std::size_t i) const {
    std::int32_t lanes[4];
    wasm_v128_store(lanes, m_);
    return lanes[i] != 0;
  }
  PHONG_WASM128 v128_t bits() const { return m_; }
  PHONG_WASM128_OP simd_mask operator!(const simd_mask& m) { return simd_mask(wasm_v128_not(m.m_)); }
  PHONG_WASM128_OP simd_mask operator&&(const simd_mask& a, const simd_mask& b) {
    return simd_mask(wasm_v128_and(a.m_, b.m_));
  }
  PHONG_WASM128_OP simd_mask operator||(const simd_mask& a, const simd_mask& b) {
    return simd_mask(wasm_v128_or(a.m_, b.m_));
  }

 private:
  v128_t m_ = wasm_i32x4_splat(0);
};

// float and int32_t, four lanes in one v128.
template <class T, class Abi>
class simd {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, std::int32_t>, "simd128: float or int32_t lanes");
  static constexpr bool kFloat = std::is_same_v<T, float>;

 public:
  using value_type = T;
  using mask_type = simd_mask<T, Abi>;
  static constexpr std::size_t size() { return 4; }

  simd() = default;
  // The TS's broadcast, implicit (`x * 0.5f`).
  PHONG_WASM128 simd(T s)  // NOLINT
      : v_(kFloat ? wasm_f32x4_splat(static_cast<float>(s)) : wasm_i32x4_splat(static_cast<std::int32_t>(s))) {}
  PHONG_WASM128 explicit simd(v128_t v) : v_(v) {}
  // The generator constructor: lane i is g(integral_constant<size_t, i>).
  template <class G, class = decltype(static_cast<T>(std::declval<G&>()(std::integral_constant<std::size_t, 0>())))>
  PHONG_WASM128 explicit simd(G&& g) {
    using I = std::size_t;
    const T lanes[4] = {static_cast<T>(g(std::integral_constant<I, 0>())), static_cast<T>(g(std::integral_constant<I, 1>())),
                        static_cast<T>(g(std::integral_constant<I, 2>())), static_cast<T>(g(std::integral_constant<I, 3>()))};
    v_ = wasm_v128_load(lanes);
  }

  PHONG_WASM128 T operator[](std::size_t i) const {
    T lanes[4];
    wasm_v128_store(lanes, v_);
    return lanes[i];
  }
  PHONG_WASM128 void copy_from(const T* p, element_aligned_tag) { v_ = wasm_v128_load(p); }
  PHONG_WASM128 void copy_to(T* p, element_aligned_tag) const { wasm_v128_store(p, v_); }
  PHONG_WASM128 v128_t bits() const { return v_; }

  PHONG_WASM128_OP simd operator+(const simd& a, const simd& b) { return simd(PHONG_LANES(add, a.v_, b.v_)); }
  PHONG_WASM128_OP simd operator-(const simd& a, const simd& b) { return simd(PHONG_LANES(sub, a.v_, b.v_)); }
  PHONG_WASM128_OP simd operator*(const simd& a, const simd& b) { return simd(PHONG_LANES(mul, a.v_, b.v_)); }
  PHONG_WASM128_OP simd operator/(const simd& a, const simd& b) requires kFloat {
    return simd(wasm_f32x4_div(a.v_, b.v_));
  }
  PHONG_WASM128_OP simd operator-(const simd& a) { return simd(kFloat ? wasm_f32x4_neg(a.v_) : wasm_i32x4_neg(a.v_)); }
  PHONG_WASM128_OP simd operator&(const simd& a, const simd& b) requires(!kFloat) {
    return simd(wasm_v128_and(a.v_, b.v_));
  }
  PHONG_WASM128_OP simd operator|(const simd& a, const simd& b) requires(!kFloat) {
    return simd(wasm_v128_or(a.v_, b.v_));
  }
  PHONG_WASM128_OP simd operator<<(const simd& a, int n) requires(!kFloat) { return simd(wasm_i32x4_shl(a.v_, n)); }
  // Arithmetic, as int32_t's >>.
  PHONG_WASM128_OP simd operator>>(const simd& a, int n) requires(!kFloat) { return simd(wasm_i32x4_shr(a.v_, n)); }
  PHONG_WASM128 simd& operator+=(const simd& b) { return *this = *this + b; }
  PHONG_WASM128 simd& operator-=(const simd& b) { return *this = *this - b; }
  PHONG_WASM128 simd& operator*=(const simd& b) { return *this = *this * b; }

  PHONG_WASM128_OP mask_type operator<(const simd& a, const simd& b) { return mask_type(PHONG_LANES(lt, a.v_, b.v_)); }
  PHONG_WASM128_OP mask_type operator<=(const simd& a, const simd& b) { return mask_type(PHONG_LANES(le, a.v_, b.v_)); }
  PHONG_WASM128_OP mask_type operator>(const simd& a, const simd& b) { return mask_type(PHONG_LANES(gt, a.v_, b.v_)); }
  PHONG_WASM128_OP mask_type operator>=(const simd& a, const simd& b) { return mask_type(PHONG_LANES(ge, a.v_, b.v_)); }
  PHONG_WASM128_OP mask_type operator==(const simd& a, const simd& b) { return mask_type(PHONG_LANES(eq, a.v_, b.v_)); }
  PHONG_WASM128_OP mask_type operator!=(const simd& a, const simd& b) { return mask_type(PHONG_LANES(ne, a.v_, b.v_)); }

 private:
  v128_t v_ = wasm_i32x4_splat(0);
};

template <class T>
using native_simd = simd<T>;

template <class U, class V>
struct rebind_simd;
template <class U, class T, class Abi>
struct rebind_simd<U, simd<T, Abi>> {
  using type = simd<U, Abi>;
};
template <class U, class V>
using rebind_simd_t = typename rebind_simd<U, V>::type;

// where(mask, v) = x: the lanes of x where the mask is set, v's elsewhere.
template <class T, class Abi>
class where_expression {
 public:
  PHONG_WASM128 where_expression(const simd_mask<T, Abi>& m, simd<T, Abi>& v) : m_(m.bits()), v_(v) {}
  PHONG_WASM128 void operator=(const simd<T, Abi>& x) && {
    v_ = simd<T, Abi>(wasm_v128_bitselect(x.bits(), v_.bits(), m_));
  }
  PHONG_WASM128 void operator+=(const simd<T, Abi>& x) && { std::move(*this) = v_ + x; }
  PHONG_WASM128 void operator-=(const simd<T, Abi>& x) && { std::move(*this) = v_ - x; }
  PHONG_WASM128 void operator*=(const simd<T, Abi>& x) && { std::move(*this) = v_ * x; }

 private:
  v128_t m_;
  simd<T, Abi>& v_;
};
template <class T, class Abi>
PHONG_WASM128 where_expression<T, Abi> where(const typename simd<T, Abi>::mask_type& m, simd<T, Abi>& v) {
  return {m, v};
}

template <class T, class Abi>
PHONG_WASM128 bool all_of(const simd_mask<T, Abi>& m) { return wasm_i32x4_all_true(m.bits()); }
template <class T, class Abi>
PHONG_WASM128 bool any_of(const simd_mask<T, Abi>& m) { return wasm_v128_any_true(m.bits()); }
template <class T, class Abi>
PHONG_WASM128 bool none_of(const simd_mask<T, Abi>& m) { return !wasm_v128_any_true(m.bits()); }

// std::min(a, b) = b < a ? b : a and std::max(a, b) = a < b ? b : a, lane by lane: pmin and pmax.
template <class Abi>
PHONG_WASM128 simd<float, Abi> min(const simd<float, Abi>& a, const simd<float, Abi>& b) {
  return simd<float, Abi>(wasm_f32x4_pmin(a.bits(), b.bits()));
}
template <class Abi>
PHONG_WASM128 simd<float, Abi> max(const simd<float, Abi>& a, const simd<float, Abi>& b) {
  return simd<float, Abi>(wasm_f32x4_pmax(a.bits(), b.bits()));
}
template <class Abi>
PHONG_WASM128 simd<float, Abi> sqrt(const simd<float, Abi>& a) { return simd<float, Abi>(wasm_f32x4_sqrt(a.bits())); }
template <class Abi>
PHONG_WASM128 simd<float, Abi> floor(const simd<float, Abi>& a) { return simd<float, Abi>(wasm_f32x4_floor(a.bits())); }

// float → int32_t truncates (saturating outside int32_t's range, where C++'s cast is undefined: the callers
// keep NaN and infinities away); int32_t → float rounds to nearest; same type: the value.
template <class To, class T, class Abi>
PHONG_WASM128 To static_simd_cast(const simd<T, Abi>& a) {
  using U = typename To::value_type;
  if constexpr (std::is_same_v<U, T>)
    return To(a.bits());
  else if constexpr (std::is_same_v<U, std::int32_t>)
    return To(wasm_i32x4_trunc_sat_f32x4(a.bits()));
  else
    return To(wasm_f32x4_convert_i32x4(a.bits()));
}

namespace __proposed {
template <class To, class T, class Abi>
PHONG_WASM128 To simd_bit_cast(const simd<T, Abi>& a) { return To(a.bits()); }
}  // namespace __proposed

}  // namespace phong::simd::wasm128

#undef PHONG_WASM128
#undef PHONG_WASM128_OP
#undef PHONG_LANES
