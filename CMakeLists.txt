cmake_minimum_required(VERSION 3.25)

# The version lives in one file: core/include/pnpkit/version.h.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/core/include/pnpkit/version.h" _pnp_version_h)
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define PNP_VERSION_${part} ([0-9]+)" _ "${_pnp_version_h}")
  set(PNP_VERSION_${part} "${CMAKE_MATCH_1}")
endforeach()

project(pnpkit
  VERSION ${PNP_VERSION_MAJOR}.${PNP_VERSION_MINOR}.${PNP_VERSION_PATCH}
  LANGUAGES C CXX)

option(PNPKIT_BUILD_TESTS "Build the test suite" ON)
option(PNPKIT_BUILD_CLI "Build the pnpkit command-line tool" ON)
option(PNPKIT_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(PNPKIT_SANITIZE "Build everything with ASan and UBSan (scripts/sanitize.sh)" OFF)
option(PNPKIT_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# -ffp-contract=off keeps native and wasm numbers identical (no fused multiply-add).
set(PNPKIT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

if(PNPKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PNPKIT_BUILD_FUZZ)
  include(fuzz/instrument.cmake)  # before core/: the library is built with the fuzzers' instrumentation
endif()

add_subdirectory(core)
if(EMSCRIPTEN)
  add_subdirectory(wasm)  # scripts/build-wasm.sh
endif()
if(PNPKIT_BUILD_CLI OR PNPKIT_BUILD_TESTS OR PNPKIT_BUILD_FUZZ)
  add_subdirectory(cli)
endif()
if(PNPKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PNPKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PNPKIT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
