// Time of the solution-count atlas (pnpkit::solution_count_atlas): the equilateral triangle of
// circumradius 1, a horizontal plane at h = 2, [-3, 3]^2, over grids of 64^2 to 512^2 cells (or up
// to max_side^2). The native side of the web page's atlas timing.
// Usage: pnpkit_bench_atlas [passes] [max_side].
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench_common.hpp"
#include "pnpkit/pnpkit.hpp"

int main(int argc, char** argv) {
  using namespace pnpkit;
  const int passes = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const int max_side = argc > 2 ? std::atoi(argv[2]) : 512;
  std::printf("solution-count atlas, %s, %s\n", bench::machine_description().c_str(), bench::build_description().c_str());
  std::printf("%8s %12s %12s   histogram 0..4, undefined\n", "cells", "median ms", "ns/cell");
  for (int side : {64, 128, 256, 512}) {
    if (side > max_side) break;
    AtlasGrid g;
    g.triangle = {Vec3(1, 0, 0), Vec3(-0.5, std::sqrt(3) / 2, 0), Vec3(-0.5, -std::sqrt(3) / 2, 0)};
    const double step = 6.0 / side;
    g.origin = Vec3(-3 + step / 2, -3 + step / 2, 2);
    g.step_u = Vec3(step, 0, 0);
    g.step_v = Vec3(0, step, 0);
    g.columns = g.rows = side;
    std::vector<double> ms;
    std::vector<std::uint8_t> counts;
    for (int pass = 0; pass < passes; ++pass) {
      const auto start = std::chrono::steady_clock::now();
      counts = solution_count_atlas(g).value;
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    int histogram[6] = {};
    for (std::uint8_t c : counts) ++histogram[c <= 4 ? c : 5];
    const double median = bench::median_of(ms);
    std::printf("%5dx%-3d %12.2f %12.0f   %d %d %d %d %d %d\n", side, side, median, median * 1e6 / (side * side),
                histogram[0], histogram[1], histogram[2], histogram[3], histogram[4], histogram[5]);
  }
}
