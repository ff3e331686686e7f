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
# The wasm build ships through npm (wasm/), not cmake --install.
if(PROJECT_IS_TOP_LEVEL AND NOT EMSCRIPTEN)
  set(_pnpkit_install_default ON)
else()
  set(_pnpkit_install_default OFF)
endif()
option(PNPKIT_INSTALL "Install the libraries, headers, CMake and pkg-config files, and the CLI"
  ${_pnpkit_install_default})
include(GNUInstallDirs)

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

if(PNPKIT_INSTALL)
  include(CMakePackageConfigHelpers)
  set(PNPKIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pnpkit)
  # Two export sets: pnpkit::pnpkit needs nothing, pnpkit::static needs Eigen (cmake/pnpkitConfig.cmake.in).
  install(EXPORT pnpkitTargets NAMESPACE pnpkit:: DESTINATION ${PNPKIT_CMAKE_DIR})
  install(EXPORT pnpkitStaticTargets NAMESPACE pnpkit:: DESTINATION ${PNPKIT_CMAKE_DIR})
  configure_package_config_file(cmake/pnpkitConfig.cmake.in ${PROJECT_BINARY_DIR}/pnpkitConfig.cmake
    INSTALL_DESTINATION ${PNPKIT_CMAKE_DIR})
  # Same major version, as the SOVERSION says (core/CMakeLists.txt).
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/pnpkitConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/pnpkitConfig.cmake ${PROJECT_BINARY_DIR}/pnpkitConfigVersion.cmake
    DESTINATION ${PNPKIT_CMAKE_DIR})

  # pnpkit.pc finds its prefix from its own place (${pcfiledir}), so the tree stays relocatable,
  # as the CMake package is, and `cmake --install --prefix` needs no reconfigure.
  foreach(dir LIBDIR INCLUDEDIR)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
      set(PNPKIT_PC_${dir} "${CMAKE_INSTALL_${dir}}")
    else()
      set(PNPKIT_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
    endif()
  endforeach()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(PNPKIT_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH _pnpkit_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")  # "../..", maybe with a /
    string(REGEX REPLACE "/$" "" _pnpkit_up "${_pnpkit_up}")
    set(PNPKIT_PC_PREFIX "\${pcfiledir}/${_pnpkit_up}")
  endif()
  foreach(pc pnpkit pnpkit-cpp)  # the C ABI; the C++ API (which needs Eigen)
    configure_file(cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
    install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endforeach()
  # The JSON Schemas of what the installed CLI reads and writes.
  install(FILES schema/problem.schema.json schema/result.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/pnpkit/schema)
endif()
