# The SIMD targets: which instruction sets the fast path is compiled for, and how (docs/architecture.md,
# "One build, every processor"). This file is the only place that knows the compiler flags of a target;
# src/core/simd_target.cpp is the only place that knows the processor features each one needs. The two
# lists must agree (the runtime check tests exactly the features these flags enable).
#
# Each target compiles the fast path's sources once more, with its flags and PHONG_SIMD_NAMESPACE=<target>
# (its entry points live in namespace phong::…::<target>), into one object file whose weak symbols — the
# inline functions and templates it instantiated with its own instruction set (std::vector, glm, our own
# headers) — are renamed <symbol>.<target>: otherwise the linker keeps one copy of each for the whole
# program, possibly the AVX-512 one, and code that runs on every processor would call it.

# GCC 12's AVX-512 intrinsic headers warn of their own `__Y` (GCC bug 105593): silenced for this target only;
# the other targets compile the same code with the warnings on.
set(PHONG_SIMD_FLAGS_avx512 -mavx512f -mavx512cd -mavx512bw -mavx512dq -mavx512vl -mavx512vbmi -mavx2 -mfma
                            -mbmi -mbmi2 -mpopcnt -Wno-uninitialized -Wno-maybe-uninitialized)
set(PHONG_SIMD_FLAGS_avx2 -mavx2 -mfma -mbmi -mbmi2 -mpopcnt)
set(PHONG_SIMD_FLAGS_sse4 -msse4.2 -mpopcnt)
set(PHONG_SIMD_FLAGS_neon "")
set(PHONG_SIMD_FLAGS_simd128 -msimd128)           # WebAssembly (the web build): src/render/tiled/simd_wasm128.h
set(PHONG_SIMD_FLAGS_scalar -DPHONG_SIMD_SCALAR)  # one lane: std::experimental::simd_abi::scalar
set(PHONG_SIMD_FLAGS_native "")                  # PHONG_NATIVE: everything is -march=native already

# PHONG_NATIVE's flags: -march=native, except that Clang gets no AVX-512. With Clang 14 and GCC 12's
# libstdc++, std::experimental::simd's AVX-512 masks (simd_abi::_VecBltnBtmsk) lose masked assignments:
# `where(x < 5, r) = 0` leaves r unchanged, and every select of the light loops with it (the fuzz build's
# kernel tests failed on an AVX-512 processor: pow(1, 1) = 0). GCC compiles the same code correctly; the
# clang build (fuzzing, ASan + UBSan) then checks the AVX2 code.
set(PHONG_NATIVE_FLAGS -march=native)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND PHONG_NATIVE_FLAGS -mno-avx512f)
endif()

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(PHONG_SIMD_ALL_TARGETS avx2 sse4 scalar)  # no AVX-512 with Clang: PHONG_NATIVE_FLAGS says why
  else()
    set(PHONG_SIMD_ALL_TARGETS avx512 avx2 sse4 scalar)
  endif()
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(PHONG_SIMD_ALL_TARGETS neon scalar)
elseif(EMSCRIPTEN)
  # One per module (cmake/toolchains/emscripten.cmake): a browser without SIMD128 cannot compile a module that
  # contains it, so there is nothing to choose between at run time; the page picks the module.
  set(PHONG_SIMD_ALL_TARGETS simd128 scalar)
else()
  set(PHONG_SIMD_ALL_TARGETS scalar)
endif()

# phong_simd_objects(<var> TARGETS <t>... SOURCES <file>... INCLUDES <dir>... LIBRARIES <target>...)
# Sets <var> to the list of isolated object files, one per target, to be added to a library's sources.
function(phong_simd_objects out)
  cmake_parse_arguments(A "" "" "TARGETS;SOURCES;INCLUDES;LIBRARIES" ${ARGN})
  set(objects "")
  list(LENGTH A_TARGETS count)
  foreach(t IN LISTS A_TARGETS)
    set(lib phong_simd_${t})
    add_library(${lib} OBJECT ${A_SOURCES})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${lib} PRIVATE ${PHONG_SIMD_FLAGS_${t}})
    target_compile_definitions(${lib} PRIVATE PHONG_SIMD_NAMESPACE=${t})
    target_include_directories(${lib} PRIVATE ${A_INCLUDES})
    foreach(l IN LISTS A_LIBRARIES)
      # Only the usage requirements (include paths, definitions): the objects are linked by the library.
      target_compile_definitions(${lib} PRIVATE $<TARGET_PROPERTY:${l},INTERFACE_COMPILE_DEFINITIONS>)
      target_include_directories(${lib} PRIVATE $<TARGET_PROPERTY:${l},INTERFACE_INCLUDE_DIRECTORIES>)
    endforeach()
    if(count EQUAL 1)
      # One target (PHONG_NATIVE): nothing to keep apart.
      list(APPEND objects $<TARGET_OBJECTS:${lib}>)
      continue()
    endif()
    set(isolated ${CMAKE_CURRENT_BINARY_DIR}/${lib}.o)
    add_custom_command(
      OUTPUT ${isolated}
      COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:${lib}>,|>" -DTARGET=${t} -DOUTPUT=${isolated}
              -DLINKER=${CMAKE_LINKER} -DNM=${CMAKE_NM} -DOBJCOPY=${CMAKE_OBJCOPY} -DREADELF=${CMAKE_READELF}
              -P ${PROJECT_SOURCE_DIR}/cmake/IsolateSimdObjects.cmake
      DEPENDS ${lib} $<TARGET_OBJECTS:${lib}> ${PROJECT_SOURCE_DIR}/cmake/IsolateSimdObjects.cmake
      VERBATIM
      COMMENT "Isolating the ${t} objects")
    set_source_files_properties(${isolated} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
    list(APPEND objects ${isolated})
  endforeach()
  set(${out} ${objects} PARENT_SCOPE)
endfunction()
