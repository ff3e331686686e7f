// n-point solve time against OpenCV: a report, not a test (not registered with ctest).
//
// Problems: outlier_scene of tests/generators.hpp without outliers (f = 800, 640 x 480, depths in
// [4, 8]), n in {10, 100, 1000}, noise-free and with sigma = 1 px; problem (n, sigma, i) has its own
// seed. Methods, on the same problems in the same run, one thread:
//   solve      pnpkit::solve(problem): the exact route with all three sets, least_squares[0]
//   lsq        pnpkit::solve_least_squares(problem): the least-squares answer alone
//   sqpnp      cv::solvePnP(..., SOLVEPNP_SQPNP)   (only with PNPKIT_HAVE_OPENCV)
//   epnp       cv::solvePnP(..., SOLVEPNP_EPNP)
// Per setting and method: median time (steady_clock around the call; input conversion outside),
// median and 95th-percentile rotation error (degrees), failures, and the median time over SQPnP's.
// Target (issue 5): lsq at most 0.5x SQPnP's time at equal or better accuracy.
//
// Usage: pnpkit_bench_pnp_speed [--problems P] [--seed S] [--json FILE]
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

#ifdef PNPKIT_HAVE_OPENCV
#include "bench_opencv.hpp"
#endif

namespace {

using namespace pnpkit::bench;
using pnpkit::Mat3;
using pnpkit::Vec3;

constexpr double kDeg = 180 / 3.14159265358979323846;
const int kSizes[] = {10, 100, 1000};
const double kSigmas[] = {0, 1};

struct Record {
  std::string method;
  int n = 0;
  double sigma = 0;
  std::uint64_t failures = 0;
  std::vector<double> micros, rot_deg;
  double med_us = 0, med_rot = 0, p95_rot = 0;
};

using Clock = std::chrono::steady_clock;
double micros(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

// Times call(R) (true when it gave a pose R) and scores R against the truth.
template <class Call>
void timed(Record& r, const Mat3& truth, Call&& call) {
  Mat3 R;
  const auto start = Clock::now();
  bool ok = false;
  try {
    ok = call(R);
  } catch (const std::exception&) {
    ok = false;
  }
  r.micros.push_back(micros(start, Clock::now()));
  if (!ok || !R.allFinite()) {
    ++r.failures;
    return;
  }
  r.rot_deg.push_back(pnpkit::testing::rotation_error(R, truth) * kDeg);
}

void usage(std::ostream& os) {
  os << "usage: pnpkit_bench_pnp_speed [--problems P] [--seed S] [--json FILE]\n"
        "  --problems P   problems per setting (default 300)\n"
        "  --seed S       run seed (default 1)\n"
        "  --json FILE    also write a JSON summary to FILE\n";
}

std::string json_row(const Record& r) {
  return "{\"n\": " + std::to_string(r.n) + ", \"sigma_px\": " + json_number(r.sigma) + ", \"method\": " +
         json_string(r.method) + ", \"median_time_us\": " + json_number(r.med_us) +
         ", \"median_rotation_error_deg\": " + json_number(r.med_rot) + ", \"p95_rotation_error_deg\": " +
         json_number(r.p95_rot) + ", \"failures\": " + std::to_string(r.failures) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  const RunOptions run = run_options(argc, argv, 300, usage);
  const std::uint64_t problems = run.problems, run_seed = run.seed;
#ifdef PNPKIT_HAVE_OPENCV
  cv::setNumThreads(1);
  const std::vector<std::string> methods{"solve", "lsq", "sqpnp", "epnp"};
#else
  const std::vector<std::string> methods{"solve", "lsq"};
#endif

  std::vector<Record> records;
  for (int n : kSizes)
    for (double sigma : kSigmas) {
      std::vector<Record> here(methods.size());
      for (std::size_t m = 0; m < methods.size(); ++m) here[m] = Record{methods[m], n, sigma, 0, {}, {}};
      for (std::uint64_t index = 0; index < problems; ++index) {
        const std::uint64_t seed = splitmix64(splitmix64(run_seed) ^ splitmix64((static_cast<std::uint64_t>(n) << 40) ^
                                                                                (static_cast<std::uint64_t>(sigma) << 32) ^ index));
        pnpkit::testing::Rng rng(seed);
        const pnpkit::testing::OutlierScene s = pnpkit::testing::outlier_scene(rng, n, 0, sigma);
        const Mat3& truth = s.truth.R;
        timed(here[0], truth, [&](Mat3& R) {
          const auto out = pnpkit::solve(s.problem);
          if (!out.ok() || out.value.least_squares.empty()) return false;
          R = out.value.least_squares[0].R;
          return true;
        });
        timed(here[1], truth, [&](Mat3& R) {
          const auto out = pnpkit::solve_least_squares(s.problem);
          if (!out.ok()) return false;
          R = out.value.R;
          return true;
        });
#ifdef PNPKIT_HAVE_OPENCV
        const CvInput in = to_cv(s.problem.object_points, s.problem.image_points, s.problem.intrinsics);
        const int flags[] = {cv::SOLVEPNP_SQPNP, cv::SOLVEPNP_EPNP};
        for (int m = 0; m < 2; ++m)
          timed(here[2 + m], truth, [&](Mat3& R) {
            cv::Mat rvec, tvec;
            Vec3 t;
            return cv::solvePnP(in.object, in.image, in.K, in.dist, rvec, tvec, false, flags[m]) &&
                   from_cv(rvec, tvec, R, t);
          });
#endif
      }
      for (Record& r : here) {
        r.med_us = median_of(r.micros);
        r.med_rot = median_of(r.rot_deg);
        r.p95_rot = quantile_of(r.rot_deg, 0.95);
        records.push_back(std::move(r));
      }
    }

  std::cout << "pnpkit " << PNP_VERSION_STRING << " n-point solve time against OpenCV\n"
            << "  machine  : " << machine_description() << "\n  compiler : " << build_description() << "\n"
            << "  problems : " << problems << " per setting, seed " << run_seed << ", one thread\n\n";
  std::cout << "  " << std::left << std::setw(6) << "n" << std::setw(7) << "sigma" << std::setw(8) << "method"
            << std::right << std::setw(10) << "med us" << std::setw(12) << "med rot deg" << std::setw(12) << "p95 rot deg"
            << std::setw(6) << "fail" << std::setw(11) << "time/sqpnp" << "\n  " << std::string(72, '-') << "\n";
  for (std::size_t k = 0; k < records.size(); ++k) {
    const Record& r = records[k];
    const double sqpnp = methods.size() > 2 ? records[k - k % methods.size() + 2].med_us : NAN;
    std::cout << "  " << std::left << std::setw(6) << r.n << std::setw(7) << r.sigma << std::setw(8) << r.method
              << std::right << std::fixed << std::setprecision(1) << std::setw(10) << r.med_us << std::scientific
              << std::setprecision(3) << std::setw(12) << r.med_rot << std::setw(12) << r.p95_rot << std::setw(6)
              << r.failures << std::fixed << std::setprecision(2) << std::setw(11) << r.med_us / sqpnp << "\n"
              << std::defaultfloat;
    if (k % methods.size() == methods.size() - 1) std::cout << "\n";
  }
  if (!run.json_path.empty()) {
    std::vector<std::string> rows;
    for (const Record& r : records) rows.push_back(json_row(r));
    report_json(run.json_path, write_json_report(run.json_path, "pnp_speed", run,
                                                 {"\"pnpkit_version\": " + json_string(PNP_VERSION_STRING)}, rows));
  }
  return 0;
}
