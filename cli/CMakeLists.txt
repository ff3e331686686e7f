# The JSON interchange layer (docs/json-format.md) and the `pnpkit` command-line tool.
find_package(nlohmann_json 3 REQUIRED)

add_library(pnpkit_json STATIC json_io.cpp)
target_include_directories(pnpkit_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pnpkit_json PUBLIC pnpkit_static nlohmann_json::nlohmann_json)
target_compile_options(pnpkit_json PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)

add_executable(pnpkit_cli main.cpp)
target_link_libraries(pnpkit_cli PRIVATE pnpkit_json)
target_compile_options(pnpkit_cli PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)
set_target_properties(pnpkit_cli PROPERTIES OUTPUT_NAME pnpkit)

# A user tool: installed with the library. It links the static library, so it needs no rpath.
if(PNPKIT_INSTALL AND PNPKIT_BUILD_CLI)
  install(TARGETS pnpkit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
