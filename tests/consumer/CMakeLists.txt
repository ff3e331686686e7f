# A project that uses an installed pnpkit, as a user's would: scripts/consumer-test.sh configures
# it with CMAKE_PREFIX_PATH set to the install prefix. Not part of the main build.
cmake_minimum_required(VERSION 3.16)
project(pnpkit_consumer LANGUAGES C CXX)

# Empty: find_package(pnpkit CONFIG REQUIRED), both targets. "shared": the C ABI alone, which
# must be found without Eigen.
set(PNPKIT_COMPONENTS "" CACHE STRING "COMPONENTS to ask find_package(pnpkit) for")
if(PNPKIT_COMPONENTS)
  find_package(pnpkit CONFIG REQUIRED COMPONENTS ${PNPKIT_COMPONENTS})
else()
  find_package(pnpkit CONFIG REQUIRED)
endif()

# The C ABI as plain C99 that must compile without a warning: from the shared library, and (a C
# program that links C++ objects) from the static one.
add_executable(consumer_shared consumer.c)
target_link_libraries(consumer_shared PRIVATE pnpkit::pnpkit m)
set(c_consumers consumer_shared)
if(TARGET pnpkit::static)
  add_executable(consumer_static consumer.c)
  target_link_libraries(consumer_static PRIVATE pnpkit::static m)
  list(APPEND c_consumers consumer_static)

  # The C++ API, which only the static library carries.
  add_executable(consumer_cpp consumer.cpp)
  target_link_libraries(consumer_cpp PRIVATE pnpkit::static)
  set_target_properties(consumer_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_compile_options(consumer_cpp PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
foreach(target IN LISTS c_consumers)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endforeach()
