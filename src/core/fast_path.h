// Included by every header of the fast path (cmake/PhongSimd.cmake: the sources compiled once per SIMD
// target, each in its own inline namespace PHONG_SIMD_NAMESPACE). Anywhere else its code would be compiled
// for the baseline and linked in one copy beside the targets' (docs/architecture.md, "One build, every
// processor"), so the build stops here instead.
#pragma once

#ifndef PHONG_SIMD_NAMESPACE
#error "a fast-path header: include it only from sources compiled once per SIMD target (cmake/PhongSimd.cmake)"
#endif
