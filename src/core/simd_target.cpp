// The SIMD targets (phong/simd.h; their names are in phong/names.h): which of them this build carries
// (generated from cmake/PhongSimd.cmake's list) and the processor features each one needs — the features
// its compiler flags in cmake/PhongSimd.cmake enable, checked here and nowhere else.
#include "phong/simd.h"

#include <cstdlib>

#include "phong/error.h"
#include "phong/names.h"
#include "simd_targets.h"

namespace phong {

namespace {

// The X-macro's names as enumerators: X(avx2) → SimdTarget::Avx2 (phong/names.h).
constexpr SimdTarget named(std::string_view name) {
  for (const auto& [n, t] : EnumNames<SimdTarget>::names)
    if (n == name) return t;
  throw "a SIMD target names.h does not name";  // in a constant expression: a compile error
}
#define PHONG_TARGET_ENUMERATOR(t) named(#t),
constexpr SimdTarget kCompiled[] = {PHONG_FOR_EACH_SIMD_TARGET(PHONG_TARGET_ENUMERATOR)};
#undef PHONG_TARGET_ENUMERATOR

bool processorRuns(SimdTarget target) {
  switch (target) {
    case SimdTarget::Scalar:
    case SimdTarget::Native:  // built for this machine: it is assumed to run here
      return true;
#if defined(__x86_64__) || defined(__i386__)
    // __builtin_cpu_supports also asks the operating system (XGETBV) whether it saves the AVX and AVX-512
    // registers: a processor with AVX-512 under a kernel that disables it does not qualify.
    case SimdTarget::Sse4:
      return __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
    case SimdTarget::Avx2:
      return processorRuns(SimdTarget::Sse4) && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
    case SimdTarget::Avx512:
      return processorRuns(SimdTarget::Avx2) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512vbmi");
#endif
#if defined(__aarch64__)
    case SimdTarget::Neon:  // Advanced SIMD is part of every AArch64 processor
      return true;
#endif
#if defined(__EMSCRIPTEN__)
    case SimdTarget::Simd128:  // a browser without SIMD128 does not compile a module that has it at all
      return true;
#endif
    default:
      return false;
  }
}

}  // namespace

const char* simdTargetName(SimdTarget target) { return nameOf(target).data(); }  // literals: NUL-terminated

std::optional<SimdTarget> simdTargetFromName(std::string_view name) { return fromName<SimdTarget>(name); }

std::string simdTargetNameList(bool supportedOnly, const char* separator) {
  std::string list;
  for (SimdTarget t : kCompiled) {
    if (supportedOnly && !processorRuns(t)) continue;
    if (!list.empty()) list += separator;
    list += simdTargetName(t);
  }
  return list;
}

std::span<const SimdTarget> compiledSimdTargets() { return kCompiled; }

bool simdTargetSupported(SimdTarget target) {
  for (SimdTarget t : kCompiled)
    if (t == target) return processorRuns(target);
  return false;
}

SimdTarget bestSimdTarget() {
  for (SimdTarget t : kCompiled)
    if (processorRuns(t)) return t;
  return SimdTarget::Scalar;  // not reached: every build carries scalar or native
}

SimdTarget checkedSimdTarget(SimdTarget target, const std::string& what) {
  if (simdTargetSupported(target)) return target;
  const std::string runs = simdTargetNameList(true, ", ");
  bool compiled = false;
  for (SimdTarget t : kCompiled) compiled = compiled || t == target;
  throw Error(ErrorCode::Usage, "", what,
              std::string("SIMD target '") + simdTargetName(target) + "' is not " +
                  (compiled ? "supported by this processor" : "compiled into this build") + " (it runs: " + runs + ")");
}

SimdTarget defaultSimdTarget() {
  const char* env = std::getenv("PHONG_SIMD");
  if (!env || !*env) return bestSimdTarget();
  const std::optional<SimdTarget> t = simdTargetFromName(env);
  if (!t)
    throw Error(ErrorCode::Usage, "", "PHONG_SIMD",
                std::string("unknown SIMD target '") + env + "' (" + simdTargetNameList() + ")");
  return checkedSimdTarget(*t, "PHONG_SIMD");
}

}  // namespace phong
