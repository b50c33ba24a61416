# A GoogleTest binary registered with ctest as a few shards (GoogleTest's GTEST_TOTAL_SHARDS and
# GTEST_SHARD_INDEX: test i of the binary runs in shard i mod N), not as one ctest entry per test.
#
# Why: one process per test pays the process's start-up every time — for the conformance binary that is
# Mesa's EGL context and llvmpipe's shader compilation, ~0.2 s, 775 times over (about 150 s of the two cores'
# time in a `make test`, against 36 s for the whole binary in one process). A failing shard prints the
# failing tests by name (--output-on-failure); to run one test alone, run the binary with --gtest_filter.
#
# SWEEPS (a GoogleTest filter, patterns joined by ':'): the tests that repeat what others check over a wider
# matrix (every SIMD target, every thread count, the largest meshes). They run as their own shards,
# <target>.sweep<i>, labelled `sweep`: `make test` runs them, `make check` (the quick loop) does not.
function(phong_add_gtest_shards target shards)
  cmake_parse_arguments(ARG "" "SWEEPS;SWEEP_SHARDS" "LABELS;ARGS" ${ARGN})
  set(filter "")
  if(ARG_SWEEPS)
    set(filter "--gtest_filter=-${ARG_SWEEPS}")
    if(NOT ARG_SWEEP_SHARDS)
      set(ARG_SWEEP_SHARDS 1)
    endif()
    phong_add_gtest_shard_set(${target} sweep ${ARG_SWEEP_SHARDS} "${ARG_LABELS};sweep"
                              --gtest_filter=${ARG_SWEEPS} ${ARG_ARGS})
  endif()
  phong_add_gtest_shard_set(${target} shard ${shards} "${ARG_LABELS}" ${filter} ${ARG_ARGS})
endfunction()

function(phong_add_gtest_shard_set target kind shards labels)
  math(EXPR last "${shards} - 1")
  foreach(i RANGE ${last})
    set(name ${target}.${kind}${i})
    add_test(NAME ${name} COMMAND ${target} --gtest_brief=1 ${ARGN})
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${i}"
      LABELS "${labels}"
      TIMEOUT 900)
  endforeach()
endfunction()
