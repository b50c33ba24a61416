# phong as a library (issue 15, point 5), each test a CMake script (install_test.cmake):
#   install.find_package    the build tree installed into a fresh prefix; examples/render_mesh configured,
#                           built and run against the installed tree, linked shared and static, and also
#                           compiled with phong.pc's flags (pkg-config); their PNG against `phong render`'s
#   install.add_subdirectory  a parent project (subproject/) that builds phong from its sources and links
#                           phong::phong: only the library is built below the top level
find_program(PHONG_PKG_CONFIG NAMES pkg-config pkgconf)
foreach(mode find_package add_subdirectory)
  add_test(NAME install.${mode}
           COMMAND ${CMAKE_COMMAND}
                   -DMODE=${mode}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${mode}
                   -DPHONG_SOURCE=${PROJECT_SOURCE_DIR}
                   -DPHONG_BUILD=${PROJECT_BINARY_DIR}
                   -DPHONG_CLI=$<TARGET_FILE:phong>
                   -DCONFIG=$<CONFIG>
                   -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -DCXX=${CMAKE_CXX_COMPILER}
                   "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                   "-DSIMD_TARGETS=${PHONG_SIMD_TARGETS}"
                   -DPKG_CONFIG=${PHONG_PKG_CONFIG}
                   -DREADELF=${CMAKE_READELF}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install.${mode} PROPERTIES LABELS install TIMEOUT 900)
endforeach()
