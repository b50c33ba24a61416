// tests/unit/sanitizers.h — how much sparser a test samples under the address sanitizer (make test-asan),
// where each explained pixel costs a whole instrumented frame: that run looks for memory errors, which the
// same code paths show; the plain build checks every sampled pixel.
#pragma once

namespace phong::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kSparser = 2;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr int kSparser = 2;
#else
inline constexpr int kSparser = 1;
#endif
#else
inline constexpr int kSparser = 1;
#endif

}  // namespace phong::test
