cmake_minimum_required(VERSION 3.21)
project(phong VERSION 0.2.0 LANGUAGES CXX)

# phong builds as the top-level project or inside another one (add_subdirectory(phong)): everything here is
# relative to PROJECT_SOURCE_DIR / PROJECT_BINARY_DIR, and what only phong's own developers need (the tests,
# the benchmark, the viewer, the command line) is built by default only at the top level.
option(PHONG_BUILD_CLI "Build the phong command line (needs CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(PHONG_BUILD_TESTS "Build the test suite and the benchmark (needs PHONG_BUILD_CLI and GoogleTest)"
       ${PROJECT_IS_TOP_LEVEL})
option(PHONG_BUILD_VIEWER "Build phong-view where SDL2, Dear ImGui and OpenGL are found" ${PROJECT_IS_TOP_LEVEL})
# The Python module (python/, issue 17) needs pybind11 and Python's headers: ON by default where they are found.
# The interpreter is Debian's /usr/bin/python3 where it exists (the one python3-numpy serves), else the
# first python3; -DPython_EXECUTABLE=... chooses another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
set(PHONG_PYTHON_DEFAULT OFF)
if(PROJECT_IS_TOP_LEVEL AND pybind11_FOUND AND NOT CMAKE_CROSSCOMPILING)
  set(PHONG_PYTHON_DEFAULT ON)
endif()
option(PHONG_BUILD_PYTHON "Build the Python module (needs pybind11 and Python's headers)" ${PHONG_PYTHON_DEFAULT})
# phong::phong is the shared library unless this is ON (the same variable chooses for find_package(phong)).
option(phong_USE_STATIC_LIBS "Make phong::phong the static library instead of the shared one" OFF)
if(PHONG_BUILD_TESTS AND NOT PHONG_BUILD_CLI)
  message(FATAL_ERROR "PHONG_BUILD_TESTS=ON needs PHONG_BUILD_CLI=ON: the tests run the command line")
