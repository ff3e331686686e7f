// P3P accuracy benchmark: a report, not a test (not registered with ctest; exit code 0).
//
// Over N random problems from the Lambda Twist generator (tests/generators.hpp: image points
// uniform in [-1,1]^2, depths uniform in [0.1,10], R uniform on SO(3), t uniform in [-10,10]^3),
// it calls pnpkit::solve(Problem, Options{}) and reports, for the rotation-based set (Def 2):
//   - ground truth found ratio: some solution has rotation error < 1e-6 rad      target >= 0.999999
//   - incorrect solutions: ray-angle residual, recomputed here from the input,
//     largest angle between m_i and R M_i + t, above 1e-8 rad                      target 0
//   - rotation error of the best solution per problem, over problems where the truth was found:
//     median (target <= 1e-13), 99th percentile, max
//   - mean number of solutions per problem and the histogram of counts 0..4
//   - problems where solve() returned an error
//   - the indices and seeds of up to 10 failing problems, with how to replay them.
//
// Every problem i has its own seed, problem_seed(S, i); `--replay SEED` rebuilds that one problem
// and prints its rays, points, true pose and everything solve() returned.
//
// Usage: pnpkit_bench_p3p_accuracy [--problems N] [--seed S] [--json FILE] [--dump K]
//                                  [--replay SEED]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "bench_common.hpp"
#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

namespace {

using namespace pnpkit::bench;  // seeds, machine, statistics, parse_u64, JSON (bench_common.hpp)
using pnpkit::Mat3;
using pnpkit::Vec3;
using pnpkit::testing::P3PSample;
using pnpkit::testing::Rng;

constexpr double kFoundThreshold = 1e-6;       // rad, rotation error
constexpr double kIncorrectThreshold = 1e-8;   // rad, ray-angle residual
constexpr double kTargetFoundRatio = 0.999999;
constexpr double kTargetMedian = 1e-13;        // rad
constexpr std::size_t kMaxFailuresListed = 10;
constexpr std::size_t kMaxErrorMessages = 5;
constexpr int kHistogramBins = 5;              // counts 0..4; bin 5 holds "more than 4"

// A per-problem seed from the run seed and the index (SplitMix64), so any problem replays alone.
std::uint64_t problem_seed(std::uint64_t run_seed, std::uint64_t index) {
  return splitmix64(run_seed ^ splitmix64(index));
}

P3PSample make_sample(std::uint64_t seed) {
  Rng rng(seed);
  return pnpkit::testing::lambda_twist_sample(rng);
}

// Angle between two vectors, accurate near 0 and pi.
double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The bench's own residual: largest angle between m_i and R M_i + t. NaN in, +inf out.
double ray_angle_residual(const P3PSample& s, const Mat3& R, const Vec3& t) {
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const double a = angle_between(s.rays[i], R * s.object_points[i] + t);
    if (!(a <= worst)) worst = std::isnan(a) ? std::numeric_limits<double>::infinity() : a;
  }
  return worst;
}

double safe_rotation_error(const Mat3& a, const Mat3& b) {
  const double e = pnpkit::testing::rotation_error(a, b);
  return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
}

// --- diagnostics of a sample's conditioning, used when a problem fails ----------------------
struct Conditioning {
  double jacobian_cond = 0;  // cond of d(2.1)/dX at the true distances
  double cylinder = 0;       // (rho_O - rho) / rho: 0 on the danger cylinder
  double min_ray_angle = 0;  // smallest theta_ij, rad
  double min_side = 0, max_side = 0;
};

