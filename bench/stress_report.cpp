// The numerical stress report (issue 6): how accuracy falls off near each degeneracy, for the
// families of tests/configurations.hpp (stress_scene), which tests/test_stress.cpp asserts on.
//
// Per family, parameter and solver: median and largest rotation error of the pose nearest the
// truth (over the problems where the solver gave a pose), the fraction of problems whose truth is
// found (a pose within 1e-6 rad), the incorrect poses (largest ray angle residual above 1e-8 rad,
// or R not a rotation to 1e-8: p3p_speed's measure), and for pnpkit's solve() the fraction flagged
// ill_conditioned and the median condition_number. Solvers: pnpkit solve() (Def 2 set) and, for
// n = 3, p3p_poses; with OpenCV, solveP3P (SOLVEPNP_P3P, SOLVEPNP_AP3P) for n = 3 and solvePnP
// (ITERATIVE, SQPNP, EPNP) for n >= 4, on the problems whose points are all in front of the
// camera (the both-hemispheres family has none), given as normalized image points.
//
// Usage: pnpkit_bench_stress [--problems N] [--seed S] [--json FILE]
// Defaults: 1000 problems per family and parameter, seed 1.
#include <functional>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "configurations.hpp"
#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

#ifdef PNPKIT_HAVE_OPENCV
#include "bench_opencv.hpp"
#endif

