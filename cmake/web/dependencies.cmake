# The web build's answer to CMakeLists.txt's find_package calls (a dependency provider, CMake >= 3.24; set by
# cmake/toolchains/emscripten.cmake), so that the native dependency lines need no web variant:
#   glm, nlohmann_json   header-only: the native headers (Debian's libglm-dev, nlohmann-json3-dev), through a
#                        folder holding only them — /usr/include itself would put glibc's headers before
#                        Emscripten's
#   Threads              nothing: the web build is single-threaded (src/core/thread_pool.cpp)
#   assimp, JPEG, PNG,   empty targets: the sources that use them are not compiled (the PHONG_WEB block of
#   OpenSSL              CMakeLists.txt)
# Any other package is looked for as usual (in Emscripten's sysroot).
set(PHONG_WEB_HEADERS ${CMAKE_BINARY_DIR}/web-headers)
file(MAKE_DIRECTORY ${PHONG_WEB_HEADERS})
foreach(dir glm nlohmann)
  if(NOT EXISTS /usr/include/${dir})
    message(FATAL_ERROR "/usr/include/${dir} not found (Debian: libglm-dev nlohmann-json3-dev)")
  endif()
  file(CREATE_LINK /usr/include/${dir} ${PHONG_WEB_HEADERS}/${dir} SYMBOLIC)
endforeach()

macro(phong_web_provide_package method name)
  if("${name}" MATCHES "^(glm|nlohmann_json|Threads|assimp|JPEG|PNG|OpenSSL)$")
    set(phong_web_target_glm glm::glm)
    set(phong_web_target_nlohmann_json nlohmann_json::nlohmann_json)
    set(phong_web_target_Threads Threads::Threads)
    set(phong_web_target_assimp assimp::assimp)
    set(phong_web_target_JPEG JPEG::JPEG)
    set(phong_web_target_PNG PNG::PNG)
    set(phong_web_target_OpenSSL OpenSSL::Crypto)
    set(phong_web_target ${phong_web_target_${name}})
    if(NOT TARGET ${phong_web_target})
      add_library(${phong_web_target} INTERFACE IMPORTED GLOBAL)
      if("${name}" MATCHES "^(glm|nlohmann_json)$")
        set_target_properties(${phong_web_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${PHONG_WEB_HEADERS})
      endif()
    endif()
    set(${name}_FOUND TRUE)
  endif()
endmacro()
cmake_language(SET_DEPENDENCY_PROVIDER phong_web_provide_package SUPPORTED_METHODS FIND_PACKAGE)
