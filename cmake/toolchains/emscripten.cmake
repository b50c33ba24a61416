# The web build (issue 21; docs/web.md): the library compiled to WebAssembly with Debian's Emscripten
# (`emscripten`, 3.1.6), for the page of web/. `make web` uses it:
#   cmake -S . -B build/web-build -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/emscripten.cmake
#   cmake --build build/web-build --target phong_web_site
# What differs from a native build, all decided here and in the PHONG_WEB block at the end of CMakeLists.txt:
#   - one SIMD target per module: simd128 (phong-core.wasm: WebAssembly SIMD128, 4 lanes) or, in a second build
#     directory, scalar (phong-core-scalar.wasm, for a browser without SIMD128; the page picks). A module with
#     SIMD128 instructions does not compile at all where they are missing, so one build cannot choose at run
#     time as native builds do; libc++ has no std::experimental::simd (src/render/tiled/simd_wasm128.h and
#     simd_one_lane.h stand in);
#   - no Assimp, libjpeg, libpng or OpenSSL (Emscripten has none of them, and its -sUSE_LIBPNG ports would be
#     downloaded): cmake/web/dependencies.cmake answers their find_package calls with empty targets, and
#     the sources that need them are left out (OBJ, PLY and STL are read by the library's own readers;
#     textures are decoded by the browser: web/browser_images.cpp);
#   - no command line, tests, viewer or Python module: only the library and web/.
if(DEFINED ENV{EMSCRIPTEN})
  set(PHONG_EMSCRIPTEN_ROOT $ENV{EMSCRIPTEN})
else()
  set(PHONG_EMSCRIPTEN_ROOT /usr/share/emscripten)  # Debian's package
endif()
include(${PHONG_EMSCRIPTEN_ROOT}/cmake/Modules/Platform/Emscripten.cmake)

set(PHONG_WEB ON CACHE BOOL "Build the web page's WebAssembly module (web/)")
set(PHONG_SIMD_TARGETS simd128 CACHE STRING "The web build's one SIMD target: simd128 (phong-core.wasm) or scalar (phong-core-scalar.wasm)")
set(PHONG_BUILD_CLI OFF CACHE BOOL "")
set(PHONG_BUILD_TESTS OFF CACHE BOOL "")
set(PHONG_BUILD_VIEWER OFF CACHE BOOL "")
set(PHONG_BUILD_PYTHON OFF CACHE BOOL "")
# stb's headers (libstb-dev) are the one thing from /usr/include the web build compiles: that folder holds
# nothing else (the find_path of CMakeLists.txt would look in Emscripten's sysroot only).
set(PHONG_STB_INCLUDE_DIR /usr/include/stb CACHE PATH "")
set(CMAKE_PROJECT_TOP_LEVEL_INCLUDES ${CMAKE_CURRENT_LIST_DIR}/../web/dependencies.cmake)

# WebAssembly's own exceptions (Chromium 95+, Firefox 100+, Safari 15.2+): phong::Error is how the library
# reports bad input, and Emscripten's default JavaScript-based exceptions would route every call that may
# throw through JavaScript. No contraction of a·b + c into one rounding, as on the scalar target natively
# (WebAssembly has no FMA instruction today; this keeps it so): the page draws the bytes of `phong render
# --simd scalar`.
set(CMAKE_CXX_FLAGS_INIT "-fwasm-exceptions -ffp-contract=off")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-fwasm-exceptions")
# Emscripten's linker runs its JavaScript optimiser with node, which needs Debian's acorn (node-acorn, in
# /usr/share/nodejs): a node not installed by Debian does not look there.
if(EXISTS /usr/share/nodejs/acorn)
  set(CMAKE_CXX_LINKER_LAUNCHER ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
endif()
