# Benchmarks: reports, not tests. Nothing here is registered with ctest.
# Built only with -DPNPKIT_BUILD_BENCH=ON.

# P3P accuracy over random Lambda Twist problems (tests/generators.hpp), via pnpkit::solve().
add_executable(pnpkit_bench_p3p_accuracy p3p_accuracy.cpp)
target_link_libraries(pnpkit_bench_p3p_accuracy PRIVATE pnpkit_static)
target_include_directories(pnpkit_bench_p3p_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(pnpkit_bench_p3p_accuracy PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)
target_compile_definitions(pnpkit_bench_p3p_accuracy PRIVATE
  PNPKIT_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  PNPKIT_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
