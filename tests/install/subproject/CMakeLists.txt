# A project that builds phong from its sources (tests/install/install_test.cmake, MODE add_subdirectory) and
# links examples/render_mesh to phong::phong.
cmake_minimum_required(VERSION 3.21)
project(phong_parent LANGUAGES CXX)

add_subdirectory(${PHONG_SOURCE} phong)

# Below the top level phong builds its library only.
foreach(t phong phong-view phong_tests phong_conformance phong_bench)
  if(TARGET ${t})
    message(FATAL_ERROR "add_subdirectory(phong) defined the target ${t}: only the library is built by default")
  endif()
endforeach()
foreach(t phong::phong phong::phong_static phong::phong_shared)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "add_subdirectory(phong) defined no ${t}")
  endif()
endforeach()

add_executable(render_mesh ${PHONG_SOURCE}/examples/render_mesh/main.cpp)
target_link_libraries(render_mesh PRIVATE phong::phong)