Conditioning conditioning(const P3PSample& s) {
  Conditioning c;
  std::array<double, 3> X{};
  for (int i = 0; i < 3; ++i) X[i] = (s.R * s.object_points[i] + s.t).norm();
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  c.min_ray_angle = std::numeric_limits<double>::infinity();
  c.min_side = std::numeric_limits<double>::infinity();
  for (int r = 0; r < 3; ++r) {
    const int i = pairs[r][0], j = pairs[r][1];
    const double cij = s.rays[i].normalized().dot(s.rays[j].normalized());
    J(r, i) = 2 * X[i] - 2 * X[j] * cij;
    J(r, j) = 2 * X[j] - 2 * X[i] * cij;
    c.min_ray_angle = std::min(c.min_ray_angle, angle_between(s.rays[i], s.rays[j]));
    const double side = (s.object_points[i] - s.object_points[j]).norm();
    c.min_side = std::min(c.min_side, side);
    c.max_side = std::max(c.max_side, side);
  }
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(J).singularValues();
  c.jacobian_cond = sv(2) > 0 ? sv(0) / sv(2) : std::numeric_limits<double>::infinity();

  const Vec3 a = s.object_points[1] - s.object_points[0];
  const Vec3 b = s.object_points[2] - s.object_points[0];
  const Vec3 axb = a.cross(b);
  const Vec3 centre =
      s.object_points[0] + (a.squaredNorm() * b - b.squaredNorm() * a).cross(axb) / (2 * axb.squaredNorm());
  const double rho = (s.object_points[0] - centre).norm();
  const Vec3 n = axb.normalized();
  const Vec3 O = -s.R.transpose() * s.t;
  const Vec3 in_plane = (O - centre) - (O - centre).dot(n) * n;
  c.cylinder = (in_plane.norm() - rho) / rho;
  return c;
}

// --- the report ------------------------------------------------------------------------------
struct Failure {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;
  std::string reason;
  double best_error = 0;
  double worst_residual = 0;
  int count = 0;
};

struct Stats {
  std::uint64_t problems = 0;
  std::uint64_t run_seed = 0;
  std::uint64_t solve_errors = 0;
  std::vector<std::string> error_messages;
  std::uint64_t found = 0;
  std::uint64_t not_found_no_solution = 0;   // no rotation solution returned at all
  std::uint64_t not_found_far = 0;           // solutions, but none within kFoundThreshold
  std::uint64_t solutions = 0;
  std::uint64_t incorrect = 0;
  std::uint64_t problems_with_incorrect = 0;
  std::uint64_t not_rotation = 0;            // |R^T R - I| > 1e-8 or det R < 0 in the Def 2 set
  std::uint64_t def1_def2_mismatch = 0;      // Theorem 1: the counts must agree for P3P
  std::uint64_t histogram[kHistogramBins + 1] = {};
  std::vector<double> best_errors;           // over problems where found
  std::vector<double> translation_errors;    // |t - t_true| / |t_true| of the same solution
  double worst_incorrect_residual = 0;
  double worst_found_error = -1;             // the problem behind the max rotation error
  std::uint64_t worst_found_index = 0, worst_found_seed = 0;
  std::vector<Failure> failures;
  std::uint64_t failing_problems = 0;
  double seconds = 0;
};

void print_matrix(std::ostream& os, const char* name, const Mat3& M) {
  os << "    " << name << " = [";
  for (int r = 0; r < 3; ++r) {
    os << (r ? "; " : "") << M(r, 0) << ", " << M(r, 1) << ", " << M(r, 2);
  }
  os << "]\n";
}
void print_vector(std::ostream& os, const char* name, const Vec3& v) {
  os << "    " << name << " = (" << v(0) << ", " << v(1) << ", " << v(2) << ")\n";
}

