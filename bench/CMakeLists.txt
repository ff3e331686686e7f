# Benchmarks: reports, not tests. Nothing here is registered with ctest.
# Built only with -DPNPKIT_BUILD_BENCH=ON.

# One bench executable: the static library, the test generators, the project's flags, and the
# compiler and build type for the report.
function(pnpkit_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pnpkit_static)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${PNPKIT_WARNINGS} -ffp-contract=off)
  target_compile_definitions(${name} PRIVATE
    PNPKIT_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    PNPKIT_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
endfunction()

# P3P accuracy over random Lambda Twist problems (tests/generators.hpp), via pnpkit::solve().
pnpkit_bench(pnpkit_bench_p3p_accuracy p3p_accuracy.cpp)

# PnP accuracy under 1 px pixel noise, n in {4, 6, 10, 50, 200}: pnpkit::solve()'s best
# least-squares pose, compared on the same problems with OpenCV's SQPnP, EPnP and ITERATIVE when
# OpenCV is found (libopencv-dev; for this comparison only). Without OpenCV it reports pnpkit alone.
find_package(OpenCV QUIET COMPONENTS core calib3d)
pnpkit_bench(pnpkit_bench_pnp_noisy pnp_noisy_accuracy.cpp)
# Robust PnP against solvePnPRansac (n = 100, 500, 2000; 10, 30, 60% outliers), and the n-point
# solve's time against SQPnP and EPnP (n = 10, 100, 1000), on the same terms.
pnpkit_bench(pnpkit_bench_ransac ransac_vs_opencv.cpp)
pnpkit_bench(pnpkit_bench_pnp_speed pnp_speed.cpp)
# The numerical stress report: accuracy, found and incorrect poses, ill-conditioning flags and
# condition numbers near each degeneracy (the families of tests/configurations.hpp), against
# OpenCV's solveP3P and solvePnP when OpenCV is found.
pnpkit_bench(pnpkit_bench_stress stress_report.cpp)
foreach(name pnpkit_bench_pnp_noisy pnpkit_bench_ransac pnpkit_bench_pnp_speed pnpkit_bench_stress)
  if(OpenCV_FOUND)
    target_include_directories(${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE opencv_core opencv_calib3d)
    target_compile_definitions(${name} PRIVATE PNPKIT_HAVE_OPENCV)
  endif()
endforeach()
if(OpenCV_FOUND)
  message(STATUS "pnpkit benches: comparing with OpenCV ${OpenCV_VERSION}")
else()
  message(STATUS "pnpkit benches: OpenCV not found, pnpkit alone")
endif()

# P3P speed over 10^6 Lambda Twist problems: pnpkit's fast P3P and full solve(), OpenCV's solveP3P
# (P3P and AP3P) side by side when OpenCV is found, and pnp_p3p_batch on 1 and 2 threads.
pnpkit_bench(pnpkit_bench_p3p_speed p3p_speed.cpp)
if(OpenCV_FOUND)
  target_include_directories(pnpkit_bench_p3p_speed SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(pnpkit_bench_p3p_speed PRIVATE opencv_core opencv_calib3d)
  target_compile_definitions(pnpkit_bench_p3p_speed PRIVATE PNPKIT_HAVE_OPENCV)
endif()

# A search for P4P problems with 5 Def 3 solutions (Theorem 4's bound; Result 3, Fig. 6): a mirror
# pair with M4 on the line O O', plus 3 more P3P candidates that fit M4. Nelder-Mead with seeded
# restarts, then Levenberg-Marquardt. Usage: pnpkit_p4p_five_search [restarts] [seed] [out.jsonl];
# examples/p4p_five.jsonl came from `pnpkit_p4p_five_search 400 2024 examples/p4p_five.jsonl`.
pnpkit_bench(pnpkit_p4p_five_search p4p_five_search.cpp)

# The native column of wasm/bench/p3p.mjs: pnp_solve, or with --p3p pnp_p3p and pnp_p3p_batch, over
# a JSON Lines file of problems, read through the JSON layer (so only where the CLI is built).
# Usage: pnpkit_bench_solve_file [--p3p] FILE [repeats].
if(TARGET pnpkit_json)
  pnpkit_bench(pnpkit_bench_solve_file solve_file_timing.cpp)
  target_link_libraries(pnpkit_bench_solve_file PRIVATE pnpkit_json)
endif()

# The solution-count atlas over 64^2 to 512^2 cells (the native side of the web page's timing).
pnpkit_bench(pnpkit_bench_atlas solution_count_atlas.cpp)
