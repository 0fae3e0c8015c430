# Kernel-level and end-to-end tests.  Every test needs an OpenCL device and
# fails (does not skip) when there is none.
find_program(IRID_CLANG NAMES clang clang-14 clang-15 clang-16 REQUIRED)
add_library(irid_test_harness STATIC harness.c)
target_link_libraries(irid_test_harness PUBLIC irid_testref irid::irid)

function(irid_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE irid_test_harness)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;IRID_SOURCE_DIR=${CMAKE_SOURCE_DIR};IRID_CLANG=${IRID_CLANG}")
endfunction()

# Every tests/test_*.c is one ctest of the same name.
file(GLOB IRID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${IRID_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  irid_test(${name})
endforeach()

# Shell-level tests: every tests/cli_*.sh, given the irid binary, the source
# directory and the irid-bench binary (tests/cli_distance.sh checks its line
# format; the suite needs IRID_BUILD_BENCH, the default).
if(NOT TARGET irid_bench)
  message(FATAL_ERROR "the tests need irid-bench: configure with -DIRID_BUILD_BENCH=ON or -DIRID_BUILD_TESTS=OFF")
endif()
file(GLOB IRID_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(script ${IRID_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND sh ${script} $<TARGET_FILE:irid_cli> ${CMAKE_SOURCE_DIR} $<TARGET_FILE:irid_bench>)
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache")
endforeach()


add_test(NAME kernels_portable_spir64
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_portable.sh ${IRID_CLANG} ${CMAKE_SOURCE_DIR}/kernels)

# The layer split and the installed copy: cmake --install into a temporary
# prefix, render from another directory, build a find_package(irid) consumer.
add_test(NAME build_layout
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build_layout.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(build_layout PROPERTIES
  ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache")
