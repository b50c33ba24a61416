# phong as a library, tested as its users see it (tests/install/CMakeLists.txt). Run with cmake -P:
#   MODE=find_package      install PHONG_BUILD into WORK/prefix; build examples/render_mesh against the
#                          installed tree (shared, static, and with pkg-config's flags)
#   MODE=add_subdirectory  build tests/install/subproject: phong from its sources inside another project
# Each program renders a small OBJ written here and must write the very bytes `phong render` writes for it.
cmake_minimum_required(VERSION 3.21)

set(WIDTH 160)
set(HEIGHT 120)

# Runs a command; any failure fails the test, with the command and its output.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}\n${err}")
  endif()
endfunction()

# The PNG at `png` exists, is WIDTH x HEIGHT (its IHDR chunk) and has the bytes of the reference.
function(check_png png)
  if(NOT EXISTS ${png})
    message(FATAL_ERROR "${png} was not written")
  endif()
  file(READ ${png} ihdr OFFSET 16 LIMIT 8 HEX)
  string(SUBSTRING "${ihdr}" 0 8 w)
  string(SUBSTRING "${ihdr}" 8 8 h)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  if(NOT w EQUAL WIDTH OR NOT h EQUAL HEIGHT)
    message(FATAL_ERROR "${png} is ${w} x ${h}, not ${WIDTH} x ${HEIGHT}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${png} ${WORK}/reference.png RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${png} differs from ${WORK}/reference.png, which `phong render` wrote")
  endif()
  message(STATUS "${png}: ${w} x ${h}, the bytes of phong render's")
endfunction()

# Whether `exe` needs libphong.so at run time (its DT_NEEDED entries).
function(check_needs_shared exe expected)
  execute_process(COMMAND ${READELF} -d ${exe} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "readelf -d ${exe} failed")
  endif()
  if(dynamic MATCHES "\\[libphong\\.so")
    set(needs TRUE)
  else()
    set(needs FALSE)
  endif()
  if(NOT needs STREQUAL expected)
    message(FATAL_ERROR "${exe}: needs libphong.so is ${needs}, expected ${expected}:\n${dynamic}")
  endif()
endfunction()

# The render_mesh a build directory made (single- or multi-configuration generator).
function(executable out dir)
  set(${out} ${dir}/render_mesh PARENT_SCOPE)
  if(EXISTS ${dir}/${CONFIG}/render_mesh)
    set(${out} ${dir}/${CONFIG}/render_mesh PARENT_SCOPE)
  endif()
endfunction()

