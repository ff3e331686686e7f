# libFuzzer targets (PNPKIT_BUILD_FUZZ=ON, clang only; the flags are set in instrument.cmake).
# scripts/fuzz.sh builds and runs one; scripts/sanitize.sh runs them all for a short time.
# fuzz_json links the JSON layer of cli/ (the pnpkit_json library) as the CLI does.
set(PNPKIT_FUZZ_TARGETS fuzz_json fuzz_solve fuzz_p3p fuzz_ransac fuzz_conversions)
foreach(target ${PNPKIT_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pnpkit_static)
  target_compile_options(${target} PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_json PRIVATE pnpkit_json)

# The seed corpus generator: an ordinary program (no libFuzzer main), run by hand:
#   build-fuzz/fuzz/make_seeds fuzz/corpus examples
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE pnpkit_static)
target_compile_options(make_seeds PRIVATE ${PNPKIT_WARNINGS})
add_custom_target(fuzz_all DEPENDS ${PNPKIT_FUZZ_TARGETS})
