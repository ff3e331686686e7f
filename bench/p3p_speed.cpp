// P3P speed, side by side: pnpkit's fast P3P (p3p_poses), pnpkit's full solve() (for reference),
// and OpenCV's solveP3P with SOLVEPNP_P3P and SOLVEPNP_AP3P (when OpenCV is found), on the same
// Lambda Twist problems (tests/generators.hpp), generated up front, in one run.
//
// Reported per solver: median ns per solve over the timed passes (each pass solves every problem
// once; its time over the problem count is one sample), mean solutions per problem, ground truth
// found (a pose with rotation error < 1e-6 rad; ratio), incorrect solutions (a pose whose largest
// ray angle residual is > 1e-8 rad; count), and the ratio of Theorem 3's four constructed poses
// found (Section 4: configurations where two solutions share a depth ratio). Then pnp_p3p_batch's
// throughput on 1 and 2 threads. The full solve and OpenCV take microseconds per problem, so they
// run on the first --reference-problems problems only (the table says how many).
//
// Usage: pnpkit_bench_p3p_speed [--problems N] [--passes P] [--reference-problems K] [--seed S]
//                               [--json FILE]
// Defaults: 10^6 problems, 5 passes, 10^5 reference problems, seed 1.
//
// Instructions per solve (callgrind): count only inside pnpkit::p3p_poses, on a small run without
// the reference solvers, and divide the Ir total by the "p3p_poses calls" line the run prints (the
// single solves and the batch runs' together: both are collected):
//   valgrind --tool=callgrind --callgrind-out-file=/tmp/p3p.callgrind
//     --toggle-collect='pnpkit::p3p_poses(*' build/bench/pnpkit_bench_p3p_speed
//     --problems 10000 --passes 1 --reference-problems 0          (one command line)
//   callgrind_annotate /tmp/p3p.callgrind | head -20    # "PROGRAM TOTALS" Ir / p3p_poses calls
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "bench_common.hpp"
#include "configurations.hpp"
#include "generators.hpp"
#include "pnpkit/pnpkit.h"
#include "pnpkit/pnpkit.hpp"

#ifdef PNPKIT_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

namespace {

using namespace pnpkit;
using namespace pnpkit::bench;
using pnpkit::testing::Rng;

void usage(std::ostream& os) {
  os << "usage: pnpkit_bench_p3p_speed [--problems N] [--passes P] [--reference-problems K] [--seed S] [--json FILE]\n";
}

// Problems in the layout of pnp_p3p_batch: 9 doubles of object points and 9 of rays per problem.
struct Problems {
  std::size_t n = 0;
  std::vector<double> M, m;  // m_i = (u, v, 1)
  std::vector<Mat3> R;       // truth
  std::vector<Vec3> t;
  std::array<Vec3, 3> points(std::size_t i) const { return vec3s(M, i); }
  std::array<Vec3, 3> rays(std::size_t i) const { return vec3s(m, i); }
  static std::array<Vec3, 3> vec3s(const std::vector<double>& v, std::size_t i) {
    const double* p = v.data() + 9 * i;
    return {Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]), Vec3(p[6], p[7], p[8])};
  }
  void add(const std::array<Vec3, 3>& points, const std::array<Vec3, 3>& rays, const Mat3& R_true, const Vec3& t_true) {
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 3; ++c) {
        M.push_back(points[j][c]);
        m.push_back(rays[j][c] / rays[j][2]);  // normalized: every solver here takes (u, v, 1)
      }
    R.push_back(R_true);
    t.push_back(t_true);
    ++n;
  }
};

// A solver's answer to one problem: p3p_poses' own output, so that the fast solver is timed as a
// caller pays for it, with nothing copied.
using Poses = P3PPoses;
using Solver = std::function<void(const Problems&, std::size_t, Poses&)>;

long long fast_calls = 0;

void pnpkit_fast(const Problems& p, std::size_t i, Poses& out) {
  ++fast_calls;
  p3p_poses(p.points(i), p.rays(i), out);
}

void pnpkit_full(const Problems& p, std::size_t i, Poses& out) {
  Problem problem;
  problem.image_kind = ImageKind::normalized;
  for (const Vec3& M : p.points(i)) problem.object_points.push_back(M);
  for (const Vec3& m : p.rays(i)) problem.image_points.push_back(m.head<2>());
  Options options;
  options.orthogonal = options.distance = false;
  const Outcome<Result> r = solve(problem, options);
  out.count = 0;
  if (!r.ok()) return;
  for (const PoseSolution& s : r.value.rotation.solutions) {
    if (out.count == 4) break;
    out.R[out.count] = s.R;
    out.t[out.count++] = s.t;
  }
}

