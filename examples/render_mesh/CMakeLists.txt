# render_mesh: phong used as an installed library.
#   cmake -S examples/render_mesh -B build-example -DCMAKE_PREFIX_PATH=<where phong is installed>
# phong::phong is libphong.so; -Dphong_USE_STATIC_LIBS=ON links libphong.a instead.
cmake_minimum_required(VERSION 3.20)
project(render_mesh LANGUAGES CXX)

find_package(phong 0.2 CONFIG REQUIRED)

add_executable(render_mesh main.cpp)
target_link_libraries(render_mesh PRIVATE phong::phong)  # brings C++20, the headers and glm
