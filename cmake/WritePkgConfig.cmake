# Writes phong.pc from cmake/phong.pc.in at install time (CMakeLists.txt, install(CODE)), for the prefix being
# installed to. In: PHONG_PC_TEMPLATE, PHONG_PC_OUTPUT, PHONG_PC_LIBDIR and PHONG_PC_INCLUDEDIR (relative to
# the prefix, or absolute), PHONG_PC_VERSION; CMAKE_INSTALL_PREFIX (the install's).
foreach(dir LIBDIR INCLUDEDIR)
  if(NOT IS_ABSOLUTE "${PHONG_PC_${dir}}")
    set(PHONG_PC_${dir} "\${prefix}/${PHONG_PC_${dir}}")
  endif()
endforeach()
set(PHONG_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
configure_file("${PHONG_PC_TEMPLATE}" "${PHONG_PC_OUTPUT}" @ONLY)