#ifdef PNPKIT_HAVE_OPENCV
// As users call it: cv::Mat views of the points, K = I, no distortion.
void opencv_solver(const Problems& p, std::size_t i, Poses& out, int flags) {
  double image[6];
  for (int j = 0; j < 3; ++j) {
    image[2 * j] = p.m[9 * i + 3 * j];
    image[2 * j + 1] = p.m[9 * i + 3 * j + 1];
  }
  const cv::Mat object(3, 3, CV_64F, const_cast<double*>(p.M.data() + 9 * i)), points(3, 2, CV_64F, image);
  std::vector<cv::Mat> rvecs, tvecs;
  const int n = cv::solveP3P(object, points, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvecs, tvecs, flags);
  out.count = 0;
  for (int k = 0; k < n && k < 4; ++k) {
    cv::Mat R;
    cv::Rodrigues(rvecs[k], R);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out.R[out.count](r, c) = R.at<double>(r, c);
      out.t[out.count][r] = tvecs[k].at<double>(r);
    }
    ++out.count;
  }
}
#endif

double max_ray_angle(const Problems& p, std::size_t i, const Mat3& R, const Vec3& t) {
  const std::array<Vec3, 3> M = p.points(i), m = p.rays(i);
  double worst = 0;
  for (int j = 0; j < 3; ++j) {
    const Vec3 X = R * M[j] + t;
    worst = std::max(worst, std::atan2(X.cross(m[j]).norm(), X.dot(m[j])));
  }
  return worst;
}

struct Row {
  std::string name;
  std::size_t problems = 0;
  double ns = 0;  // median over passes
  double mean_solutions = 0, found = 0, theorem3_found = 0;
  long long incorrect = 0;
};

Row measure(const std::string& name, const Solver& solve_one, const Problems& p, std::size_t count,
            const Problems& theorem3, std::uint64_t passes) {
  Row row;
  row.name = name;
  row.problems = count;
  if (count == 0) return row;
  Poses poses;
  std::vector<double> samples;
  double sink = 0;  // keeps the optimizer from dropping the solves
  for (std::uint64_t pass = 0; pass < passes; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < count; ++i) {
      solve_one(p, i, poses);
      sink += poses.count;
    }
    const std::chrono::duration<double, std::nano> elapsed = std::chrono::steady_clock::now() - start;
    samples.push_back(elapsed.count() / static_cast<double>(count));
  }
  row.ns = median_of(samples);
  long long solutions = 0, found = 0;
  for (std::size_t i = 0; i < count; ++i) {
    solve_one(p, i, poses);
    solutions += poses.count;
    bool hit = false;
    for (int k = 0; k < poses.count; ++k) {
      hit = hit || testing::rotation_error(poses.R[k], p.R[i]) < 1e-6;
      row.incorrect += max_ray_angle(p, i, poses.R[k], poses.t[k]) > 1e-8;
    }
    found += hit;
  }
  row.mean_solutions = static_cast<double>(solutions) / static_cast<double>(count);
  row.found = static_cast<double>(found) / static_cast<double>(count);
  // Theorem 3: problem i's truth is constructed pose i % 4 of configuration i / 4.
  long long t3 = 0;
  for (std::size_t i = 0; i < theorem3.n; ++i) {
    solve_one(theorem3, i, poses);
    bool hit = false;
    for (int k = 0; k < poses.count; ++k) hit = hit || testing::rotation_error(poses.R[k], theorem3.R[i]) < 1e-6;
    t3 += hit;
  }
  row.theorem3_found = theorem3.n ? static_cast<double>(t3) / static_cast<double>(theorem3.n) : 0;
  if (sink < 0) std::cout << "";
  return row;
}

// Theorem 3's configurations over random triangles; each of the four poses is one entry, all with
// the same points and rays.
Problems theorem3_problems(std::uint64_t seed, int configurations) {
  Rng rng(seed ^ 0x7468656f72656d33ull);
  Problems p;
  while (static_cast<int>(p.n) < 4 * configurations) {
    const std::array<Vec3, 3> M = testing::random_triangle(rng, p.n % 8 == 0);
    const double h = std::sqrt(std::max(0.0, testing::theorem3_hmin2(M))) * rng.uniform(1.5, 3) + 0.1;
    const Outcome<Theorem3Construction> c = construct_theorem3(M, h);
    if (!c.ok() || c.value.poses.size() != 4) continue;
    bool in_front = true;
    for (const Vec3& b : c.value.bearings) in_front = in_front && b.z() > 1e-3 * b.norm();
    if (!in_front) continue;  // every solver here takes image points
    for (const Pose& pose : c.value.poses) p.add(M, c.value.bearings, pose.R, pose.t);
  }
  return p;
}

