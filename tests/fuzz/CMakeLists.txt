# tests/fuzz — libFuzzer targets (issue 7). Configured only with -DPHONG_FUZZ=ON in a separate build
# directory with clang (make fuzz does: CC=clang CXX=clang++ cmake -B build-fuzz -DPHONG_FUZZ=ON); the
# whole library is then built with -fsanitize=fuzzer-no-link,address,undefined and each target links
# -fsanitize=fuzzer. See tests/fuzz/README.md.
foreach(format obj ply stl)
  add_executable(fuzz_${format} fuzz_mesh_readers.cpp)
  target_include_directories(fuzz_${format} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${format} PRIVATE phong_lib)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_obj PRIVATE PHONG_FUZZ_FORMAT=0)
target_compile_definitions(fuzz_ply PRIVATE PHONG_FUZZ_FORMAT=1)
target_compile_definitions(fuzz_stl PRIVATE PHONG_FUZZ_FORMAT=2)

add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE phong_lib)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_render fuzz_render.cpp)
target_link_libraries(fuzz_render PRIVATE phong_lib)
target_link_options(fuzz_render PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_texture fuzz_texture.cpp)
target_include_directories(fuzz_texture PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fuzz_texture PRIVATE phong_lib)
target_link_options(fuzz_texture PRIVATE -fsanitize=fuzzer)