namespace {

using namespace pnpkit;
using namespace pnpkit::bench;
using namespace pnpkit::testing;

constexpr double kIncorrect = 1e-8;

void usage(std::ostream& os) { os << "usage: pnpkit_bench_stress [--problems N] [--seed S] [--json FILE]\n"; }

// One solver's figures over one cell (family, parameter).
struct Figures {
  long problems = 0, found = 0, incorrect = 0, flagged = 0;
  std::vector<double> errors, conditions;  // best rotation error where a pose came back; condition numbers
  void add(const PoseTally& t) {
    ++problems;
    found += t.found();
    incorrect += t.incorrect;
    if (t.count > 0) errors.push_back(t.best_rotation_error);
  }
};

// A solver: its poses for the scene into the tally; false where it does not take the scene.
using Solver = std::function<bool(const StressScene&, PoseTally&, Figures&)>;

bool pnpkit_solve(const StressScene& s, PoseTally& tally, Figures& figures) {
  const Outcome<Result> r = solve(bearing_problem(s));
  if (r.ok()) {
    for (const PoseSolution& p : r.value.rotation.solutions) tally.add(s, p.R, p.t, kIncorrect);
    figures.flagged += r.value.configuration.ill_conditioned;
    figures.conditions.push_back(r.value.configuration.condition_number);
  }
  return true;
}

bool pnpkit_fast(const StressScene& s, PoseTally& tally, Figures&) {
  P3PPoses poses;
  if (p3p_poses({s.M[0], s.M[1], s.M[2]}, {s.bearings[0], s.bearings[1], s.bearings[2]}, poses) == Status::ok)
    for (int k = 0; k < poses.count; ++k) tally.add(s, poses.R[k], poses.t[k], kIncorrect);
  return true;
}

#ifdef PNPKIT_HAVE_OPENCV
CvInput cv_input(const StressScene& s) { return to_cv(s.M, normalized_image_points(s), Intrinsics{}); }

Solver opencv_p3p(int flags) {
  return [flags](const StressScene& s, PoseTally& tally, Figures&) {
    if (!in_front(s)) return false;
    const CvInput in = cv_input(s);
    std::vector<cv::Mat> rvecs, tvecs;
    try {
      cv::solveP3P(in.object, in.image, in.K, in.dist, rvecs, tvecs, flags);
    } catch (const cv::Exception&) {
      return true;  // no pose
    }
    for (size_t k = 0; k < rvecs.size(); ++k) {
      Mat3 R;
      Vec3 t;
      if (from_cv(rvecs[k], tvecs[k], R, t)) tally.add(s, R, t, kIncorrect);
    }
    return true;
  };
}

Solver opencv_pnp(int flags) {
  return [flags](const StressScene& s, PoseTally& tally, Figures&) {
    if (!in_front(s)) return false;
    const CvInput in = cv_input(s);
    cv::Mat rvec, tvec;
    try {
      if (!cv::solvePnP(in.object, in.image, in.K, in.dist, rvec, tvec, false, flags)) return true;
    } catch (const cv::Exception&) {
      return true;  // refused (e.g. ITERATIVE's DLT needs 6 non-coplanar points)
    }
    Mat3 R;
    Vec3 t;
    if (from_cv(rvec, tvec, R, t)) tally.add(s, R, t, kIncorrect);
    return true;
  };
}
#endif

std::vector<std::pair<std::string, Solver>> solvers_for(int n) {
  std::vector<std::pair<std::string, Solver>> out{{"pnpkit solve", pnpkit_solve}};
  if (n == 3) out.emplace_back("pnpkit p3p_poses", pnpkit_fast);
#ifdef PNPKIT_HAVE_OPENCV
  if (n == 3) {
    out.emplace_back("cv P3P", opencv_p3p(cv::SOLVEPNP_P3P));
    out.emplace_back("cv AP3P", opencv_p3p(cv::SOLVEPNP_AP3P));
  } else {
    out.emplace_back("cv ITERATIVE", opencv_pnp(cv::SOLVEPNP_ITERATIVE));
    out.emplace_back("cv SQPNP", opencv_pnp(cv::SOLVEPNP_SQPNP));
    out.emplace_back("cv EPNP", opencv_pnp(cv::SOLVEPNP_EPNP));
  }
#endif
  return out;
}

std::string parameter_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", p);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const RunOptions run = run_options(argc, argv, 1000, usage);
  if (run.problems == 0) usage_error("--problems must be positive", usage);
  std::cout << "Numerical stress report: " << run.problems << " problems per family and parameter, seed " << run.seed
            << "\n  machine: " << machine_description() << "\n  build:   " << build_description()
            << "\n  found: a pose within 1e-6 rad of the true rotation; incorrect: a pose whose largest ray angle"
               " exceeds 1e-8 rad, or whose R^T R - I does\n\n";
  std::printf("  %-22s %-10s %-17s %9s %9s %9s %9s %9s %9s\n", "family", "parameter", "solver", "med err", "max err",
              "found", "incorrect", "flagged", "med cond");
  std::vector<std::string> rows;
  for (const StressFamily& f : stress_families()) {
    const auto solvers = solvers_for(f.n);
    for (double p : f.parameters) {
      // One stream per cell, from the run seed and the cell's name: any cell replays alone.
      Rng rng(splitmix64(run.seed ^ seed_from(std::string(f.name) + " " + parameter_text(p))));
      std::vector<Figures> figures(solvers.size());
      for (std::uint64_t k = 0; k < run.problems; ++k) {
        const StressScene s = stress_scene(rng, f.kind, p);
        for (size_t j = 0; j < solvers.size(); ++j) {
          PoseTally tally;
          if (solvers[j].second(s, tally, figures[j])) figures[j].add(tally);
        }
      }
      for (size_t j = 0; j < solvers.size(); ++j) {
        Figures& g = figures[j];
        if (g.problems == 0) continue;
        std::sort(g.errors.begin(), g.errors.end());
        const auto ratio = [&](long count) { return static_cast<double>(count) / static_cast<double>(g.problems); };
        const double max_error = g.errors.empty() ? NAN : g.errors.back();
        const bool own = j == 0;  // the flag and condition number are solve()'s
        std::printf("  %-22s %-10s %-17s %9.1e %9.1e %9.4f %9ld", f.name, parameter_text(p).c_str(), solvers[j].first.c_str(),
                    median(g.errors), max_error, ratio(g.found), g.incorrect);
        if (own) std::printf(" %9.4f %9.1e", ratio(g.flagged), median_of(g.conditions));
        std::printf("\n");
        std::string row = "{\"family\": " + json_string(f.name) + ", \"n\": " + std::to_string(f.n) +
                          ", \"parameter_name\": " + json_string(f.parameter) + ", \"parameter\": " + json_number(p) +
                          ", \"solver\": " + json_string(solvers[j].first) + ", \"problems\": " + std::to_string(g.problems) +
                          ", \"median_rotation_error\": " + json_number(median(g.errors)) +
                          ", \"max_rotation_error\": " + json_number(max_error) +
                          ", \"found_ratio\": " + json_number(ratio(g.found)) + ", \"incorrect\": " + std::to_string(g.incorrect);
        if (own)
          row += ", \"flagged_ratio\": " + json_number(ratio(g.flagged)) +
                 ", \"median_condition_number\": " + json_number(median_of(g.conditions));
        rows.push_back(row + "}");
      }
    }
  }
  if (!run.json_path.empty()) report_json(run.json_path, write_json_report(run.json_path, "stress_report", run, {}, rows));
  return 0;
}
