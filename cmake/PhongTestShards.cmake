# A GoogleTest binary registered with ctest as a few shards (GoogleTest's GTEST_TOTAL_SHARDS and
# GTEST_SHARD_INDEX: test i of the binary runs in shard i mod N), not as one ctest entry per test.
#
# Why: one process per test pays the process's start-up every time — for the conformance binary that is
# Mesa's EGL context and llvmpipe's shader compilation, ~0.2 s, 775 times over (about 150 s of the two cores'
# time in a `make test`, against 36 s for the whole binary in one process). A failing shard prints the
# failing tests by name (--output-on-failure); to run one test alone, run the binary with --gtest_filter.
function(phong_add_gtest_shards target shards)
  cmake_parse_arguments(ARG "" "" "LABELS;ARGS" ${ARGN})
  math(EXPR last "${shards} - 1")
  foreach(i RANGE ${last})
    set(name ${target}.shard${i})
    add_test(NAME ${name} COMMAND ${target} --gtest_brief=1 ${ARG_ARGS})
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${i}"
      LABELS "${ARG_LABELS}"
      TIMEOUT 900)
  endforeach()
endfunction()
