# bench/: phong against Mesa llvmpipe, measured side by side in the same run (`make bench`). Never part of
# the test suite's pass/fail beyond a one-frame smoke run that proves the harness works.
add_executable(phong_bench bench.cpp)
target_link_libraries(phong_bench PRIVATE phong_lib phong_gl_oracle nlohmann_json::nlohmann_json)
target_compile_definitions(phong_bench PRIVATE PHONG_BENCH_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
                                               PHONG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
add_test(NAME bench.smoke COMMAND phong_bench --smoke)
set_tests_properties(bench.smoke PROPERTIES LABELS sweep TIMEOUT 300)

# `phong batch` against llvmpipe rendering the same views (issue 20, docs/batch.md): `make bench-batch`.
add_executable(phong_batch_bench batch_bench.cpp)
target_include_directories(phong_batch_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(phong_batch_bench PRIVATE phong_lib phong_gl_oracle nlohmann_json::nlohmann_json)
target_compile_definitions(phong_batch_bench PRIVATE PHONG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
