find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Every tests/test_*.cpp joins one Catch2 executable.
file(GLOB PNPKIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(pnpkit_tests catch_main.cpp ${PNPKIT_TEST_SOURCES})
target_link_libraries(pnpkit_tests PRIVATE pnpkit_static pnpkit_json Catch2::Catch2)
target_include_directories(pnpkit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(pnpkit_tests PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)
target_compile_definitions(pnpkit_tests PRIVATE
  PNPKIT_CLI_PATH="$<TARGET_FILE:pnpkit_cli>"
  PNPKIT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(pnpkit_tests pnpkit_cli)
catch_discover_tests(pnpkit_tests)

# The C ABI, used exactly as a C user would: the public header and the shared library only.
add_executable(pnpkit_c_api_test test_c_api.c)
target_link_libraries(pnpkit_c_api_test PRIVATE pnpkit_shared m)
target_compile_options(pnpkit_c_api_test PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME c_api COMMAND pnpkit_c_api_test)
