find_package(GTest REQUIRED)

file(GLOB PHONG_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
if(PHONG_SANITIZE STREQUAL "thread")
  # The TSan build (Makefile, test-tsan) runs the tests that draw frames or run batches on several threads
  # (its TSAN_TESTS filter): it compiles only their files.
  list(FILTER PHONG_UNIT_TESTS INCLUDE REGEX
       "/test_(thread_pool|tiled|render_reference|pipeline|shading|scanline|geometry_outputs|batch)\\.cpp$")
endif()
# The importer helper the loader's tests start instead of forking (setAssimpHelper).
add_executable(phong_assimp_helper helpers/assimp_helper.cpp)
target_link_libraries(phong_assimp_helper PRIVATE phong_lib)
# The programs the tests start: the built ones, or in a cross build (cmake/toolchains/) scripts that run them
# under the emulator (a process the emulated tests spawn is the host's to run).
set(PHONG_TEST_CLI "$<TARGET_FILE:phong>")
set(PHONG_TEST_ASSIMP_HELPER "$<TARGET_FILE:phong_assimp_helper>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  foreach(program phong phong_assimp_helper)
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${program}-emulated
         CONTENT "#!/bin/sh\nexec ${emulator} '$<TARGET_FILE:${program}>' \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  endforeach()
  set(PHONG_TEST_CLI ${CMAKE_CURRENT_BINARY_DIR}/phong-emulated)
  set(PHONG_TEST_ASSIMP_HELPER ${CMAKE_CURRENT_BINARY_DIR}/phong_assimp_helper-emulated)
endif()
add_executable(phong_tests ${PHONG_UNIT_TESTS})
target_include_directories(phong_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
# libjpeg: the image decoding tests encode their own JPEGs; libpng: batch tests read 16-bit PNGs; zlib: PNG
# chunk CRCs of edited files.
find_package(ZLIB REQUIRED)
target_link_libraries(phong_tests PRIVATE phong_lib nlohmann_json::nlohmann_json JPEG::JPEG PNG::PNG ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(phong_tests PRIVATE
  PHONG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PHONG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  PHONG_ASSIMP_MODELS="/usr/share/assimp/models"
  PHONG_CLI="${PHONG_TEST_CLI}"
  PHONG_ASSIMP_HELPER="${PHONG_TEST_ASSIMP_HELPER}")
add_dependencies(phong_tests phong phong_assimp_helper)

include(${PROJECT_SOURCE_DIR}/cmake/PhongTestShards.cmake)
# Sweeps (make test, not make check): every bad-input case through the command line, explain for every model,
# the course scenes' script.
phong_add_gtest_shards(phong_tests 6 LABELS unit SWEEPS "BadInput.*:Explain.ReportsTheRenderedBytesForEveryModel:CourseScenes.*")

# The SIMD kernels, once per target (kernels/CMakeLists.txt).
add_subdirectory(kernels)
add_subdirectory(portability)  # the same binary under qemu-x86_64 as an AVX2, an SSE4 and a baseline processor

# Issue 15: phong installed and used as a library (find_package, pkg-config), and inside another project.
add_subdirectory(install)

# The GL reference (Mesa through EGL) and the conformance suite against it (issue 3).
add_subdirectory(oracle)
add_subdirectory(conformance)
if(TARGET phong-view)  # issue 6: the viewer's scripted session under Xvfb
  add_subdirectory(viewer)
endif()

# Issue 7: the mesh-reader benchmark (tests/fuzz/loader_bench.cpp; not a test), the fuzz targets, the
# bad-input catalogue.
find_package(assimp REQUIRED)
add_executable(phong_loader_bench fuzz/loader_bench.cpp)
target_link_libraries(phong_loader_bench PRIVATE phong_lib assimp::assimp)

# Issue 20: `phong batch` under a real Slurm job array (batch/slurm_cluster_test.sh): a one-node cluster on this
# machine, started and stopped by the test, runs deploy/slurm/render-array.sbatch as 4 tasks; the union of their
# outputs must equal one unsharded run, byte for byte. Needs root and Debian's munge, slurmctld, slurmd and
# slurm-client (make deps); fails, never skips, when the cluster cannot start. About 10 s.
add_test(NAME batch.slurm_cluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch/slurm_cluster_test.sh ${PHONG_TEST_CLI}
                 ${CMAKE_CURRENT_BINARY_DIR}/batch/slurm_cluster)
set_tests_properties(batch.slurm_cluster PROPERTIES LABELS "batch;cluster" TIMEOUT 300 PROCESSORS 2)
# Issue 20's "nothing lost": a shard killed with SIGKILL five times mid-run, then resumed, equals one
# uninterrupted run, with no temporary file left and every manifest line whole. About 5 s.
add_test(NAME batch.kill_and_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch/kill_resume_test.sh ${PHONG_TEST_CLI}
                 ${CMAKE_CURRENT_BINARY_DIR}/batch/kill_resume)
set_tests_properties(batch.kill_and_resume PROPERTIES LABELS batch TIMEOUT 300 PROCESSORS 2)

# Issue 21: the web page in headless Chromium, against the command line (tests/web/).
add_subdirectory(web)
