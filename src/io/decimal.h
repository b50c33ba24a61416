// Decimal numbers to and from text, as the floating-point std::from_chars and std::to_chars convert them:
// what the OBJ, PLY and STL readers parse their numbers with, and what the scene writer prints them with.
//
// libstdc++ has both and they are used as they are. LLVM's libc++ has the floating-point from_chars only
// from version 17 and to_chars from 14 (Emscripten 3.1.6's is 13: the web build, docs/web.md); there they are
// done here with the C library, whose strtod and printf are correctly rounded (musl's, Emscripten's), so a
// file gives the same floats in the page as in `phong render`.
//
// parseDecimal, as from_chars(first, last, double&) in the general format:
//   - an optional '-' (never '+'), then "inf", "infinity", "nan" or "nan(chars)" in any case, or digits with
//     an optional '.' and fraction (at least one digit in all) and an optional exponent 'e'/'E' [+-] digits
//     (left unread when it has no digit); no leading spaces, no hexadecimal;
//   - ptr after the longest such prefix; invalid_argument (ptr = first, value untouched) without one;
//   - result_out_of_range (value untouched) where the value overflows to infinity or a non-zero number
//     underflows to 0; a subnormal result is a value.
#pragma once

#include <charconv>
#include <system_error>

#if defined(_LIBCPP_VERSION)
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#endif

namespace phong::io {

inline std::from_chars_result parseDecimal(const char* first, const char* last, double& value) {
#if !defined(_LIBCPP_VERSION)
  return std::from_chars(first, last, value);
#else
  const char* p = first;
  if (p != last && *p == '-') ++p;
  auto word = [&](const char* w) {  // a case-insensitive keyword at p
    const char* q = p;
    for (; *w; ++w, ++q)
      if (q == last || std::tolower(static_cast<unsigned char>(*q)) != *w) return static_cast<const char*>(nullptr);
    return q;
  };
  auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
  const char* end = nullptr;
  bool special = false, nonZero = false;
  if (const char* q = word("infinity")) {
    end = q, special = true;
  } else if (const char* q2 = word("inf")) {
    end = q2, special = true;
  } else if (const char* q3 = word("nan")) {
    end = q3, special = true;
    if (end != last && *end == '(') {  // nan(n-char-sequence)
      const char* r = end + 1;
      while (r != last && (std::isalnum(static_cast<unsigned char>(*r)) || *r == '_')) ++r;
      if (r != last && *r == ')') end = r + 1;
    }
  } else {
    const char* q = p;
    int digits = 0;
    for (; q != last && isDigit(*q); ++q, ++digits) nonZero = nonZero || *q != '0';
    if (q != last && *q == '.')
      for (++q; q != last && isDigit(*q); ++q, ++digits) nonZero = nonZero || *q != '0';
    if (digits == 0) return {first, std::errc::invalid_argument};
    end = q;
    if (q != last && (*q == 'e' || *q == 'E')) {
      const char* r = q + 1;
      if (r != last && (*r == '+' || *r == '-')) ++r;
      if (r != last && isDigit(*r)) {
        while (r != last && isDigit(*r)) ++r;
        end = r;
      }
    }
  }
  const std::string text(first, end);  // strtod reads up to a NUL
  const double v = std::strtod(text.c_str(), nullptr);
  if (!special && (std::isinf(v) || (v == 0.0 && nonZero))) return {end, std::errc::result_out_of_range};
  value = std::isnan(v) && *first == '-' ? -std::fabs(v) : v;  // musl's strtod drops the sign of "-nan"
  return {end, std::errc()};
#endif
}

// formatDecimal, a finite float as the shortest decimal that reads back to it (to_chars(first, last, float)):
// into `buffer` (at least 48 chars), returns the end. Without to_chars: the fewest significant digits (1 to 9;
// 9 always do) that read back — as a double rounded to float, as the scene parser reads them — to the same
// float, written as printf's %f or %e with those digits, whichever is shorter, %f on a tie (to_chars' rule).
inline char* formatDecimal(char* buffer, float v) {
#if !defined(_LIBCPP_VERSION) || _LIBCPP_VERSION >= 14000
  return std::to_chars(buffer, buffer + 48, v).ptr;
#else
  const double d = v;
  char scientific[48];
  int digits = 1, n = 0;
  for (; digits <= 9; ++digits) {
    n = std::snprintf(scientific, sizeof scientific, "%.*e", digits - 1, d);
    if (static_cast<float>(std::strtod(scientific, nullptr)) == v) break;
  }
  const int exponent = std::atoi(std::strchr(scientific, 'e') + 1);
  if (exponent >= -5 && exponent < 24) {  // beyond, %f is longer than %e
    const int decimals = digits - 1 - exponent > 0 ? digits - 1 - exponent : 0;
    const int fixed = std::snprintf(buffer, 48, "%.*f", decimals, d);
    if (fixed <= n) return buffer + fixed;
  }
  std::memcpy(buffer, scientific, static_cast<std::size_t>(n));
  return buffer + n;
#endif
}

}  // namespace phong::io
