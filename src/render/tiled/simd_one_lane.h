// The one-lane std::experimental::simd, for standard libraries that do not implement the Parallelism TS 2:
// LLVM's libc++ (Emscripten's, so the web build: web/, docs/web.md) declares <experimental/simd>'s
// operators but defines none of them. simd_float.h uses this in place of the TS there, and only for the
// scalar target (PHONG_SIMD_SCALAR), whose batches are one float wide.
//
// It is the subset simd_float.h and pixel_packing.h use, each operation what libstdc++'s scalar ABI
// (bits/simd_scalar.h) does with one value: the plain operator, std::min/std::max (so NaN goes where
// std::min sends it), std::sqrt, std::floor, static_cast and a bit cast (__builtin_bit_cast: libc++ 13 has
// no std::bit_cast). So the scalar target computes the same floats under either library, and the web page
// draws the bytes `phong render --simd scalar` writes (tests/web/).
#pragma once

#include "core/fast_path.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace phong::simd::one_lane {

struct element_aligned_tag {};
inline constexpr element_aligned_tag element_aligned{};

namespace simd_abi {
struct scalar {};
}  // namespace simd_abi

template <class T, class Abi = simd_abi::scalar>
class simd;

template <class T, class Abi = simd_abi::scalar>
class simd_mask {
 public:
  simd_mask() = default;
  explicit simd_mask(bool b) : b_(b) {}
  bool operator[](std::size_t) const { return b_; }
  friend simd_mask operator!(const simd_mask& m) { return simd_mask(!m.b_); }
  friend simd_mask operator&&(const simd_mask& a, const simd_mask& b) { return simd_mask(a.b_ && b.b_); }
  friend simd_mask operator||(const simd_mask& a, const simd_mask& b) { return simd_mask(a.b_ || b.b_); }

 private:
  bool b_ = false;
};

template <class T, class Abi>
class simd {
 public:
  using value_type = T;
  using mask_type = simd_mask<T, Abi>;
  static constexpr std::size_t size() { return 1; }

  simd() = default;
  simd(T v) : v_(v) {}  // NOLINT: the TS's broadcast is implicit (`x * 0.5f`)
  // The generator constructor: g(integral_constant<size_t, 0>).
  template <class G, class = decltype(static_cast<T>(std::declval<G&>()(std::integral_constant<std::size_t, 0>())))>
  explicit simd(G&& g) : v_(static_cast<T>(g(std::integral_constant<std::size_t, 0>()))) {}

  T operator[](std::size_t) const { return v_; }
  void copy_from(const T* p, element_aligned_tag) { v_ = *p; }
  void copy_to(T* p, element_aligned_tag) const { *p = v_; }

  friend simd operator+(const simd& a, const simd& b) { return simd(a.v_ + b.v_); }
  friend simd operator-(const simd& a, const simd& b) { return simd(a.v_ - b.v_); }
  friend simd operator*(const simd& a, const simd& b) { return simd(a.v_ * b.v_); }
  friend simd operator/(const simd& a, const simd& b) { return simd(a.v_ / b.v_); }
  friend simd operator-(const simd& a) { return simd(-a.v_); }
  friend simd operator&(const simd& a, const simd& b) requires std::is_integral_v<T> { return simd(a.v_ & b.v_); }
  friend simd operator|(const simd& a, const simd& b) requires std::is_integral_v<T> { return simd(a.v_ | b.v_); }
  friend simd operator<<(const simd& a, int n) requires std::is_integral_v<T> { return simd(a.v_ << n); }
  friend simd operator>>(const simd& a, int n) requires std::is_integral_v<T> { return simd(a.v_ >> n); }
  simd& operator+=(const simd& b) { return *this = *this + b; }
  simd& operator-=(const simd& b) { return *this = *this - b; }
  simd& operator*=(const simd& b) { return *this = *this * b; }

  friend mask_type operator<(const simd& a, const simd& b) { return mask_type(a.v_ < b.v_); }
  friend mask_type operator<=(const simd& a, const simd& b) { return mask_type(a.v_ <= b.v_); }
  friend mask_type operator>(const simd& a, const simd& b) { return mask_type(a.v_ > b.v_); }
  friend mask_type operator>=(const simd& a, const simd& b) { return mask_type(a.v_ >= b.v_); }
  friend mask_type operator==(const simd& a, const simd& b) { return mask_type(a.v_ == b.v_); }
  friend mask_type operator!=(const simd& a, const simd& b) { return mask_type(a.v_ != b.v_); }

 private:
  T v_{};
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

// where(mask, v) = x: the assignment happens where the mask is set.
template <class T, class Abi>
class where_expression {
 public:
  where_expression(const simd_mask<T, Abi>& m, simd<T, Abi>& v) : set_(m[0]), v_(v) {}
  void operator=(const simd<T, Abi>& x) && {
    if (set_) v_ = x;
  }
  void operator+=(const simd<T, Abi>& x) && {
    if (set_) v_ += x;
  }
  void operator-=(const simd<T, Abi>& x) && {
    if (set_) v_ -= x;
  }
  void operator*=(const simd<T, Abi>& x) && {
    if (set_) v_ *= x;
  }

 private:
  bool set_;
  simd<T, Abi>& v_;
};
template <class T, class Abi>
where_expression<T, Abi> where(const typename simd<T, Abi>::mask_type& m, simd<T, Abi>& v) {
  return {m, v};
}

template <class T, class Abi>
bool all_of(const simd_mask<T, Abi>& m) { return m[0]; }
template <class T, class Abi>
bool any_of(const simd_mask<T, Abi>& m) { return m[0]; }
template <class T, class Abi>
bool none_of(const simd_mask<T, Abi>& m) { return !m[0]; }

template <class T, class Abi>
simd<T, Abi> min(const simd<T, Abi>& a, const simd<T, Abi>& b) { return simd<T, Abi>(std::min(a[0], b[0])); }
template <class T, class Abi>
simd<T, Abi> max(const simd<T, Abi>& a, const simd<T, Abi>& b) { return simd<T, Abi>(std::max(a[0], b[0])); }
template <class T, class Abi>
simd<T, Abi> sqrt(const simd<T, Abi>& a) { return simd<T, Abi>(std::sqrt(a[0])); }
template <class T, class Abi>
simd<T, Abi> floor(const simd<T, Abi>& a) { return simd<T, Abi>(std::floor(a[0])); }

template <class To, class T, class Abi>
To static_simd_cast(const simd<T, Abi>& a) { return To(static_cast<typename To::value_type>(a[0])); }

namespace __proposed {
template <class To, class T, class Abi>
To simd_bit_cast(const simd<T, Abi>& a) { return To(__builtin_bit_cast(typename To::value_type, a[0])); }
}  // namespace __proposed

}  // namespace phong::simd::one_lane
