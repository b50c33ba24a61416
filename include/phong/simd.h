// phong/simd.h — which instruction set the fast renderer runs with.
//
// The tiled renderer's hot paths (vertex batch, cull pass, rasterizer, attribute planes, the light loops,
// byte packing) are compiled for several SIMD targets in one build; the best one the processor supports
// is used unless a client asks for another (RenderOptions::simd) or the PHONG_SIMD environment variable
// names one. Every target computes the same images (tests/conformance/expected-differences.md says where
// and why a byte may differ by 1/255).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace phong {

enum class SimdTarget {
  Scalar,  // one lane, any processor: the always-correct fallback
  Sse4,    // x86-64: SSE4.2, 4 lanes
  Avx2,    // x86-64: AVX2 + FMA + BMI2, 8 lanes
  Avx512,  // x86-64: AVX-512 F/CD/BW/DQ/VL/VBMI + BMI2, 16 lanes
  Neon,    // AArch64: Advanced SIMD, 4 lanes
  Simd128,  // WebAssembly: SIMD128, 4 lanes (the web build, docs/web.md)
  Native,  // a PHONG_NATIVE build: everything compiled for the building machine (-march=native)
};

// "scalar", "sse4", "avx2", "avx512", "neon", "simd128", "native".
const char* simdTargetName(SimdTarget target);
std::optional<SimdTarget> simdTargetFromName(std::string_view name);
// The names of the targets this build was compiled for, best first, joined by `separator`
// ("avx512|avx2|sse4|scalar"); with `supportedOnly`, of those this processor runs.
std::string simdTargetNameList(bool supportedOnly = false, const char* separator = "|");

// The targets this build carries, best first.
std::span<const SimdTarget> compiledSimdTargets();
// Whether this build carries `target` and this processor (and its operating system) can run it.
bool simdTargetSupported(SimdTarget target);
// The best target of this build that this processor runs.
SimdTarget bestSimdTarget();

// The target a Renderer uses when none is asked for: the one named by the PHONG_SIMD environment variable
// if it is set, else bestSimdTarget(). Throws phong::Error (Usage) when PHONG_SIMD names an unknown target
// or one this processor or build lacks.
SimdTarget defaultSimdTarget();

// `target` if this build and processor run it; else throws phong::Error (Usage), naming what it is and
// what the processor can run. `what` names where the request came from ("--simd", "PHONG_SIMD").
SimdTarget checkedSimdTarget(SimdTarget target, const std::string& what);

}  // namespace phong
