// Robust PnP against OpenCV's solvePnPRansac: a report, not a test (not registered with ctest).
//
// Scenes: outlier_scene of tests/generators.hpp (f = 800, 640 x 480, depths in [4, 8], sigma = 1 px,
// round(fraction n) outliers uniform over the image), n in {100, 500, 2000} and outlier fractions
// {0.1, 0.3, 0.6}; scene (n, fraction, i) has its own seed (SplitMix64), so it replays alone.
// Both sides get the same threshold (3 px on the reprojection error; OpenCV squares it and its
// errors alike), confidence 0.999 and iteration cap 10000, one thread:
//   pnpkit     pnpkit::ransac(Problem{pixels}, RansacOptions{3, 0.999, 10000, seed i})
//   cv_iter    cv::solvePnPRansac(..., SOLVEPNP_ITERATIVE): its default, EPnP on 5-point samples,
//              then Levenberg-Marquardt on the inliers
//   cv_p3p     the same with SOLVEPNP_P3P (4-point samples: P3P and a test point, as pnpkit)
// Per setting and method: median time (steady_clock around the call), mean inlier recall and
// precision of the returned inliers against the true ones (a true inlier is a point generated as
// one; with 1 px noise about 1% of them are farther than 3 px), median and 95th-percentile
// rotation error (degrees), and failures (an error, an exception, or no pose).
// Target (issue 5): pnpkit faster than solvePnPRansac at equal or better accuracy, at every setting.
//
// Usage: pnpkit_bench_ransac [--problems P] [--seed S] [--json FILE]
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

constexpr double kThresholdPx = 3, kConfidence = 0.999, kSigmaPx = 1;
constexpr int kMaxIterations = 10000;
constexpr double kDeg = 180 / 3.14159265358979323846;
const int kSizes[] = {100, 500, 2000};
const double kFractions[] = {0.1, 0.3, 0.6};

