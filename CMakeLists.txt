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
option(IRID_BUILD_BENCH "Build irid-bench, the benchmark binary (bench/src)" ON)
option(IRID_BUILD_TESTS "Build the test suite (tests/)" ON)
option(IRID_FUZZ "Build the libFuzzer targets (tests/fuzz; clang, sanitizers)" OFF)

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
find_package(PkgConfig REQUIRED)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)

include(GNUInstallDirs)

# C++ only for bench/opcount's counting scalar, and only where a C++ compiler
# exists (it must be enabled here, before any target, not in bench/src).
if(IRID_BUILD_BENCH)
  include(CheckLanguage)
  check_language(CXX)
  if(CMAKE_CXX_COMPILER)
    enable_language(CXX)
  endif()
endif()

# The layers, each depending only on those after it in this list:
#   host/cli -> host/render -> host/scene, host/geom, host/film
#            -> host/cl, host/colour, host/io -> host/base
# host/CMakeLists.txt lists every source of the library `irid` and of the
# CLI; bench/src builds irid-bench; tests/ builds the suite and tests/ref.
add_subdirectory(host)
if(IRID_BUILD_BENCH OR IRID_BUILD_TESTS)
  add_subdirectory(tests/ref)
endif()
if(IRID_BUILD_BENCH)
  add_subdirectory(bench/src)
endif()
if(IRID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IRID_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