// Everything about one problem: input, truth, conditioning and what solve() returned.
void dump_problem(std::ostream& os, std::uint64_t seed, const std::string& label) {
  const P3PSample s = make_sample(seed);
  const auto flags = os.flags();
  const auto prec = os.precision();
  os << std::setprecision(17);
  os << "\n--- " << label << " (problem seed " << hex(seed) << ") ---\n";
  os << "  input (normalized image points m_i = (u, v, 1), control points M_i):\n";
  for (int i = 0; i < 3; ++i) {
    os << "    m" << i + 1 << " = (" << s.rays[i](0) << ", " << s.rays[i](1) << ", 1)"
       << "    M" << i + 1 << " = (" << s.object_points[i](0) << ", " << s.object_points[i](1) << ", "
       << s.object_points[i](2) << ")\n";
  }
  os << "  truth:\n";
  print_matrix(os, "R", s.R);
  print_vector(os, "t", s.t);
  const Vec3 depths((s.R * s.object_points[0] + s.t).z(), (s.R * s.object_points[1] + s.t).z(),
                    (s.R * s.object_points[2] + s.t).z());
  print_vector(os, "depths x_i", depths);
  print_vector(os, "centre O", -s.R.transpose() * s.t);
  const Conditioning c = conditioning(s);
  os << std::setprecision(6);
  os << "  conditioning: cond(d(2.1)/dX) = " << c.jacobian_cond
     << ", (rho_O - rho)/rho = " << c.cylinder << " (0 = danger cylinder)"
     << ", min ray angle = " << c.min_ray_angle << " rad, sides in [" << c.min_side << ", "
     << c.max_side << "]\n";
  os << std::setprecision(17);

  const pnpkit::Problem problem = pnpkit::testing::normalized_problem(s);
  const auto out = pnpkit::solve(problem, pnpkit::Options{});
  if (!out.ok()) {
    os << "  solve() error: " << pnpkit::status_name(out.error.status) << ": " << out.error.message << "\n";
    os.flags(flags);
    os.precision(prec);
    return;
  }
  const pnpkit::Result& r = out.value;
  os << "  solve(): configuration points=" << pnpkit::point_configuration_name(r.configuration.points)
     << " rays=" << pnpkit::ray_configuration_name(r.configuration.rays);
  for (const auto& note : r.configuration.notes) os << "\n    note: " << note;
  os << "\n  distance (Def 1): " << r.distance.count() << " solution(s)\n";
  for (std::size_t k = 0; k < r.distance.solutions.size(); ++k) {
    const auto& d = r.distance.solutions[k];
    os << "    [" << k << "] X = (";
    for (std::size_t i = 0; i < d.distances.size(); ++i) os << (i ? ", " : "") << d.distances[i];
    os << ") y2 = " << d.y2 << " y3 = " << d.y3 << " residual = " << d.residual
       << " case " << pnpkit::case_name(d.p3p_case) << "\n";
  }
  os << "  true distances X = (" << (s.R * s.object_points[0] + s.t).norm() << ", "
     << (s.R * s.object_points[1] + s.t).norm() << ", " << (s.R * s.object_points[2] + s.t).norm()
     << "), true y2 = " << depths(1) / depths(0) << " y3 = " << depths(2) / depths(0) << "\n";
  os << "  rotation (Def 2): " << r.rotation.count() << " solution(s)\n";
  for (std::size_t k = 0; k < r.rotation.solutions.size(); ++k) {
    const auto& p = r.rotation.solutions[k];
    os << "    [" << k << "] case " << pnpkit::case_name(p.p3p_case) << ", y2 = " << p.y2 << ", y3 = " << p.y3
       << "\n";
    print_matrix(os, "  R", p.R);
    print_vector(os, "  t", p.t);
    os << "        depths = (";
    for (std::size_t i = 0; i < p.depths.size(); ++i) os << (i ? ", " : "") << p.depths[i];
    os << ")\n        residual reported = " << p.residual
       << ", recomputed = " << ray_angle_residual(s, p.R, p.t)
       << ", rotation error vs truth = " << safe_rotation_error(p.R, s.R)
       << ", |t - t_true| = " << (p.t - s.t).norm() << ", det = " << p.R.determinant() << "\n";
  }
  os.flags(flags);
  os.precision(prec);
}

struct Summary {
  double found_ratio, median, p99, max, mean_solutions, t_median;
  bool found_met, incorrect_met, median_met;
};

