# The viewer's scripted session under Xvfb (viewer_test.cpp): the frame it shows against `phong render`, the
# panel, the saved scene, the term and split views, the gizmos, script errors. Added only when phong-view is
# built (tests/CMakeLists.txt); skipped (exit code 77) where no X server can be started.
add_executable(phong_viewer_test viewer_test.cpp)
target_link_libraries(phong_viewer_test PRIVATE phong_lib nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(phong_viewer_test PRIVATE
  PHONG_VIEW="$<TARGET_FILE:phong-view>"
  PHONG_CLI="$<TARGET_FILE:phong>"
  PHONG_VIEWER_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/session")
add_dependencies(phong_viewer_test phong-view phong)

add_test(NAME viewer.session COMMAND phong_viewer_test)
set_tests_properties(viewer.session PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
