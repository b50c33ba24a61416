# phong._core, the Python module's C++ side (issue 17), built against Debian's /usr/bin/python3 and
# pybind11 (python3-dev, pybind11-dev). It links the static library, compiled position-independent with
# its SIMD objects, so the module is one self-contained file; the package directory python/phong/ is
# completed in the build tree (the .py files beside the built _core), where the tests import it.
pybind11_add_module(phong_python MODULE NO_EXTRAS src/errors.cpp src/mesh.cpp src/texture.cpp src/scene_convert.cpp
                    src/renderer.cpp src/batch.cpp src/module.cpp)
set_target_properties(phong_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/python/phong)
target_link_libraries(phong_python PRIVATE phong_static)
target_compile_definitions(phong_python PRIVATE PHONG_VERSION="${PROJECT_VERSION}")

file(GLOB PHONG_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/phong/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/phong/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/phong/py.typed)
foreach(f IN LISTS PHONG_PYTHON_FILES)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${PROJECT_BINARY_DIR}/python/phong/${name} COPYONLY)
endforeach()

if(PHONG_BUILD_TESTS AND BUILD_TESTING)
  # The pytest suite is two ctest tests (seconds each); it runs the built CLI for the colour check. The test
  # that two renderers in two threads run in parallel needs both cores free, so it runs alone (RUN_SERIAL);
  # the rest runs beside the other suites.
  set(PHONG_PYTEST ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                   PHONG_CLI=$<TARGET_FILE:phong> PHONG_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data
                   ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  set(PHONG_PYTEST_PARALLEL ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_threads.py::test_two_renderers_in_two_threads_run_in_parallel)
  add_test(NAME python_tests COMMAND ${PHONG_PYTEST} ${CMAKE_CURRENT_SOURCE_DIR}/tests -k "not test_two_renderers_in_two_threads_run_in_parallel")
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 300)
  add_test(NAME python_tests.parallel_threads COMMAND ${PHONG_PYTEST} ${PHONG_PYTEST_PARALLEL})
  set_tests_properties(python_tests.parallel_threads PROPERTIES LABELS python TIMEOUT 300 RUN_SERIAL ON)
endif()