struct Record {
  std::string method;
  int n = 0;
  double fraction = 0;
  std::uint64_t failures = 0;
  std::vector<double> micros, recall, precision, rot_deg;
  double med_us = 0, mean_recall = 0, mean_precision = 0, med_rot = 0, p95_rot = 0;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

void summarize(Record& r) {
  r.med_us = median_of(r.micros);
  r.mean_recall = mean(r.recall);
  r.mean_precision = mean(r.precision);
  r.med_rot = median_of(r.rot_deg);
  r.p95_rot = quantile_of(r.rot_deg, 0.95);
}

// A returned pose and inlier list scored against the scene's truth.
void score(Record& r, const pnpkit::testing::OutlierScene& s, const Mat3& R, const std::vector<int>& inliers) {
  std::size_t true_inliers = 0, hits = 0;
  for (bool o : s.outlier) true_inliers += !o;
  for (int i : inliers) hits += !s.outlier[static_cast<std::size_t>(i)];
  r.recall.push_back(static_cast<double>(hits) / static_cast<double>(true_inliers));
  r.precision.push_back(inliers.empty() ? 0.0 : static_cast<double>(hits) / static_cast<double>(inliers.size()));
  r.rot_deg.push_back(pnpkit::testing::rotation_error(R, s.truth.R) * kDeg);
}

using Clock = std::chrono::steady_clock;
double micros(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

void run_pnpkit(Record& r, const pnpkit::testing::OutlierScene& s, std::uint64_t seed) {
  pnpkit::RansacOptions o;
  o.threshold = kThresholdPx;
  o.confidence = kConfidence;
  o.max_iterations = kMaxIterations;
  o.seed = seed;
  const auto start = Clock::now();
  const auto out = pnpkit::ransac(s.problem, o);
  r.micros.push_back(micros(start, Clock::now()));
  if (!out.ok()) {
    ++r.failures;
    return;
  }
  score(r, s, out.value.pose.R, out.value.inliers);
}

#ifdef PNPKIT_HAVE_OPENCV
void run_opencv(Record& r, const pnpkit::testing::OutlierScene& s, const CvInput& in, int flag) {
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  bool ok = false;
  const auto start = Clock::now();
  try {
    ok = cv::solvePnPRansac(in.object, in.image, in.K, in.dist, rvec, tvec, false, kMaxIterations,
                            static_cast<float>(kThresholdPx), kConfidence, inliers, flag);
  } catch (const std::exception&) {
    ok = false;
  }
  r.micros.push_back(micros(start, Clock::now()));
  Mat3 R;
  Vec3 t;
  if (!ok || !from_cv(rvec, tvec, R, t)) {
    ++r.failures;
    return;
  }
  score(r, s, R, inliers);
}
#endif

void usage(std::ostream& os) {
  os << "usage: pnpkit_bench_ransac [--problems P] [--seed S] [--json FILE]\n"
        "  --problems P   scenes per setting (default 100)\n"
        "  --seed S       run seed (default 1)\n"
        "  --json FILE    also write a JSON summary to FILE\n";
}

std::string json_row(const Record& r) {
  return "{\"n\": " + std::to_string(r.n) + ", \"outlier_fraction\": " + json_number(r.fraction) + ", \"method\": " +
         json_string(r.method) + ", \"median_time_us\": " + json_number(r.med_us) + ", \"mean_recall\": " +
         json_number(r.mean_recall) + ", \"mean_precision\": " + json_number(r.mean_precision) +
         ", \"median_rotation_error_deg\": " + json_number(r.med_rot) + ", \"p95_rotation_error_deg\": " +
         json_number(r.p95_rot) + ", \"failures\": " + std::to_string(r.failures) + "}";
}

}  // namespace

int main(int argc, char** argv) {
  const RunOptions run = run_options(argc, argv, 100, usage);
  const std::uint64_t problems = run.problems, run_seed = run.seed;
#ifdef PNPKIT_HAVE_OPENCV
  cv::setNumThreads(1);
  const std::vector<std::string> methods{"pnpkit", "cv_iter", "cv_p3p"};
#else
  const std::vector<std::string> methods{"pnpkit"};
#endif

  std::vector<Record> records;
  for (int n : kSizes)
    for (double fraction : kFractions) {
      std::vector<Record> here(methods.size());
      for (std::size_t m = 0; m < methods.size(); ++m) here[m] = Record{methods[m], n, fraction, 0, {}, {}, {}, {}};
      for (std::uint64_t index = 0; index < problems; ++index) {
        const std::uint64_t seed =
            splitmix64(splitmix64(run_seed) ^ splitmix64((static_cast<std::uint64_t>(n) << 40) ^
                                                         (static_cast<std::uint64_t>(fraction * 100) << 32) ^ index));
        pnpkit::testing::Rng rng(seed);
        const pnpkit::testing::OutlierScene s = pnpkit::testing::outlier_scene(rng, n, fraction, kSigmaPx);
        run_pnpkit(here[0], s, seed);
#ifdef PNPKIT_HAVE_OPENCV
        const CvInput in = to_cv(s.problem.object_points, s.problem.image_points, s.problem.intrinsics);
        run_opencv(here[1], s, in, cv::SOLVEPNP_ITERATIVE);
        run_opencv(here[2], s, in, cv::SOLVEPNP_P3P);
#endif
      }
      for (Record& r : here) {
        summarize(r);
        records.push_back(std::move(r));
      }
    }

  std::cout << "pnpkit " << PNP_VERSION_STRING << " RANSAC against OpenCV solvePnPRansac\n"
            << "  machine  : " << machine_description() << "\n  compiler : " << build_description() << "\n"
            << "  scenes   : " << problems << " per setting, seed " << run_seed << ", sigma " << kSigmaPx
            << " px; threshold " << kThresholdPx << " px, confidence " << kConfidence << ", at most "
            << kMaxIterations << " iterations, one thread\n\n";
  std::cout << "  " << std::left << std::setw(6) << "n" << std::setw(6) << "out" << std::setw(9) << "method" << std::right
            << std::setw(10) << "med us" << std::setw(9) << "recall" << std::setw(10) << "precision" << std::setw(12)
            << "med rot deg" << std::setw(12) << "p95 rot deg" << std::setw(7) << "fail" << std::setw(11) << "time/pnpkit"
            << "\n  " << std::string(90, '-') << "\n";
  for (std::size_t k = 0; k < records.size(); ++k) {
    const Record& r = records[k];
    const Record& mine = records[k - k % methods.size()];
    std::cout << "  " << std::left << std::setw(6) << r.n << std::setw(6) << r.fraction << std::setw(9) << r.method
              << std::right << std::fixed << std::setprecision(1) << std::setw(10) << r.med_us << std::setprecision(4)
              << std::setw(9) << r.mean_recall << std::setw(10) << r.mean_precision << std::setw(12) << r.med_rot
              << std::setw(12) << r.p95_rot << std::setw(7) << r.failures << std::setprecision(2) << std::setw(11)
              << r.med_us / mine.med_us << "\n"
              << std::defaultfloat;
    if (k % methods.size() == methods.size() - 1) std::cout << "\n";
  }
  if (!run.json_path.empty()) {
    std::vector<std::string> rows;
    for (const Record& r : records) rows.push_back(json_row(r));
    report_json(run.json_path,
                write_json_report(run.json_path, "ransac_vs_opencv", run,
                                  {"\"pnpkit_version\": " + json_string(PNP_VERSION_STRING),
                                   "\"threshold_px\": " + json_number(kThresholdPx),
                                   "\"confidence\": " + json_number(kConfidence),
                                   "\"max_iterations\": " + std::to_string(kMaxIterations),
                                   "\"sigma_px\": " + json_number(kSigmaPx)},
                                  rows));
  }
  return 0;
}
