# irid-bench: every benchmark family (bench/README.md).  The only target built
# with -march=native and OpenMP: the native peers of the film kernel and the
# point-to-patch distance compile the shared kernel headers for this CPU.
find_package(OpenMP COMPONENTS C)
# the clocks, load and point sets of the families (also bench/opcount's)
add_library(irid_bench_common STATIC bench_common.c)
target_include_directories(irid_bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irid_bench_common PUBLIC irid::irid)

# the native peers: the shared kernel headers compiled for this CPU with OpenMP
add_library(irid_bench_native STATIC film_native.c bezier_native.c)
target_link_libraries(irid_bench_native PUBLIC irid::irid)

add_executable(irid_bench
  main.c bench_film.c bench_distance.c bench_distance_native.c
  bench_render.c bench_march.c bench_converge.c bench_stability.c bench_stability_film.c bench_stability_bezier.c bench_compare.c)
set_target_properties(irid_bench PROPERTIES OUTPUT_NAME irid-bench RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(irid_bench PRIVATE irid_bench_common irid_bench_native irid::irid irid_testref)
set_source_files_properties(film_native.c PROPERTIES
  COMPILE_OPTIONS "-O3;-march=native;-mprefer-vector-width=512;-fno-math-errno")
set_source_files_properties(bezier_native.c PROPERTIES
  COMPILE_OPTIONS "-O3;-march=native;-fno-math-errno")
if(OpenMP_C_FOUND)
  target_link_libraries(irid_bench_native PUBLIC OpenMP::OpenMP_C)
endif()

# bench/opcount: operation counts of the shared headers with a counting C++
# scalar (`cmake --build build --target irid_opcount`; not part of ctest).
# Only where a C++ compiler exists (the top-level CMakeLists enables C++
# then); the C build never needs one.
if(CMAKE_CXX_COMPILER)
  add_executable(irid_opcount EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/bench/opcount/opcount.cpp)
  set_target_properties(irid_opcount PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
                                                RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_compile_options(irid_opcount PRIVATE -ffp-contract=off)
  target_compile_definitions(irid_opcount PRIVATE
    IRID_OPCOUNT_TEAPOT="${PROJECT_SOURCE_DIR}/tests/data/patches/teapot.bpt")
  target_link_libraries(irid_opcount PRIVATE irid_bench_common irid_bench_native irid::irid)
endif()
