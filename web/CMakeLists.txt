# The web page (issue 21; docs/web.md): the WebAssembly module of phong_web.cpp and browser_images.cpp linked
# with the library, and the page's files beside it, in PHONG_WEB_OUTPUT — a folder any static file server
# serves as it is (`make serve`). Configured only by the PHONG_WEB block of the top-level CMakeLists.txt.
set(PHONG_WEB_OUTPUT ${PROJECT_BINARY_DIR}/site CACHE PATH "Where the page is assembled (make web: build/web)")
# The mesh presets: a few small third-party meshes of the shared test data, where it is (it is not part of
# the repository: ../shared/data/README.md has their licences). Without it the page has no mesh presets.
set(PHONG_WEB_MESH_DIR ${PROJECT_SOURCE_DIR}/../shared/data/meshes CACHE PATH "The shared test meshes")
set(PHONG_WEB_MESHES 02_small/suzanne.obj 02_small/teapot.obj 02_small/spot/spot_triangulated.obj
                     02_small/Spider_binary.stl 01_tiny/cube_binary.ply)

add_executable(phong_web phong_web.cpp browser_images.cpp)
target_link_libraries(phong_web PRIVATE phong_static)
target_include_directories(phong_web PRIVATE ${PROJECT_SOURCE_DIR}/src)
# phong-core.{js,wasm} for the simd128 target, phong-core-scalar.{js,wasm} for scalar (the page picks one).
if(PHONG_SIMD_TARGETS STREQUAL "scalar")
  set(PHONG_WEB_MODULE phong-core-scalar)
elseif(PHONG_SIMD_TARGETS STREQUAL "simd128")
  set(PHONG_WEB_MODULE phong-core)
else()
  message(FATAL_ERROR "the web build compiles one SIMD target, simd128 or scalar (PHONG_SIMD_TARGETS=${PHONG_SIMD_TARGETS})")
endif()
set_target_properties(phong_web PROPERTIES OUTPUT_NAME ${PHONG_WEB_MODULE} RUNTIME_OUTPUT_DIRECTORY ${PHONG_WEB_OUTPUT})
# MODULARIZE: the page creates the module when it wants it (createPhongCore(), a Promise). Memory grows as
# a scene needs it; FS for the scene's mesh and image files (the page writes them in); the files the
# library writes (a PNG) are read back with FS too.
target_link_options(phong_web PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createPhongCore -sALLOW_MEMORY_GROWTH=1
                    -sINITIAL_MEMORY=33554432 -sENVIRONMENT=web,worker,node -sEXPORTED_RUNTIME_METHODS=FS
                    -sEXIT_RUNTIME=0)

set(PHONG_WEB_PAGE index.html style.css phong-api.js camera.js lights-drag.js page.js parse-worker.js)
list(TRANSFORM PHONG_WEB_PAGE PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE PHONG_WEB_PAGE_FILES)
file(GLOB PHONG_WEB_COURSE CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/course/*.json
     ${PROJECT_SOURCE_DIR}/scenes/course/README.md ${PROJECT_SOURCE_DIR}/scenes/course/textures/*)
set(PHONG_WEB_MESH_FILES "")
foreach(m IN LISTS PHONG_WEB_MESHES)
  if(EXISTS ${PHONG_WEB_MESH_DIR}/${m})
    list(APPEND PHONG_WEB_MESH_FILES ${PHONG_WEB_MESH_DIR}/${m})
  endif()
endforeach()
# The page's files and the presets, copied whenever one changes (the module is not linked again for that).
# `cmake --build ... --target phong_web_site` builds both.
set(PHONG_WEB_COPY_MESHES "")
if(PHONG_WEB_MESH_FILES)
  set(PHONG_WEB_COPY_MESHES COMMAND ${CMAKE_COMMAND} -E copy ${PHONG_WEB_MESH_FILES} ${PHONG_WEB_OUTPUT}/meshes/)
endif()
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/site.stamp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PHONG_WEB_OUTPUT}/scenes/course ${PHONG_WEB_OUTPUT}/meshes
  COMMAND ${CMAKE_COMMAND} -E copy ${PHONG_WEB_PAGE_FILES} ${PHONG_WEB_OUTPUT}/
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/scenes/demo.json ${PHONG_WEB_OUTPUT}/scenes/
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/scenes/course ${PHONG_WEB_OUTPUT}/scenes/course
  ${PHONG_WEB_COPY_MESHES}
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/site.stamp
  DEPENDS ${PHONG_WEB_PAGE_FILES} ${PHONG_WEB_COURSE} ${PROJECT_SOURCE_DIR}/scenes/demo.json ${PHONG_WEB_MESH_FILES}
  VERBATIM)
add_custom_target(phong_web_site ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/site.stamp phong_web)