set(configure_args -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=${CONFIG}
                   -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()

# find_package starts from nothing each time; add_subdirectory keeps its build directory, so that a run after
# an unchanged library builds nothing.
if(MODE STREQUAL "find_package")
  file(REMOVE_RECURSE ${WORK})
endif()
file(MAKE_DIRECTORY ${WORK})
# A lopsided octahedron: smooth normals are generated for it (a mesh without normals), three lights.
set(mesh ${WORK}/octahedron.obj)
file(WRITE ${mesh} "v 1.4 0.1 0.2\nv -1.0 0.3 -0.1\nv 0.2 1.2 0.3\nv -0.1 -1.1 0.1\nv 0.1 0.2 1.3\nv 0.0 -0.2 -0.9\n"
                   "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n")
file(REMOVE ${WORK}/reference.png)
# The add_subdirectory build compiles the fast path for one target only, the last (scalar): what it proves is
# the build's integration, not the dispatch, and a fresh clone compiles it from nothing (ccache cannot reuse
# the main build's objects: the paths relative to the build directory differ). The scalar target is forced on
# both sides, as every target writes the same bytes anyway (SimdTargets.*).
if(MODE STREQUAL "add_subdirectory")
  set(ENV{PHONG_SIMD} scalar)
endif()
run(${PHONG_CLI} render ${mesh} -o ${WORK}/reference.png --width ${WIDTH} --height ${HEIGHT})

if(MODE STREQUAL "find_package")
  # ---- the installed tree --------------------------------------------------------------------------------
  set(prefix ${WORK}/prefix)
  file(REMOVE_RECURSE ${prefix})
  run(${CMAKE_COMMAND} --install ${PHONG_BUILD} --prefix ${prefix} --config ${CONFIG})
  foreach(f include/phong/render.h include/phong/mesh_io.h ${LIBDIR}/libphong.a ${LIBDIR}/libphong.so
            ${LIBDIR}/libphong.so.0.2 ${LIBDIR}/cmake/phong/phongConfig.cmake
            ${LIBDIR}/cmake/phong/phongConfigVersion.cmake ${LIBDIR}/pkgconfig/phong.pc bin/phong)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "not installed: ${f}")
    endif()
  endforeach()
  file(GLOB private_headers ${prefix}/include/phong/*/* ${prefix}/include/*.h)
  if(private_headers)
    message(FATAL_ERROR "installed beside the public headers: ${private_headers}")
  endif()
  # The public headers expose the API only, not the light loop's compile-time machinery (src/lighting).
  file(GLOB public_headers ${prefix}/include/phong/*.h)
  foreach(h IN LISTS public_headers)
    file(STRINGS ${h} machinery REGEX "KnownFacts|RuntimeFacts|PHONG_LIGHTING_INLINE|#include +\"lighting/")
    if(machinery)
      message(FATAL_ERROR "${h} exposes the light loop's machinery: ${machinery}")
    endif()
  endforeach()

  # The version file: 0.x accepts requests for its own minor version only.
  foreach(request 0.2:TRUE 0.2.0:TRUE 0.1:FALSE 0.3:FALSE 1.0:FALSE)
    string(REPLACE ":" ";" request ${request})
    list(GET request 0 PACKAGE_FIND_VERSION)
    list(GET request 1 expected)
    string(REPLACE "." ";" parts ${PACKAGE_FIND_VERSION})
    list(GET parts 0 PACKAGE_FIND_VERSION_MAJOR)
    list(GET parts 1 PACKAGE_FIND_VERSION_MINOR)
    set(CMAKE_SIZEOF_VOID_P 8)
    unset(PACKAGE_VERSION_COMPATIBLE)
    include(${prefix}/${LIBDIR}/cmake/phong/phongConfigVersion.cmake)
    if(PACKAGE_VERSION_COMPATIBLE)
      set(compatible TRUE)
    else()
      set(compatible FALSE)
    endif()
    if(NOT compatible STREQUAL expected)
      message(FATAL_ERROR "phong ${PACKAGE_VERSION} for a request of ${PACKAGE_FIND_VERSION}: compatible "
                          "${compatible}, expected ${expected}")
    endif()
  endforeach()

  # ---- find_package(phong 0.2): phong::phong shared, then static -----------------------------------------
  foreach(link shared static)
    set(dir ${WORK}/example-${link})
    if(link STREQUAL "static")
      set(static ON)
    else()
      set(static OFF)
    endif()
    run(${CMAKE_COMMAND} -S ${PHONG_SOURCE}/examples/render_mesh -B ${dir} ${configure_args}
        -DCMAKE_PREFIX_PATH=${prefix} -Dphong_USE_STATIC_LIBS=${static})
    file(STRINGS ${dir}/CMakeCache.txt phong_dir REGEX "^phong_DIR:")
    if(NOT phong_dir STREQUAL "phong_DIR:PATH=${prefix}/${LIBDIR}/cmake/phong")
      message(FATAL_ERROR "the example found another phong: ${phong_dir}")
    endif()
    run(${CMAKE_COMMAND} --build ${dir} --config ${CONFIG})
    executable(exe ${dir})
    if(link STREQUAL "shared")
      check_needs_shared(${exe} TRUE)
    else()
      check_needs_shared(${exe} FALSE)
    endif()
    run(${exe} ${mesh} ${dir}/out.png ${WIDTH} ${HEIGHT})
    check_png(${dir}/out.png)
  endforeach()

  # ---- pkg-config: the same main with phong.pc's flags, shared and static --------------------------------
  if(NOT PKG_CONFIG)
    message(STATUS "pkg-config not found: phong.pc not tried")
    return()
  endif()
  set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
  foreach(query modversion cflags libs static_libs)
    if(query STREQUAL "static_libs")
      set(args --static --libs)
    else()
      set(args --${query})
    endif()
    execute_process(COMMAND ${PKG_CONFIG} ${args} phong OUTPUT_VARIABLE ${query} RESULT_VARIABLE rc
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "pkg-config ${args} phong failed")
    endif()
    separate_arguments(${query} UNIX_COMMAND "${${query}}")
  endforeach()
  if(NOT modversion STREQUAL "0.2.0")
    message(FATAL_ERROR "pkg-config --modversion phong: ${modversion}")
  endif()
  set(dir ${WORK}/example-pkg-config)
  file(MAKE_DIRECTORY ${dir})
  # Every installed header, with phong.pc's flags alone: none includes a header that is not installed.
  set(all_headers "")
  foreach(h IN LISTS public_headers)
    get_filename_component(name ${h} NAME)
    string(APPEND all_headers "#include \"phong/${name}\"\n")
  endforeach()
  file(WRITE ${dir}/all_headers.cpp "${all_headers}")
  run(${CXX} -std=c++20 -fsyntax-only ${cflags} ${dir}/all_headers.cpp)
  run(${LAUNCHER} ${CXX} -std=c++20 -O2 ${cflags} -c ${PHONG_SOURCE}/examples/render_mesh/main.cpp -o ${dir}/main.o)
  run(${CXX} ${dir}/main.o -o ${dir}/render_mesh_shared ${libs} -Wl,-rpath,${prefix}/${LIBDIR})
  # --static --libs with libphong.a asked for by name, as a static link does.
  list(TRANSFORM static_libs REPLACE "^-lphong$" "-l:libphong.a")
  run(${CXX} ${dir}/main.o -o ${dir}/render_mesh_static ${static_libs})
  check_needs_shared(${dir}/render_mesh_shared TRUE)
  check_needs_shared(${dir}/render_mesh_static FALSE)
  foreach(link shared static)
    run(${dir}/render_mesh_${link} ${mesh} ${dir}/out-${link}.png ${WIDTH} ${HEIGHT})
    check_png(${dir}/out-${link}.png)
  endforeach()

elseif(MODE STREQUAL "add_subdirectory")
  # ---- phong inside another project ----------------------------------------------------------------------
  list(LENGTH SIMD_TARGETS count)
  if(count GREATER 1)
    math(EXPR last "${count} - 1")
    list(SUBLIST SIMD_TARGETS ${last} 1 SIMD_TARGETS)
  endif()
  set(dir ${WORK}/build)
  # A list cannot pass through execute_process as one -D argument: an initial cache script carries it.
  file(WRITE ${WORK}/initial-cache.cmake "set(PHONG_SIMD_TARGETS \"${SIMD_TARGETS}\" CACHE STRING \"\")\n")
  run(${CMAKE_COMMAND} -C ${WORK}/initial-cache.cmake -S ${PHONG_SOURCE}/tests/install/subproject -B ${dir}
      ${configure_args} -DPHONG_SOURCE=${PHONG_SOURCE})
  run(${CMAKE_COMMAND} --build ${dir} --config ${CONFIG} --parallel 2)
  executable(exe ${dir})
  check_needs_shared(${exe} TRUE)
  run(${exe} ${mesh} ${dir}/out.png ${WIDTH} ${HEIGHT})
  check_png(${dir}/out.png)

else()
  message(FATAL_ERROR "MODE must be find_package or add_subdirectory, not '${MODE}'")
endif()
