# The fast path's kernels against their references, once per SIMD target: each test binary is compiled
# whole with the target's flags (cmake/PhongSimd.cmake) and runs only where the processor has the target
# (phong --simd T --version says; elsewhere the test reports itself skipped, exit 77, with the reason).
file(GLOB PHONG_KERNEL_TESTS CONFIGURE_DEPENDS *.cpp)
set(run "")  # a cross build runs the test binaries under its emulator
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " run)
endif()
foreach(t IN LISTS PHONG_SIMD_TARGETS)
  set(exe phong_kernel_tests_${t})
  add_executable(${exe} ${PHONG_KERNEL_TESTS})
  target_compile_options(${exe} PRIVATE ${PHONG_SIMD_FLAGS_${t}})
  target_compile_definitions(${exe} PRIVATE PHONG_SIMD_NAMESPACE=${t})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${exe} PRIVATE phong_lib GTest::gtest_main)
  add_test(NAME kernels.${t}
           COMMAND sh -c "if ! \"$1\" --simd ${t} --version >/dev/null 2>&1; then echo \"this processor has no ${t}: its kernels are not run here\"; exit 77; fi; exec ${run} \"$2\" --gtest_brief=1"
                   sh ${PHONG_TEST_CLI} $<TARGET_FILE:${exe}>)
  set_tests_properties(kernels.${t} PROPERTIES SKIP_RETURN_CODE 77 LABELS kernels)
endforeach()
