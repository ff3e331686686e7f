// Native time of pnp_solve, or of the fast P3P, over the problems of a JSON Lines file: a report,
// not a test. It is the native column of wasm/bench/p3p.mjs, which makes the same calls through the
// wasm build.
//
// Every problem is read through the JSON layer (cli/json_io.hpp) into C arrays first. Then each
// is solved in turn, `repeats` times over the file, by pnp_solve with the default options into
// buffers of PNP_MAX_SOLUTIONS solutions per set (depths and distances included), and the best
// pass is reported. Distance problems (no object points) are refused.
// With --p3p, every problem must be a P3P with normalized image points (u, v), taken as the rays
// (u, v, 1), or bearings; they are gathered into pnp_p3p_batch's contiguous arrays first, then
// timed by pnp_p3p one problem at a time and by pnp_p3p_batch on one thread, best pass of each.
//
// Usage: pnpkit_bench_solve_file [--p3p] FILE [repeats]
// Prints one JSON line: {"problems", "repeats", "ns_per_solve", "solutions", "compiler", "build"};
// with --p3p, {"problems", "repeats", "p3p": {"ns_per_solve", "solutions"}, "p3p_batch": {...},
// "compiler", "build"}. "solutions" counts the rotation solutions of one pass over the file.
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

// The fast P3P's input, as pnp_p3p_batch takes it: 9 doubles of object points and 9 of rays per
// problem.
struct P3PArrays {
  std::vector<double> M, m;
};

bool gather_p3p(const std::vector<CProblem>& problems, P3PArrays& out, std::string& error) {
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CProblem& p = problems[i];
    if (p.problem.n != 3 || p.problem.image_kind == PNP_IMAGE_PIXELS) {
      error = "problem " + std::to_string(i + 1) + ": --p3p takes P3P problems with normalized image points or bearings";
      return false;
    }
    out.M.insert(out.M.end(), p.object_points.begin(), p.object_points.end());
    for (std::size_t j = 0; j < 3; ++j) {
      if (p.problem.image_kind == PNP_IMAGE_BEARINGS) {
        out.m.insert(out.m.end(), p.image_points.begin() + 3 * j, p.image_points.begin() + 3 * j + 3);
      } else {
        out.m.insert(out.m.end(), {p.image_points[2 * j], p.image_points[2 * j + 1], 1.0});
      }
    }
  }
  return true;
}

struct Timing {
  double ns = std::numeric_limits<double>::infinity();  // per solve, in the best pass
  std::size_t solutions = 0;                             // rotation solutions in one pass
};

// The best of `repeats` passes of pass(), which solves each of the `problems` once and returns the
// solutions it found (printed, so that the calls cannot be optimized away).
template <class Pass>
Timing best_pass(std::uint64_t repeats, std::size_t problems, Pass pass) {
  Timing best;
  for (std::uint64_t r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    best.solutions = pass();
    const std::chrono::duration<double, std::nano> elapsed = std::chrono::steady_clock::now() - start;
    best.ns = std::min(best.ns, elapsed.count() / static_cast<double>(problems));
  }
  return best;
}

std::string json_fields(const Timing& t) {
  return "\"ns_per_solve\": " + pnpkit::bench::json_number(t.ns) + ", \"solutions\": " + std::to_string(t.solutions);
}

}  // namespace

int main(int argc, char** argv) {
  const bool p3p = argc > 1 && std::string(argv[1]) == "--p3p";
  const int file_arg = p3p ? 2 : 1;
  std::uint64_t repeats = 5;
  if (argc < file_arg + 1 || argc > file_arg + 2 ||
      (argc == file_arg + 2 && (!pnpkit::bench::parse_u64(argv[file_arg + 1], repeats) || repeats == 0))) {
    std::cerr << "usage: pnpkit_bench_solve_file [--p3p] FILE [repeats]   (repeats: a positive integer, default 5)\n";
    return 2;
  }
  std::ifstream in(argv[file_arg]);
  if (!in) {
    std::cerr << "pnpkit_bench_solve_file: cannot read \"" << argv[file_arg] << "\"\n";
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
  const std::size_t count = problems.size();
  P3PArrays a;
  if (std::string error; p3p && !gather_p3p(problems, a, error)) {
    std::cerr << "pnpkit_bench_solve_file: " << error << "\n";
    return 1;
  }

  std::cout << "{\"problems\": " << count << ", \"repeats\": " << repeats << ", ";
  if (p3p) {
    double R[36], t[12];
    const Timing single = best_pass(repeats, count, [&] {
      std::size_t solutions = 0;
      for (std::size_t i = 0; i < count; ++i) {
        std::size_t poses = 0;
        pnp_p3p(&a.M[9 * i], &a.m[9 * i], R, t, &poses);  // a failing problem leaves poses at 0
        solutions += poses;
      }
      return solutions;
    });
    std::vector<double> batch_R(36 * count), batch_t(12 * count);
    std::vector<unsigned char> counts(count);
    const Timing batch = best_pass(repeats, count, [&] {
      pnp_p3p_batch(count, a.M.data(), a.m.data(), batch_R.data(), batch_t.data(), counts.data(), 1);
      std::size_t solutions = 0;
      for (unsigned char c : counts) solutions += c;
      return solutions;
    });
    std::cout << "\"p3p\": {" << json_fields(single) << "}, \"p3p_batch\": {" << json_fields(batch) << "}";
  } else {
    Buffers buffers(n_max);
    const Timing solve = best_pass(repeats, count, [&] {
      std::size_t solutions = 0;
      for (const CProblem& p : problems) {
        if (pnp_solve(&p.problem, nullptr, &buffers.result) == PNP_OK) solutions += buffers.result.rotation.count;
      }
      return solutions;
    });
    std::cout << json_fields(solve);
  }
  std::cout << ", \"compiler\": " << pnpkit::bench::json_string(pnpkit::bench::compiler())
            << ", \"build\": " << pnpkit::bench::json_string(pnpkit::bench::build_description()) << "}\n";
  return 0;
}
