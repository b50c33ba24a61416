# The GL reference renderer (gl_reference.h): Mesa through EGL surfaceless. Used by tests/conformance and
# bench/. Without EGL and OpenGL development files it still builds, as a stub whose create() says why, so
# the conformance suite skips instead of failing to configure.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL COMPONENTS OpenGL EGL)

add_library(phong_gl_oracle STATIC gl_reference.cpp)
target_include_directories(phong_gl_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phong_gl_oracle PUBLIC phong_lib)
if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND)
  target_link_libraries(phong_gl_oracle PRIVATE OpenGL::OpenGL OpenGL::EGL)
  target_compile_definitions(phong_gl_oracle PRIVATE PHONG_HAVE_EGL)
else()
  message(WARNING "EGL/OpenGL not found: the GL reference is a stub and the conformance tests will skip "
                  "(Debian: libegl-dev libopengl-dev libgl-dev libgl1-mesa-dri)")
endif()