Summary summarize(Stats& st) {
  Summary s{};
  std::sort(st.best_errors.begin(), st.best_errors.end());
  std::sort(st.translation_errors.begin(), st.translation_errors.end());
  const double n = st.problems ? static_cast<double>(st.problems) : 1.0;
  s.found_ratio = static_cast<double>(st.found) / n;
  s.median = median(st.best_errors);
  s.p99 = quantile(st.best_errors, 0.99);
  s.max = st.best_errors.empty() ? std::numeric_limits<double>::quiet_NaN() : st.best_errors.back();
  s.t_median = median(st.translation_errors);
  const std::uint64_t solved = st.problems - st.solve_errors;
  s.mean_solutions = solved ? static_cast<double>(st.solutions) / static_cast<double>(solved) : 0.0;
  s.found_met = s.found_ratio >= kTargetFoundRatio;
  s.incorrect_met = st.incorrect == 0;
  s.median_met = std::isfinite(s.median) && s.median <= kTargetMedian;
  return s;
}

bool write_json(const std::string& path, const Stats& st, const Summary& s) {
  std::ofstream out(path);
  if (!out) return false;
  const auto yes = [](bool b) { return b ? "true" : "false"; };
  out << "{\n";
  out << "  \"benchmark\": \"p3p_accuracy\",\n";
  out << "  \"generator\": \"lambda_twist_sample\",\n";
  out << "  \"pnpkit_version\": " << json_string(PNP_VERSION_STRING) << ",\n";
  out << "  \"problems\": " << st.problems << ",\n";
  out << "  \"seed\": " << json_string(std::to_string(st.run_seed)) << ",\n";
  out << "  \"machine\": {\"cpu\": " << json_string(cpu_model()) << ", \"nproc\": " << cpu_count() << "},\n";
  out << "  \"compiler\": " << json_string(compiler()) << ",\n";
  out << "  \"build_type\": " << json_string(PNPKIT_BENCH_BUILD_TYPE) << ",\n";
  out << "  \"seconds\": " << json_number(st.seconds) << ",\n";
  out << "  \"solve_errors\": {\"count\": " << st.solve_errors << ", \"first_messages\": [";
  for (std::size_t i = 0; i < st.error_messages.size(); ++i)
    out << (i ? ", " : "") << json_string(st.error_messages[i]);
  out << "]},\n";
  out << "  \"ground_truth_found\": {\"count\": " << st.found << ", \"ratio\": " << json_number(s.found_ratio)
      << ", \"threshold_rad\": " << json_number(kFoundThreshold) << ", \"target\": "
      << json_number(kTargetFoundRatio) << ", \"met\": " << yes(s.found_met)
      << ", \"missed_no_solution\": " << st.not_found_no_solution << ", \"missed_far\": " << st.not_found_far
      << "},\n";
  out << "  \"incorrect_solutions\": {\"count\": " << st.incorrect << ", \"problems\": "
      << st.problems_with_incorrect << ", \"threshold_rad\": " << json_number(kIncorrectThreshold)
      << ", \"worst_residual\": " << json_number(st.worst_incorrect_residual)
      << ", \"target\": 0, \"met\": " << yes(s.incorrect_met) << "},\n";
  out << "  \"rotation_error\": {\"over_problems\": " << st.best_errors.size()
      << ", \"median\": " << json_number(s.median) << ", \"p99\": " << json_number(s.p99)
      << ", \"max\": " << json_number(s.max) << ", \"max_index\": " << st.worst_found_index
      << ", \"max_seed\": " << json_string(hex(st.worst_found_seed))
      << ", \"target_median\": " << json_number(kTargetMedian)
      << ", \"met\": " << yes(s.median_met) << "},\n";
  out << "  \"relative_translation_error_median\": " << json_number(s.t_median) << ",\n";
  out << "  \"solutions_per_problem\": {\"mean\": " << json_number(s.mean_solutions) << ", \"histogram\": {";
  for (int k = 0; k < kHistogramBins; ++k) out << (k ? ", " : "") << "\"" << k << "\": " << st.histogram[k];
  out << ", \"more\": " << st.histogram[kHistogramBins] << "}},\n";
  out << "  \"not_rotation_matrices\": " << st.not_rotation << ",\n";
  out << "  \"def1_def2_count_mismatch\": " << st.def1_def2_mismatch << ",\n";
  out << "  \"failing_problems\": " << st.failing_problems << ",\n";
  out << "  \"failing\": [";
  for (std::size_t i = 0; i < st.failures.size(); ++i) {
    const Failure& f = st.failures[i];
    out << (i ? ",\n" : "\n") << "    {\"index\": " << f.index << ", \"seed\": " << json_string(hex(f.seed))
        << ", \"reason\": " << json_string(f.reason) << ", \"count\": " << f.count
        << ", \"best_rotation_error\": " << json_number(f.best_error)
        << ", \"worst_residual\": " << json_number(f.worst_residual) << "}";
  }
  out << (st.failures.empty() ? "]\n" : "\n  ]\n");
  out << "}\n";
  return static_cast<bool>(out);
}

