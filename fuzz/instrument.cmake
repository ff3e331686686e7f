# Included by the top-level CMakeLists.txt when PNPKIT_BUILD_FUZZ=ON, before core/: everything in
# the build (the library, the JSON layer, the fuzz targets) gets the sanitizers, and the coverage
# instrumentation libFuzzer steers by. Only the fuzz targets link libFuzzer itself (fuzz/CMakeLists.txt).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PNPKIT_BUILD_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                      "-DCMAKE_C_COMPILER=clang-14; this is ${CMAKE_CXX_COMPILER_ID}")
endif()
set(PNPKIT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
add_compile_options(-fsanitize=fuzzer-no-link ${PNPKIT_FUZZ_SANITIZERS} -fno-omit-frame-pointer -g)
add_link_options(${PNPKIT_FUZZ_SANITIZERS})
