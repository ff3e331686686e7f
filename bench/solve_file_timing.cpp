// Native time of pnp_solve over the problems of a JSON Lines file: a report, not a test. It is the
// native column of wasm/bench/p3p.mjs, which makes the same calls through the wasm build.
//
// Every problem is read through the JSON layer (cli/json_io.hpp) into C arrays first. Then each
// is solved in turn, `repeats` times over the file, by pnp_solve with the default options into
// buffers of PNP_MAX_SOLUTIONS solutions per set (depths and distances included), and the best
// pass is reported. Distance problems (no object points) are refused.
//
// Usage: pnpkit_bench_solve_file FILE [repeats]
// Prints one JSON line: {"problems", "repeats", "ns_per_solve", "solutions", "compiler", "build"}.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "json_io.hpp"
#include "pnpkit/pnpkit.h"

namespace {

// One problem as the C ABI takes it; the arrays outlive the pnp_problem_t that points into them.
struct CProblem {
  std::vector<double> object_points;
  std::vector<double> image_points;
  pnp_problem_t problem{};
};

bool load(const std::string& line, CProblem& out, std::string& error) {
  namespace pj = pnpkit::json;
  const pnpkit::Outcome<pj::Json> text = pj::parse_text(line);
  if (!text.ok()) return error = text.error.message, false;
  const pnpkit::Outcome<pj::ParsedProblem> parsed = pj::problem_from_json(text.value);
  if (!parsed.ok()) return error = parsed.error.message, false;
  if (parsed.value.is_distance_problem) return error = "distance problems are not timed", false;
  const pnpkit::Problem& p = parsed.value.problem;
  for (const pnpkit::Vec3& m : p.object_points) out.object_points.insert(out.object_points.end(), {m.x(), m.y(), m.z()});
  for (const pnpkit::Vec2& u : p.image_points) out.image_points.insert(out.image_points.end(), {u.x(), u.y()});
  for (const pnpkit::Vec3& b : p.bearings) out.image_points.insert(out.image_points.end(), {b.x(), b.y(), b.z()});
  out.problem.n = p.object_points.size();
  out.problem.image_kind = p.image_kind == pnpkit::ImageKind::bearings ? PNP_IMAGE_BEARINGS
                           : p.image_kind == pnpkit::ImageKind::pixels ? PNP_IMAGE_PIXELS
                                                                       : PNP_IMAGE_NORMALIZED;
  out.problem.intrinsics = {p.intrinsics.fx, p.intrinsics.fy, p.intrinsics.cx, p.intrinsics.cy, p.intrinsics.skew};
  return true;
}

// Room for PNP_MAX_SOLUTIONS solutions of n points in each of the result's four sets.
struct Buffers {
  explicit Buffers(std::size_t n) : solutions(4 * PNP_MAX_SOLUTIONS), arrays(8 * PNP_MAX_SOLUTIONS * n) {
    pnp_solution_buffer_t* sets[] = {&result.distance, &result.rotation, &result.orthogonal, &result.least_squares};
    for (std::size_t k = 0; k < 4; ++k) {
      sets[k]->solutions = &solutions[k * PNP_MAX_SOLUTIONS];
      sets[k]->depths = &arrays[2 * k * PNP_MAX_SOLUTIONS * n];
      sets[k]->distances = &arrays[(2 * k + 1) * PNP_MAX_SOLUTIONS * n];
      sets[k]->capacity = PNP_MAX_SOLUTIONS;
    }
  }
  std::vector<pnp_solution_t> solutions;
  std::vector<double> arrays;
  pnp_result_t result{};
};

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t repeats = 5;
  if (argc < 2 || argc > 3 || (argc == 3 && (!pnpkit::bench::parse_u64(argv[2], repeats) || repeats == 0))) {
    std::cerr << "usage: pnpkit_bench_solve_file FILE [repeats]   (repeats: a positive integer, default 5)\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "pnpkit_bench_solve_file: cannot read \"" << argv[1] << "\"\n";
    return 2;
  }
  std::vector<CProblem> problems;
  std::size_t n_max = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    problems.emplace_back();
    std::string error;
    if (!load(line, problems.back(), error)) {
      std::cerr << "pnpkit_bench_solve_file: line " << problems.size() << ": " << error << "\n";
      return 1;
    }
    n_max = std::max(n_max, problems.back().object_points.size() / 3);
  }
  for (CProblem& p : problems) {  // pointers taken once the vector has stopped moving
    p.problem.object_points = p.object_points.data();
    p.problem.image_points = p.image_points.data();
  }

  Buffers buffers(n_max);
  double best = std::numeric_limits<double>::infinity();
  std::size_t solutions = 0;  // printed, so that the calls cannot be optimized away
  for (std::uint64_t r = 0; r < repeats; ++r) {
    solutions = 0;
    const auto start = std::chrono::steady_clock::now();
    for (const CProblem& p : problems) {
      if (pnp_solve(&p.problem, nullptr, &buffers.result) == PNP_OK) solutions += buffers.result.rotation.count;
    }
    const std::chrono::duration<double, std::nano> elapsed = std::chrono::steady_clock::now() - start;
    best = std::min(best, elapsed.count() / static_cast<double>(problems.size()));
  }
  std::cout << "{\"problems\": " << problems.size() << ", \"repeats\": " << repeats
            << ", \"ns_per_solve\": " << pnpkit::bench::json_number(best) << ", \"solutions\": " << solutions
            << ", \"compiler\": " << pnpkit::bench::json_string(pnpkit::bench::compiler())
            << ", \"build\": " << pnpkit::bench::json_string(pnpkit::bench::build_description()) << "}\n";
  return 0;
}
