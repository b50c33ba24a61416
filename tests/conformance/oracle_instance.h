// tests/conformance/oracle_instance.h — the one GL reference of a conformance test process.
//
// Every test of the suite draws with this instance, made once with the options the suite's numbers are
// measured with (expected-differences.md): llvmpipe's float texture sampling (GlOptions::floatSampling), so
// that bilinear weights are the spec's rather than 8-bit fixed point. That option is read when Mesa loads, so
// a second instance with other options could not have them: there is only this one.
#pragma once

#include <string>

#include "gl_reference.h"

namespace phong::conformance {

// nullptr when no GL reference can be made; `why` then says why (for GTEST_SKIP).
oracle::GlReference* glReference(std::string* why);

}  // namespace phong::conformance
