cmake_minimum_required(VERSION 3.20)
project(irid VERSION 0.1.0 DESCRIPTION "Spectral renderer of iridescent natural surfaces" LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(IRID_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(IRID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# snprintf truncation is deliberate wherever it is used (bounded messages and paths).
add_compile_options(-Wall -Wextra -Wno-format-truncation)
if(IRID_WERROR)
  add_compile_options(-Werror)
endif()
if(IRID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(CL_TARGET_OPENCL_VERSION=120 IRID_VERSION="${PROJECT_VERSION}")

find_package(OpenCL REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)

set(IRID_GEN ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${IRID_GEN})

# --- kernels embedded in the binary -------------------------------------------
# irid_embed flattens every kernels/*.cl entry point (resolving #include between
# kernel headers, with #line markers) into C arrays.
file(GLOB IRID_KERNEL_ENTRIES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl)
file(GLOB IRID_KERNEL_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.h)
add_executable(irid_embed host/embed_kernels.c host/kernel_source.c host/strbuf.c
                          host/fileutil.c host/irid_error.c)
target_compile_definitions(irid_embed PRIVATE IRID_EMBED_TOOL)
target_include_directories(irid_embed PRIVATE host)
add_custom_command(
  OUTPUT ${IRID_GEN}/kernels_embedded.c
  COMMAND irid_embed ${CMAKE_SOURCE_DIR}/kernels ${IRID_GEN}/kernels_embedded.c ${IRID_KERNEL_ENTRIES}
  DEPENDS irid_embed ${IRID_KERNEL_ENTRIES} ${IRID_KERNEL_HEADERS}
  COMMENT "Embedding OpenCL kernels"
  VERBATIM)

# --- the host library and the CLI -----------------------------------------------
# Every host/*.c is part of the core library, except the CLI entry point and
# the build-time embed tool; every host/cmd_*.c is a subcommand of the CLI.
file(GLOB IRID_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.c)
list(FILTER IRID_HOST_SOURCES EXCLUDE REGEX "/host/(main|embed_kernels|cmd_[a-z_]+)\\.c$")
file(GLOB IRID_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/cmd_*.c)
add_library(irid_core STATIC ${IRID_HOST_SOURCES} ${IRID_GEN}/kernels_embedded.c)
target_include_directories(irid_core PUBLIC host kernels ${IRID_GEN})
target_link_libraries(irid_core PUBLIC OpenCL::OpenCL OpenEXR::OpenEXRCore PNG::PNG
                                       PkgConfig::JANSSON Threads::Threads m)

# The native-C benchmark peer of the film kernel: the same shared header,
# compiled for this CPU with OpenMP.
set_source_files_properties(${CMAKE_SOURCE_DIR}/host/film_native.c PROPERTIES
  COMPILE_OPTIONS "-O3;-march=native;-mprefer-vector-width=512;-fno-math-errno")
# Likewise for the point-to-patch distance (kernels/bezier_distance.h).
set_source_files_properties(${CMAKE_SOURCE_DIR}/host/bezier_native.c PROPERTIES
  COMPILE_OPTIONS "-O3;-march=native;-fno-math-errno")
if(OpenMP_C_FOUND)
  target_link_libraries(irid_core PUBLIC OpenMP::OpenMP_C)
endif()

add_executable(irid host/main.c ${IRID_CMD_SOURCES})
target_link_libraries(irid PRIVATE irid_core)

# bench/opcount: operation counts of the shared headers with a counting C++
# scalar (`cmake --build build --target irid_opcount`; not part of ctest).
# Only where a C++ compiler exists; the C build never needs one.
include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
  enable_language(CXX)
  add_executable(irid_opcount EXCLUDE_FROM_ALL bench/opcount/opcount.cpp)
  set_target_properties(irid_opcount PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(irid_opcount PRIVATE -ffp-contract=off)
  target_compile_definitions(irid_opcount PRIVATE
    IRID_OPCOUNT_TEAPOT="${CMAKE_SOURCE_DIR}/tests/data/patches/teapot.bpt")
  target_link_libraries(irid_opcount PRIVATE irid_core)
endif()

enable_testing()
add_subdirectory(tests)