double batch_ns(const Problems& p, unsigned threads, std::uint64_t passes) {
  std::vector<double> R(36 * p.n), t(12 * p.n), samples;
  std::vector<unsigned char> counts(p.n);
  for (std::uint64_t pass = 0; pass < passes; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    pnp_p3p_batch(p.n, p.M.data(), p.m.data(), R.data(), t.data(), counts.data(), threads);
    const std::chrono::duration<double, std::nano> elapsed = std::chrono::steady_clock::now() - start;
    samples.push_back(elapsed.count() / static_cast<double>(p.n));
  }
  return median_of(samples);
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t problems = 1000000, passes = 5, reference = 100000, seed = 1;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--problems") problems = u64_value(argc, argv, i, usage);
    else if (arg == "--passes") passes = std::max<std::uint64_t>(1, u64_value(argc, argv, i, usage));
    else if (arg == "--reference-problems") reference = u64_value(argc, argv, i, usage);
    else if (arg == "--seed") seed = u64_value(argc, argv, i, usage);
    else if (arg == "--json") json_path = file_value(argc, argv, i, usage);
    else other_argument(arg, usage);
  }
  if (problems == 0) usage_error("--problems must be positive", usage);

  Rng rng(seed);
  Problems p;
  p.M.reserve(9 * problems);
  p.m.reserve(9 * problems);
  for (std::uint64_t i = 0; i < problems; ++i) {
    const testing::P3PSample s = testing::lambda_twist_sample(rng);
    p.add(s.object_points, s.rays, s.R, s.t);
  }
  const Problems theorem3 = theorem3_problems(seed, reference > 0 ? 1000 : 100);
  const std::size_t ref = static_cast<std::size_t>(std::min(reference, problems));

  std::vector<Row> rows;
  rows.push_back(measure("pnpkit p3p_poses", pnpkit_fast, p, p.n, theorem3, passes));
  if (ref > 0) {
    rows.push_back(measure("pnpkit solve()", pnpkit_full, p, ref, theorem3, passes));
#ifdef PNPKIT_HAVE_OPENCV
    rows.push_back(measure("OpenCV SOLVEPNP_P3P", [](const Problems& q, std::size_t i, Poses& o) {
      opencv_solver(q, i, o, cv::SOLVEPNP_P3P); }, p, ref, theorem3, passes));
    rows.push_back(measure("OpenCV SOLVEPNP_AP3P", [](const Problems& q, std::size_t i, Poses& o) {
      opencv_solver(q, i, o, cv::SOLVEPNP_AP3P); }, p, ref, theorem3, passes));
#endif
  }
  const double batch1 = batch_ns(p, 1, passes), batch2 = batch_ns(p, 2, passes);

  std::cout << "P3P speed: Lambda Twist problems, seed " << seed << ", " << passes << " timed passes\n"
            << "  machine: " << machine_description() << "\n  build:   " << build_description() << "\n\n";
  std::printf("  %-22s %9s %10s %9s %11s %10s %10s\n", "solver", "problems", "ns/solve", "sols/pb", "found", "incorrect",
              "Thm3 found");
  for (const Row& r : rows)
    std::printf("  %-22s %9zu %10.1f %9.4f %11.7f %10lld %10.6f\n", r.name.c_str(), r.problems, r.ns, r.mean_solutions,
                r.found, r.incorrect, r.theorem3_found);
  std::printf("\n  pnp_p3p_batch, %zu problems: 1 thread %.1f ns/problem (%.2f M/s), 2 threads %.1f ns/problem "
              "(%.2f M/s), scaling %.2fx\n",
              p.n, batch1, 1e3 / batch1, batch2, 1e3 / batch2, batch1 / batch2);
  // Each batch_ns pass solves every problem once, on 1 and then 2 threads.
  const long long calls = fast_calls + 2 * static_cast<long long>(passes * p.n);
  std::printf("  p3p_poses calls: %lld (for callgrind: Ir / p3p_poses calls = instructions per solve)\n", calls);

  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << "{\n  \"benchmark\": \"p3p_speed\",\n  \"machine\": " << json_string(machine_description())
        << ",\n  \"build\": " << json_string(build_description()) << ",\n  \"seed\": " << seed
        << ",\n  \"passes\": " << passes << ",\n  \"solvers\": [\n";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const Row& r = rows[k];
      out << "    {\"name\": " << json_string(r.name) << ", \"problems\": " << r.problems
          << ", \"median_ns_per_solve\": " << json_number(r.ns) << ", \"mean_solutions\": " << json_number(r.mean_solutions)
          << ", \"found_ratio\": " << json_number(r.found) << ", \"incorrect\": " << r.incorrect
          << ", \"theorem3_found_ratio\": " << json_number(r.theorem3_found) << "}" << (k + 1 < rows.size() ? "," : "")
          << "\n";
    }
    out << "  ],\n  \"batch\": {\"problems\": " << p.n << ", \"ns_per_problem_1_thread\": " << json_number(batch1)
        << ", \"ns_per_problem_2_threads\": " << json_number(batch2) << ", \"scaling_2_threads\": "
        << json_number(batch1 / batch2) << "}\n}\n";
    report_json(json_path, static_cast<bool>(out));
  }
  return 0;
}
