# Portability (issue 15, section 4): the same binary on emulated processors.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND NOT PHONG_NATIVE)
  add_test(NAME portability.qemu_x86_64
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/qemu_targets.sh $<TARGET_FILE:phong>
                   ${PROJECT_SOURCE_DIR}/scenes/course/attenuation.json ${CMAKE_CURRENT_BINARY_DIR}/qemu)
  set_tests_properties(portability.qemu_x86_64 PROPERTIES LABELS "portability;sweep" TIMEOUT 300)
endif()
