# phong-view, the interactive viewer (docs/viewer.md): built only where SDL2, Dear ImGui (with its SDL2 and
# OpenGL 2 backends, as Debian's libimgui-dev ships them) and OpenGL are found. The library, the CLI and the
# tests never depend on them.
find_package(SDL2 CONFIG QUIET)
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
endif()
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET)
find_package(CLI11 QUIET)
if(NOT SDL2_FOUND OR NOT IMGUI_FOUND OR NOT OPENGL_FOUND OR NOT CLI11_FOUND)
  message(STATUS "phong-view: not built (needs SDL2, Dear ImGui, OpenGL and CLI11: Debian's libsdl2-dev libimgui-dev "
                 "libgl-dev libcli11-dev, and pkg-config)")
  return()
endif()
if(NOT EXISTS "${IMGUI_INCLUDEDIR}/backends/imgui_impl_sdl.h" OR NOT EXISTS "${IMGUI_INCLUDEDIR}/backends/imgui_impl_opengl2.h")
  message(STATUS "phong-view: not built (this Dear ImGui has no SDL2 / OpenGL 2 backends)")
  return()
endif()

file(GLOB PHONG_VIEW_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(phong-view ${PHONG_VIEW_SOURCES})
target_link_libraries(phong-view PRIVATE phong_lib CLI11::CLI11 PkgConfig::IMGUI SDL2::SDL2 OpenGL::GL)
message(STATUS "phong-view: built (SDL2 ${SDL2_VERSION}, Dear ImGui ${IMGUI_VERSION})")
