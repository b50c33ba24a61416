cmake_minimum_required(VERSION 3.20)
project(phong VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PHONG_WERROR "Treat warnings as errors" OFF)
# The fast path is compiled once per SIMD target (cmake/PhongSimd.cmake) and the processor's best is chosen
# when the library starts, so one build runs everywhere. PHONG_NATIVE=ON builds everything for this machine
# alone (-march=native, one target), as people who build for their own machine may want.
option(PHONG_NATIVE "Optimise for the building machine only (-march=native, no runtime dispatch)" OFF)
include(cmake/PhongSimd.cmake)
if(PHONG_NATIVE)
  add_compile_options(-march=native)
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
#   -DPHONG_SANITIZE=address,undefined   build-asan: the unit suite under ASan + UBSan
#   -DPHONG_SANITIZE=thread              build-tsan: the render tests under TSan
#   -DPHONG_FUZZ=ON (clang)              build-fuzz: the libFuzzer targets of tests/fuzz
set(PHONG_SANITIZE "" CACHE STRING "Sanitizers for the whole build (address,undefined or thread)")
option(PHONG_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(PHONG_SANITIZE)
  # No recovery: a sanitizer report fails the test instead of scrolling past.
  add_compile_options(-fsanitize=${PHONG_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${PHONG_SANITIZE})
endif()
if(PHONG_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PHONG_WERROR)
  add_compile_options(-Werror)
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# The built-in demo scene is compiled in from scenes/demo.json.
set(PHONG_DEMO_JSON ${CMAKE_SOURCE_DIR}/scenes/demo.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PHONG_DEMO_JSON})
file(READ ${PHONG_DEMO_JSON} PHONG_DEMO_JSON_TEXT)
configure_file(src/io/demo_scene.cpp.in ${CMAKE_BINARY_DIR}/generated/demo_scene.cpp @ONLY)

# The fast path: compiled once per SIMD target (cmake/PhongSimd.cmake); everything else once, for the
# baseline of the architecture.
set(PHONG_SIMD_SOURCES src/render/tiled_frame.cpp src/render/light_loops.cpp src/render/light_loops_phong.cpp
                       src/render/light_loops_blinn.cpp src/render/triangle_cull.cpp src/pipeline/vertex_batch.cpp)
list(TRANSFORM PHONG_SIMD_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(PHONG_SIMD_TARGET_LIST "")
foreach(t IN LISTS PHONG_SIMD_TARGETS)
  string(APPEND PHONG_SIMD_TARGET_LIST " X(${t})")
endforeach()
configure_file(src/core/simd_targets.h.in ${CMAKE_BINARY_DIR}/generated/simd_targets.h @ONLY)
find_package(Threads REQUIRED)
phong_simd_objects(PHONG_SIMD_OBJECTS TARGETS ${PHONG_SIMD_TARGETS} SOURCES ${PHONG_SIMD_SOURCES}
                   INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
                   LIBRARIES glm::glm phong_lib)

file(GLOB_RECURSE PHONG_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM PHONG_SOURCES ${PHONG_SIMD_SOURCES})
add_library(phong_lib STATIC ${PHONG_SOURCES} ${CMAKE_BINARY_DIR}/generated/demo_scene.cpp ${PHONG_SIMD_OBJECTS})
set_target_properties(phong_lib PROPERTIES OUTPUT_NAME phong POSITION_INDEPENDENT_CODE ON)
target_include_directories(phong_lib PUBLIC include PRIVATE src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(phong_lib PUBLIC glm::glm Threads::Threads PRIVATE nlohmann_json::nlohmann_json assimp::assimp PkgConfig::STB)
target_compile_definitions(phong_lib PUBLIC PHONG_VERSION="${PROJECT_VERSION}"
                                            GLM_ENABLE_EXPERIMENTAL)

file(GLOB PHONG_CLI_SOURCES CONFIGURE_DEPENDS apps/phong/*.cpp)
add_executable(phong ${PHONG_CLI_SOURCES})
target_include_directories(phong PRIVATE apps/phong)
target_link_libraries(phong PRIVATE phong_lib CLI11::CLI11)

add_subdirectory(apps/phong-view)  # the viewer: only where SDL2 and Dear ImGui are found (its CMakeLists.txt)

if(PHONG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(bench)  # uses the GL reference of tests/oracle
endif()