void usage(std::ostream& os) {
  os << "usage: pnpkit_bench_p3p_accuracy [--problems N] [--seed S] [--json FILE] [--dump K]\n"
        "                                 [--replay SEED]\n"
        "  --problems N   number of random problems (default 1000000)\n"
        "  --seed S       run seed; problem i uses problem_seed(S, i) (default 1)\n"
        "  --json FILE    also write a JSON summary to FILE\n"
        "  --dump K       print full details of the first K failing problems (default 3)\n"
        "  --replay SEED  rebuild one problem from its problem seed (as listed) and print it\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t problems = 1000000;
  std::uint64_t run_seed = 1;
  std::uint64_t dump = 3;
  std::string json_path;
  bool replay = false;
  std::uint64_t replay_seed = 0;

  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--problems") {
      problems = u64_value(argc, argv, i, usage);
    } else if (arg == "--seed") {
      run_seed = u64_value(argc, argv, i, usage);
    } else if (arg == "--dump") {
      dump = u64_value(argc, argv, i, usage);
    } else if (arg == "--replay") {
      replay_seed = u64_value(argc, argv, i, usage);
      replay = true;
    } else if (arg == "--json") {
      json_path = file_value(argc, argv, i, usage);
    } else {
      other_argument(arg, usage);
    }
  }

  if (replay) {
    dump_problem(std::cout, replay_seed, "replay");
    return 0;
  }

  Stats st;
  st.problems = problems;
  st.run_seed = run_seed;
  st.best_errors.reserve(static_cast<std::size_t>(problems));
  st.translation_errors.reserve(static_cast<std::size_t>(problems));
  const pnpkit::Options options{};

  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t index = 0; index < problems; ++index) {
    const std::uint64_t seed = problem_seed(run_seed, index);
    const P3PSample s = make_sample(seed);
    const pnpkit::Problem problem = pnpkit::testing::normalized_problem(s);
    const auto out = pnpkit::solve(problem, options);

    std::string reason;
    double best = std::numeric_limits<double>::infinity();
    double worst_residual = 0;
    int count = 0;
    if (!out.ok()) {
      ++st.solve_errors;
      if (st.error_messages.size() < kMaxErrorMessages) {
        st.error_messages.push_back("problem " + std::to_string(index) + " (seed " + hex(seed) + "): " +
                                    pnpkit::status_name(out.error.status) + ": " + out.error.message);
      }
      reason = std::string("error: ") + pnpkit::status_name(out.error.status);
    } else {
      const auto& rot = out.value.rotation.solutions;
      count = static_cast<int>(rot.size());
      st.solutions += rot.size();
      ++st.histogram[std::min(count, kHistogramBins)];
      if (out.value.distance.count() != count) ++st.def1_def2_mismatch;
      std::uint64_t bad_here = 0;
      const pnpkit::PoseSolution* best_solution = nullptr;
      for (const auto& p : rot) {
        const double res = ray_angle_residual(s, p.R, p.t);
        worst_residual = std::max(worst_residual, res);
        if (!(res <= kIncorrectThreshold)) {
          ++bad_here;
          st.worst_incorrect_residual = std::max(st.worst_incorrect_residual, res);
        }
        if (!((p.R.transpose() * p.R - Mat3::Identity()).norm() <= 1e-8) || !(p.R.determinant() > 0))
          ++st.not_rotation;
        const double e = safe_rotation_error(p.R, s.R);
        if (e < best) {
          best = e;
          best_solution = &p;
        }
      }
      st.incorrect += bad_here;
      if (bad_here) {
        ++st.problems_with_incorrect;
        reason = std::to_string(bad_here) + " incorrect";
      }
      if (best < kFoundThreshold) {
        ++st.found;
        st.best_errors.push_back(best);
        if (best > st.worst_found_error) {
          st.worst_found_error = best;
          st.worst_found_index = index;
          st.worst_found_seed = seed;
        }
        st.translation_errors.push_back((best_solution->t - s.t).norm() / s.t.norm());
      } else {
        if (rot.empty()) {
          ++st.not_found_no_solution;
        } else {
          ++st.not_found_far;
        }
        reason += std::string(reason.empty() ? "" : ", ") + "truth not found";
      }
    }
    if (!reason.empty()) {
      ++st.failing_problems;
      if (st.failures.size() < kMaxFailuresListed) {
        st.failures.push_back(Failure{index, seed, reason, best, worst_residual, count});
      }
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Summary s = summarize(st);
  const auto met = [](bool b) { return b ? "met" : "NOT MET"; };

  std::cout << "pnpkit " << PNP_VERSION_STRING << " P3P accuracy benchmark\n";
  std::cout << "  machine   : " << machine_description() << "\n";
  std::cout << "  compiler  : " << build_description() << "\n";
  std::cout << "  generator : lambda_twist_sample (tests/generators.hpp), run seed " << run_seed
            << ", problem i uses splitmix64(seed ^ splitmix64(i))\n";
  std::cout << "  solve     : pnpkit::solve(Problem, Options{}), rotation set (Def 2)\n";
  std::cout << "  problems  : " << problems << " in " << std::fixed << std::setprecision(2) << st.seconds
            << " s (" << std::setprecision(3)
            << (problems ? 1e6 * st.seconds / static_cast<double>(problems) : 0.0)
            << " us per problem, single thread, including generation)\n\n";
  std::cout << std::defaultfloat;

  const auto sci = [](double v) {
    std::ostringstream os;
    os << std::scientific << std::setprecision(3) << v;
    return os.str();
  };
  std::cout << std::left;
  std::cout << "  " << std::setw(44) << "measure" << std::setw(22) << "value" << std::setw(16) << "target"
            << "status\n";
  std::cout << "  " << std::string(90, '-') << "\n";
  {
    std::ostringstream v;
    v << std::fixed << std::setprecision(7) << s.found_ratio;
    std::cout << "  " << std::setw(44) << "ground truth found ratio (rot err < 1e-6)" << std::setw(22) << v.str()
              << std::setw(16) << ">= 0.999999" << met(s.found_met) << "\n";
  }
  std::cout << "  " << std::setw(44) << "  found / problems" << std::setw(22)
            << (std::to_string(st.found) + " / " + std::to_string(problems)) << "\n";
  std::cout << "  " << std::setw(44) << "  missed: no solution / none close" << std::setw(22)
            << (std::to_string(st.not_found_no_solution) + " / " + std::to_string(st.not_found_far)) << "\n";
  std::cout << "  " << std::setw(44) << "incorrect solutions (residual > 1e-8 rad)" << std::setw(22)
            << st.incorrect << std::setw(16) << "0" << met(s.incorrect_met) << "\n";
  std::cout << "  " << std::setw(44) << "  in problems / worst residual" << std::setw(22)
            << (std::to_string(st.problems_with_incorrect) + " / " +
                (st.incorrect ? sci(st.worst_incorrect_residual) : std::string("-")))
            << "\n";
  std::cout << "  " << std::setw(44) << "median rotation error, best solution (rad)" << std::setw(22)
            << sci(s.median) << std::setw(16) << "<= 1e-13" << met(s.median_met) << "\n";
  std::cout << "  " << std::setw(44) << "99th percentile rotation error (rad)" << std::setw(22) << sci(s.p99)
            << "\n";
  std::cout << "  " << std::setw(44) << "max rotation error where found (rad)" << std::setw(22) << sci(s.max)
            << "\n";
  if (!st.best_errors.empty()) {
    std::cout << "  " << std::setw(44) << "  max at problem index / seed" << std::setw(22)
              << (std::to_string(st.worst_found_index) + " / " + hex(st.worst_found_seed)) << "\n";
  }
  std::cout << "  " << std::setw(44) << "median relative translation error" << std::setw(22)
            << sci(s.t_median) << "\n";
  {
    std::ostringstream v;
    v << std::fixed << std::setprecision(4) << s.mean_solutions;
    std::cout << "  " << std::setw(44) << "mean solutions per problem (Def 2)" << std::setw(22) << v.str() << "\n";
  }
  for (int k = 0; k <= kHistogramBins; ++k) {
    if (k == kHistogramBins && st.histogram[k] == 0) break;
    const std::string label = k < kHistogramBins ? "  problems with " + std::to_string(k) + " solution(s)"
                                                 : std::string("  problems with > 4 solutions (bound 4!)");
    std::ostringstream v;
    v << st.histogram[k] << " (" << std::fixed << std::setprecision(3)
      << 100.0 * static_cast<double>(st.histogram[k]) / static_cast<double>(problems ? problems : 1) << "%)";
    std::cout << "  " << std::setw(44) << label << std::setw(22) << v.str() << "\n";
  }
  std::cout << "  " << std::setw(44) << "problems where solve() returned an error" << std::setw(22)
            << st.solve_errors << "\n";
  std::cout << "  " << std::setw(44) << "Def 2 R not a rotation (tol 1e-8)" << std::setw(22)
            << st.not_rotation << "\n";
  std::cout << "  " << std::setw(44) << "Def 1 count != Def 2 count (Theorem 1)" << std::setw(22)
            << st.def1_def2_mismatch << "\n";
  std::cout << std::right;

  for (const auto& m : st.error_messages) std::cout << "    error: " << m << "\n";

  std::cout << "\n  targets: " << ((s.found_met && s.incorrect_met && s.median_met) ? "ALL MET" : "NOT ALL MET")
            << "\n";
  if (st.failing_problems) {
    std::cout << "\n  failing problems: " << st.failing_problems << " (first " << st.failures.size() << " listed)\n";
    for (const Failure& f : st.failures) {
      const Conditioning c = conditioning(make_sample(f.seed));
      std::cout << "    index " << f.index << ", seed " << hex(f.seed) << ": " << f.reason << "; " << f.count
                << " solution(s), best rot err " << sci(f.best_error) << ", worst residual "
                << sci(f.worst_residual) << ", cond " << sci(c.jacobian_cond) << ", cylinder "
                << sci(c.cylinder) << "\n";
    }
    std::cout << "    replay one with: pnpkit_bench_p3p_accuracy --replay SEED\n";
    for (std::size_t k = 0; k < st.failures.size() && k < dump; ++k) {
      dump_problem(std::cout, st.failures[k].seed, "failing problem index " + std::to_string(st.failures[k].index));
    }
  }

  if (!json_path.empty()) report_json(json_path, write_json(json_path, st, s));
  return 0;
}