endif()
if(PHONG_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "PHONG_BUILD_PYTHON=ON needs pybind11 and Python's headers (Debian: pybind11-dev python3-dev)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  # A change to the library relinks 16 programs (the CLI, the viewer, the test binaries, the Python module):
  # with lld that takes a third of GNU ld's time (docs/performance.md, "Build and test times"). Used where
  # the compiler accepts it; -DPHONG_LLD=OFF keeps the toolchain's linker.
  option(PHONG_LLD "Link with lld where the compiler can use it" ON)
  if(PHONG_LLD AND NOT CMAKE_CROSSCOMPILING)
    include(CheckLinkerFlag)
    check_linker_flag(CXX -fuse-ld=lld PHONG_HAVE_LLD)
    if(PHONG_HAVE_LLD)
      add_link_options(-fuse-ld=lld)
    endif()
  endif()
endif()

option(PHONG_WERROR "Treat warnings as errors" OFF)
# The fast path is compiled once per SIMD target (cmake/PhongSimd.cmake) and the processor's best is chosen
# when the library starts, so one build runs everywhere. PHONG_NATIVE=ON builds everything for this machine
# alone (-march=native, one target), as people who build for their own machine may want.
option(PHONG_NATIVE "Optimise for the building machine only (-march=native, no runtime dispatch)" OFF)
include(${PROJECT_SOURCE_DIR}/cmake/PhongSimd.cmake)
if(PHONG_NATIVE)
  add_compile_options(${PHONG_NATIVE_FLAGS})
  set(PHONG_SIMD_DEFAULT_TARGETS native)
else()
  set(PHONG_SIMD_DEFAULT_TARGETS ${PHONG_SIMD_ALL_TARGETS})
endif()
set(PHONG_SIMD_TARGETS "${PHONG_SIMD_DEFAULT_TARGETS}" CACHE STRING
    "The SIMD targets the fast path is compiled for, best first (of: ${PHONG_SIMD_ALL_TARGETS}; native)")
if(PHONG_NATIVE AND NOT PHONG_SIMD_TARGETS STREQUAL "native")
  message(FATAL_ERROR "PHONG_NATIVE=ON compiles the one target 'native'; leave PHONG_SIMD_TARGETS unset")
endif()
message(STATUS "phong: SIMD targets ${PHONG_SIMD_TARGETS}")
add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitizer and fuzzing builds (issue 7), each in its own build directory (make test / make fuzz set them up):
#   -DPHONG_SANITIZE=address,undefined   any build: the sanitizers with GCC
#   -DPHONG_SANITIZE=thread              build-tsan: the render tests under TSan
#   -DPHONG_FUZZ=ON (clang)              build-fuzz: the libFuzzer targets of tests/fuzz, and the unit suite
#                                        under ASan + UBSan (make test-asan)
set(PHONG_SANITIZE "" CACHE STRING "Sanitizers for the whole build (address,undefined or thread)")
option(PHONG_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(PHONG_SANITIZE)
  # No recovery: a sanitizer report fails the test instead of scrolling past.
  add_compile_options(-fsanitize=${PHONG_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${PHONG_SANITIZE})
endif()
if(PHONG_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PHONG_FUZZ OR PHONG_SANITIZE MATCHES "undefined")
  # stb_image (compiled in src/io/png.cpp) calls memcpy(NULL, src, 0) on empty image chunks: undefined
  # by the letter of C, harmless, and not ours to change. Every other check stays on for that file; JPEG,
  # where stb 2.27 reads and writes out of bounds, goes to libjpeg-turbo instead (src/io/jpeg_decode.cpp).
  set_source_files_properties(src/io/png.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=nonnull-attribute")
endif()

if(PHONG_WERROR)
  add_compile_options(-Werror)
endif()

find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
# JPEG textures: libjpeg-turbo (Debian libjpeg62-turbo-dev), src/io/jpeg_decode.cpp says why not stb.
find_package(JPEG REQUIRED)
# phong batch (src/batch/): 16-bit PNGs (libpng; stb_image_write has none) and the manifests' SHA-256.
find_package(PNG REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# phong batch's PNG writer (src/batch/png_writer.h): libdeflate's CRC-32 and Adler-32. Debian's 1.14 ships
# only a pkg-config file. The web build compiles no batch source: an empty target.
if(PHONG_WEB)
  add_library(PkgConfig::LIBDEFLATE INTERFACE IMPORTED)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
endif()
# stb_image and stb_image_write are compiled into the library (src/io/png.cpp): only their headers are needed.
find_path(PHONG_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
if(NOT PHONG_STB_INCLUDE_DIR)
  message(FATAL_ERROR "stb_image.h and stb_image_write.h not found (Debian: libstb-dev)")
endif()

# The built-in demo scene is compiled in from scenes/demo.json.
set(PHONG_DEMO_JSON ${PROJECT_SOURCE_DIR}/scenes/demo.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PHONG_DEMO_JSON})
file(READ ${PHONG_DEMO_JSON} PHONG_DEMO_JSON_TEXT)
configure_file(src/io/demo_scene.cpp.in ${PROJECT_BINARY_DIR}/generated/demo_scene.cpp @ONLY)

# The fast path: compiled once per SIMD target (cmake/PhongSimd.cmake) — the tiled frame's folder and the
# batched vertex stage; everything else once, for the baseline of the architecture.
file(GLOB PHONG_SIMD_SOURCES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/render/tiled/*.cpp)
list(APPEND PHONG_SIMD_SOURCES src/pipeline/vertex_batch.cpp)
list(TRANSFORM PHONG_SIMD_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
set(PHONG_SIMD_TARGET_LIST "")
foreach(t IN LISTS PHONG_SIMD_TARGETS)
  string(APPEND PHONG_SIMD_TARGET_LIST " X(${t})")
endforeach()
configure_file(src/core/simd_targets.h.in ${PROJECT_BINARY_DIR}/generated/simd_targets.h @ONLY)

# The lighting models: one header each in src/lighting/models/, included by lighting/models.h through this
# generated list, so that adding a model is its file and its line in phong/lighting_models.h.
file(GLOB PHONG_MODEL_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/src
     ${PROJECT_SOURCE_DIR}/src/lighting/models/*.h)
list(SORT PHONG_MODEL_HEADERS)
set(PHONG_MODEL_INCLUDES "// Generated by CMakeLists.txt from src/lighting/models/*.h.\n#pragma once\n")
foreach(h IN LISTS PHONG_MODEL_HEADERS)
  string(APPEND PHONG_MODEL_INCLUDES "#include \"${h}\"\n")
endforeach()
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/generated/lighting/models_all.h CONTENT "${PHONG_MODEL_INCLUDES}")

# ---- the library -----------------------------------------------------------------------------------------
# Compiled once, position-independent (phong_objects), and linked twice: libphong.a (phong_static) and
# libphong.so (phong_shared). phong_lib is the name the project's own programs and tests link: the static
# one, as they also call internal functions.
file(GLOB_RECURSE PHONG_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM PHONG_SOURCES ${PHONG_SIMD_SOURCES})
add_library(phong_objects OBJECT ${PHONG_SOURCES} ${PROJECT_BINARY_DIR}/generated/demo_scene.cpp)
set_target_properties(phong_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
# PHONG_VERSION and GLM_ENABLE_EXPERIMENTAL are for the project's own programs (the public headers need
# neither): not part of the installed interface.
target_compile_definitions(phong_objects PUBLIC $<BUILD_INTERFACE:PHONG_VERSION="${PROJECT_VERSION}">
                                                $<BUILD_INTERFACE:GLM_ENABLE_EXPERIMENTAL>)
# generated/ is public in the build tree: the tests, the bench and the modules include private headers
# (lighting/models.h includes generated/lighting/models_all.h).
target_include_directories(phong_objects PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                           PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(phong_objects SYSTEM PRIVATE ${PHONG_STB_INCLUDE_DIR})
target_link_libraries(phong_objects PUBLIC glm::glm Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json assimp::assimp JPEG::JPEG PNG::PNG OpenSSL::Crypto
                              PkgConfig::LIBDEFLATE)

phong_simd_objects(PHONG_SIMD_OBJECTS TARGETS ${PHONG_SIMD_TARGETS} SOURCES ${PHONG_SIMD_SOURCES}
                   INCLUDES ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
                   LIBRARIES glm::glm phong_objects)
# Both libraries list the isolated SIMD objects; with the Makefile generator each would run their commands
# (at the same time, under -j) unless one target builds them first, after the objects they join.
list(LENGTH PHONG_SIMD_TARGETS PHONG_SIMD_TARGET_COUNT)
if(PHONG_SIMD_TARGET_COUNT GREATER 1)
  add_custom_target(phong_simd_isolated DEPENDS ${PHONG_SIMD_OBJECTS})
  foreach(t IN LISTS PHONG_SIMD_TARGETS)
    add_dependencies(phong_simd_isolated phong_simd_${t})
  endforeach()
endif()

include(GNUInstallDirs)
add_library(phong_static STATIC $<TARGET_OBJECTS:phong_objects> ${PHONG_SIMD_OBJECTS})
add_library(phong_shared SHARED $<TARGET_OBJECTS:phong_objects> ${PHONG_SIMD_OBJECTS})
# 0.x: a minor version may change the ABI, so the soname carries it (libphong.so.0.2).
set_target_properties(phong_shared PROPERTIES VERSION ${PROJECT_VERSION}
                                              SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
foreach(lib phong_static phong_shared)
  if(TARGET phong_simd_isolated)
    add_dependencies(${lib} phong_simd_isolated)
  endif()
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME phong LINKER_LANGUAGE CXX)
  target_compile_features(${lib} PUBLIC cxx_std_20)
  target_compile_definitions(${lib} INTERFACE $<BUILD_INTERFACE:PHONG_VERSION="${PROJECT_VERSION}">
                                              $<BUILD_INTERFACE:GLM_ENABLE_EXPERIMENTAL>)
  target_include_directories(${lib} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # glm is in the public headers; Threads is a link need of both. Assimp, libjpeg, libpng, libcrypto and libdeflate are private: the static
  # library's users link them too ($<LINK_ONLY:> in the export), the shared one carries them.
  target_link_libraries(${lib} PUBLIC glm::glm Threads::Threads PRIVATE assimp::assimp JPEG::JPEG PNG::PNG OpenSSL::Crypto
                                                                       PkgConfig::LIBDEFLATE)
endforeach()
add_library(phong_lib ALIAS phong_static)
add_library(phong::phong_static ALIAS phong_static)
add_library(phong::phong_shared ALIAS phong_shared)
if(phong_USE_STATIC_LIBS)
  add_library(phong::phong ALIAS phong_static)
else()
  add_library(phong::phong ALIAS phong_shared)
endif()

# ---- the programs ----------------------------------------------------------------------------------------
if(PHONG_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  file(GLOB PHONG_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/phong/*.cpp)
  add_executable(phong ${PHONG_CLI_SOURCES})
  target_include_directories(phong PRIVATE ${PROJECT_SOURCE_DIR}/apps/phong)
  target_link_libraries(phong PRIVATE phong_lib CLI11::CLI11)
endif()

if(PHONG_BUILD_VIEWER)
  add_subdirectory(apps/phong-view)  # the viewer: only where SDL2 and Dear ImGui are found (its CMakeLists.txt)
endif()

if(PHONG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(PHONG_BUILD_TESTS)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
    add_subdirectory(bench)  # uses the GL reference of tests/oracle
  endif()
endif()

if(PHONG_BUILD_PYTHON)
  add_subdirectory(python)  # after the tests: it adds its pytest suite to them
endif()

# ---- installing (cmake --install build --prefix DIR; make install PREFIX=DIR) ------------------------------
include(CMakePackageConfigHelpers)
set(PHONG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/phong)
install(DIRECTORY include/phong DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS phong_static phong_shared EXPORT phongTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET phong)
  install(TARGETS phong RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET phong-view)
  install(TARGETS phong-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT phongTargets NAMESPACE phong:: DESTINATION ${PHONG_CMAKE_DIR})
configure_package_config_file(cmake/phongConfig.cmake.in ${PROJECT_BINARY_DIR}/phongConfig.cmake
                              INSTALL_DESTINATION ${PHONG_CMAKE_DIR})
# While the version is 0.x, any minor version may break the API: find_package(phong 0.2) accepts 0.2.x only.
# From 1.0 on this becomes SameMajorVersion.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/phongConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/phongConfig.cmake ${PROJECT_BINARY_DIR}/phongConfigVersion.cmake
        DESTINATION ${PHONG_CMAKE_DIR})
# phong.pc is written when installing, for the prefix installed to (cmake --install --prefix may differ from
# the configured CMAKE_INSTALL_PREFIX): cmake/WritePkgConfig.cmake.
install(CODE "set(PHONG_PC_TEMPLATE \"${PROJECT_SOURCE_DIR}/cmake/phong.pc.in\")
              set(PHONG_PC_OUTPUT \"${PROJECT_BINARY_DIR}/phong.pc\")
              set(PHONG_PC_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
              set(PHONG_PC_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
              set(PHONG_PC_VERSION \"${PROJECT_VERSION}\")
              include(\"${PROJECT_SOURCE_DIR}/cmake/WritePkgConfig.cmake\")")
install(FILES ${PROJECT_BINARY_DIR}/phong.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- the web build (issue 21; docs/web.md) -----------------------------------------------------------------
# Only with cmake/toolchains/emscripten.cmake, which sets PHONG_WEB, the one SIMD target (simd128 or scalar)
# and the stand-ins for the native dependencies (cmake/web/dependencies.cmake). Here: the library without the
# sources that need what the browser has instead — Assimp (the own OBJ/PLY/STL readers remain; mesh_loader.cpp
# says "this build reads OBJ, PLY, STL and scene files" for the rest), libpng and libjpeg (the browser decodes
# textures: web/browser_images.cpp), and phong batch (libpng, libcrypto, processes) — and the page (web/).
if(PHONG_WEB)
  get_target_property(PHONG_WEB_LIBRARY_SOURCES phong_objects SOURCES)
  list(FILTER PHONG_WEB_LIBRARY_SOURCES EXCLUDE
       REGEX "/src/(batch/.*|io/(png_decode|jpeg_decode|assimp_material))\\.cpp$")
  set_property(TARGET phong_objects PROPERTY SOURCES ${PHONG_WEB_LIBRARY_SOURCES})
  target_compile_definitions(phong_objects PRIVATE PHONG_WITHOUT_ASSIMP)
  # Emscripten links no shared libraries (CMake built phong_shared as a second libphong.a): not built.
  set_target_properties(phong_shared PROPERTIES EXCLUDE_FROM_ALL ON OUTPUT_NAME phong_shared)
  add_subdirectory(web)
endif()
