# Kernel-level and end-to-end tests.  Every test needs an OpenCL device and
# fails (does not skip) when there is none.
add_library(irid_test_harness STATIC harness.c)
target_link_libraries(irid_test_harness PUBLIC irid_core)

function(irid_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE irid_test_harness)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;IRID_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

irid_test(test_complex)
irid_test(test_runtime)

add_test(NAME cli_devices COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_devices.sh $<TARGET_FILE:irid>)
set_tests_properties(cli_devices PROPERTIES ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache")

find_program(IRID_CLANG NAMES clang clang-14 clang-15 clang-16 REQUIRED)
add_test(NAME kernels_portable_spir64
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_portable.sh ${IRID_CLANG} ${CMAKE_SOURCE_DIR}/kernels)
