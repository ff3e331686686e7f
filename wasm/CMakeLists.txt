# The WebAssembly build, configured by scripts/build-wasm.sh through emcmake: the C ABI of core/
# as a CommonJS module in dist/, and the C struct layout that the TypeScript API in src/ reads.

# Emscripten has no shared libraries: core's pnpkit_shared would become a second libpnpkit.a.
set_target_properties(pnpkit_shared PROPERTIES OUTPUT_NAME pnpkit_shared EXCLUDE_FROM_ALL ON)

# The module exports every PNP_API function of the public header, so it is the whole C ABI.
set(PNPKIT_HEADER ${PROJECT_SOURCE_DIR}/core/include/pnpkit/pnpkit.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PNPKIT_HEADER})
file(READ ${PNPKIT_HEADER} header_text)
string(REGEX MATCHALL "PNP_API[^;(#]*[ *]pnp_[a-z0-9_]+\\(" declarations "${header_text}")
set(exports _malloc _free)
foreach(declaration IN LISTS declarations)
  string(REGEX REPLACE ".*[ *](pnp_[a-z0-9_]+)\\($" "_\\1" name "${declaration}")
  list(APPEND exports ${name})
endforeach()
string(JOIN "," exported_functions ${exports})

add_executable(pnpkit_wasm $<TARGET_OBJECTS:pnpkit_objects>)
set_target_properties(pnpkit_wasm PROPERTIES
  LINKER_LANGUAGE CXX
  SUFFIX .cjs  # CommonJS inside a "type": "module" package
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/dist)
# The objects are core's, compiled -O3 -ffp-contract=off as natively (core/CMakeLists.txt).
# ENVIRONMENT=web,node: one file for Node and for browser bundles (package.json maps fs and path
# away in the browser). No filesystem, no main. The NODEJS_CATCH_* handlers would take over the
# host's process-wide error handling; the API reports errors itself.
target_link_options(pnpkit_wasm PRIVATE
  -O3 --no-entry
  -sMODULARIZE=1 -sEXPORT_NAME=createPnpkitModule -sENVIRONMENT=web,node
  -sALLOW_MEMORY_GROWTH=1 -sFILESYSTEM=0
  -sNODEJS_CATCH_EXIT=0 -sNODEJS_CATCH_REJECTION=0
  -sEXPORTED_FUNCTIONS=${exported_functions}
  -sEXPORTED_RUNTIME_METHODS=HEAPU8,HEAP32,HEAPU32,HEAPF64)

# The offsets and sizes of the C structs on wasm32, and the constants of pnpkit.h, as TypeScript.
set(layout_ts ${CMAKE_CURRENT_SOURCE_DIR}/src/generated/layout.ts)
add_executable(pnpkit_layout layout/layout.c)
target_include_directories(pnpkit_layout PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
set_target_properties(pnpkit_layout PROPERTIES SUFFIX .cjs)
target_link_options(pnpkit_layout PRIVATE -sENVIRONMENT=node -sSINGLE_FILE=1)  # Node 20 cannot fetch a path
# Not CMAKE_CROSSCOMPILING_EMULATOR: emcmake adds --experimental-wasm-threads, which Node 20 refuses.
find_program(PNPKIT_NODE node REQUIRED)
add_custom_command(OUTPUT ${layout_ts}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_SOURCE_DIR}/src/generated
  COMMAND ${PNPKIT_NODE} $<TARGET_FILE:pnpkit_layout> > ${layout_ts}
  DEPENDS pnpkit_layout)
add_custom_target(pnpkit_layout_ts ALL DEPENDS ${layout_ts})
