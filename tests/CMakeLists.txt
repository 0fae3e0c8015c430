# Kernel-level and end-to-end tests.  Every test needs an OpenCL device and
# fails (does not skip) when there is none.
find_program(IRID_CLANG NAMES clang clang-14 clang-15 clang-16 REQUIRED)
add_library(irid_test_harness STATIC harness.c render_helpers.c)
target_link_libraries(irid_test_harness PUBLIC irid_testref irid::irid)

function(irid_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE irid_test_harness)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;IRID_SOURCE_DIR=${CMAKE_SOURCE_DIR};IRID_CLANG=${IRID_CLANG}")
endfunction()

# Each tests/NAME.c below is one ctest of the same name (tests/build_layout.sh
# checks that every tests/test_*.c and tests/cli_*.sh is listed here).
set(IRID_TESTS
  test_bezier_distance test_bezier_intersect test_bezier_loaders test_bezier_nets
  test_bezier_seeded test_colour test_complex test_film_chart test_film_golden test_film_physics
  test_hardening test_images test_march_robust test_modulation test_noise test_patch_split
  test_march_lipschitz test_march_ball test_render_adaptive test_render_branches test_render_buffers test_render_camera
  test_render_envmap test_render_film_table test_render_march test_render_plate test_render_wavelengths
  test_render_scenes test_render_spectral test_runtime test_scale test_scene test_scene_beetle
  test_render_sky test_render_mis test_rng_lds test_scene_plates test_scene_seashell test_scene_set test_shape_warning
  test_piece_obb)
foreach(name ${IRID_TESTS})
  irid_test(${name})
endforeach()

# Shell-level tests: every tests/cli_*.sh, given the irid binary, the source
# directory and the irid-bench binary (tests/cli_distance.sh checks its line
# format; the suite needs IRID_BUILD_BENCH, the default).
if(NOT TARGET irid_bench)
  message(FATAL_ERROR "the tests need irid-bench: configure with -DIRID_BUILD_BENCH=ON or -DIRID_BUILD_TESTS=OFF")
endif()
set(IRID_CLI_TESTS
  cli_devices cli_distance cli_film cli_hardening cli_partial cli_scale cli_scene_generators
  cli_set cli_gallery_tools)
foreach(name ${IRID_CLI_TESTS})
  add_test(NAME ${name} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh $<TARGET_FILE:irid_cli> ${CMAKE_SOURCE_DIR} $<TARGET_FILE:irid_bench>)
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache")
endforeach()


add_test(NAME kernels_portable_spir64
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_portable.sh ${IRID_CLANG} ${CMAKE_SOURCE_DIR}/kernels)
# ... and for NVIDIA GPUs (the OpenCL triple of clang's NVPTX back end), where
# this clang has that target
execute_process(COMMAND ${IRID_CLANG} -print-targets OUTPUT_VARIABLE IRID_CLANG_TARGETS ERROR_QUIET)
if(IRID_CLANG_TARGETS MATCHES "nvptx64")
  add_test(NAME kernels_portable_nvptx64
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/kernels_portable.sh ${IRID_CLANG} ${CMAKE_SOURCE_DIR}/kernels
                   nvptx64-nvidia-nvcl)
else()
  message(STATUS "clang has no nvptx64 target: kernels_portable_nvptx64 is not run")
endif()

# The layer split and the installed copy: cmake --install into a temporary
# prefix, render from another directory, build a find_package(irid) consumer.
add_test(NAME build_layout
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build_layout.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(build_layout PROPERTIES
  ENVIRONMENT "IRID_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache")
