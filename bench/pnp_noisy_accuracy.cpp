// PnP accuracy under pixel noise, n >= 4: a report, not a test (not registered with ctest; exit 0).
//
// Problems: a pinhole camera fx = fy = 800, cx = 320, cy = 240, skew 0, image 640 x 480.
// For each problem, n pixels uniform over the image and depths uniform in [4, 8] give camera-frame
// points; a random pose (R uniform on SO(3), t = the object origin in the camera frame, uniform in
// [-1, 1] x [-1, 1] x [4, 8], so |t| is of the order of the scene depth and the relative translation
// error means something) maps them to object points M_i = R^T (X_i - t). The pixels then get
// Gaussian noise of sigma = 1 px on each coordinate. Generated with the seeded Rng of
// tests/generators.hpp; problem i of size n has its own seed, so every method sees the same input.
//
// Methods, on the same problems in the same run:
//   pnpkit     pnpkit::solve(Problem{pixels, intrinsics}, Options{}), result.least_squares[0]
//   sqpnp      cv::solvePnP(..., cv::SOLVEPNP_SQPNP)       (only with PNPKIT_HAVE_OPENCV)
//   epnp       cv::solvePnP(..., cv::SOLVEPNP_EPNP)
//   iterative  cv::solvePnP(..., cv::SOLVEPNP_ITERATIVE)   (Levenberg-Marquardt; a reference)
// Reported per n and method: median and 90th percentile rotation error (degrees), median relative
// translation error |t - t_true| / |t_true|, median time per solve (microseconds, steady_clock
// around the whole solve call; input conversion is outside), failures (errors: an error status,
// an exception or `false`; no pose: success without a finite pose), and gross errors (a pose
// returned but rotation error > 5 degrees). Medians are over the problems where a pose came back.
// The target: pnpkit's median rotation error <= SQPnP's, for every n.
//
// Usage: pnpkit_bench_pnp_noisy [--problems P] [--seed S] [--json FILE] [--sizes 4,6,10,50,200]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench_common.hpp"
#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

#ifdef PNPKIT_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/version.hpp>

#include "bench_opencv.hpp"
#endif

namespace {

using namespace pnpkit::bench;  // seeds, machine, statistics, parse_u64, JSON (bench_common.hpp)
using pnpkit::Mat3;
using pnpkit::Vec2;
using pnpkit::Vec3;
using pnpkit::testing::Rng;

constexpr double kFocal = 800, kCx = 320, kCy = 240;
constexpr double kWidth = 640, kHeight = 480;
constexpr double kSigmaPx = 1.0;
constexpr double kDepthMin = 4, kDepthMax = 8;
constexpr double kGrossDeg = 5.0;
constexpr std::size_t kMaxMessages = 3;
constexpr double kPi = 3.14159265358979323846;

// A per-problem seed (SplitMix64, bench_common.hpp): problem (n, i) replays alone from its own seed.
std::uint64_t problem_seed(std::uint64_t run_seed, std::uint64_t n, std::uint64_t index) {
  return splitmix64(splitmix64(run_seed) ^ splitmix64(n * 0x100000000ull + index));
}

struct Sample {
  std::vector<Vec3> object_points;
  std::vector<Vec2> pixels;  // noisy
  Mat3 R;
  Vec3 t;
};

Sample make_sample(std::uint64_t seed, int n) {
  Rng rng(seed);
  Sample s;
  s.R = rng.rotation();
  s.t = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(kDepthMin, kDepthMax));
  s.object_points.reserve(static_cast<std::size_t>(n));
  s.pixels.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(0, kWidth), v = rng.uniform(0, kHeight);
    const double depth = rng.uniform(kDepthMin, kDepthMax);
    const Vec3 camera_point = depth * Vec3((u - kCx) / kFocal, (v - kCy) / kFocal, 1.0);
    s.object_points.push_back(s.R.transpose() * (camera_point - s.t));
    const double nu = kSigmaPx * rng.normal(), nv = kSigmaPx * rng.normal();
    s.pixels.emplace_back(u + nu, v + nv);
  }
  return s;
}

// --- one method's record for one n -------------------------------------------------------------
struct Record {
  std::string method;
  int n = 0;
  std::uint64_t problems = 0;
  std::uint64_t errors = 0;   // error status, exception, or `false`
  std::uint64_t no_pose = 0;  // success but no (finite) pose
  std::uint64_t gross = 0;    // pose with rotation error > kGrossDeg
  std::vector<double> rot_deg, rel_t, micros;
  std::vector<std::string> messages;
  // summaries
  double med_rot = 0, p90_rot = 0, med_t = 0, med_us = 0;
  bool available = true;      // false: method not built (no OpenCV)
};

void note(Record& r, const std::string& msg) {
  if (r.messages.size() < kMaxMessages) r.messages.push_back(msg);
}

void summarize(Record& r) {
  r.med_rot = median_of(r.rot_deg);
  r.p90_rot = quantile_of(r.rot_deg, 0.9);
  r.med_t = median_of(r.rel_t);
  r.med_us = median_of(r.micros);
}

void add_pose(Record& r, const Sample& s, const Mat3& R, const Vec3& t) {
  if (!R.allFinite() || !t.allFinite()) {
    ++r.no_pose;
    return;
  }
  const double e = pnpkit::testing::rotation_error(R, s.R) * 180.0 / kPi;
  if (!std::isfinite(e)) {
    ++r.no_pose;
    return;
  }
  r.rot_deg.push_back(e);
  r.rel_t.push_back((t - s.t).norm() / s.t.norm());
  if (e > kGrossDeg) ++r.gross;
}

using Clock = std::chrono::steady_clock;
double micros_since(Clock::time_point start, Clock::time_point stop) {
  return std::chrono::duration<double, std::micro>(stop - start).count();
}

// --- pnpkit ------------------------------------------------------------------------------------
void run_pnpkit(Record& r, const Sample& s, std::uint64_t seed) {
  pnpkit::Problem problem;
  problem.object_points = s.object_points;
  problem.image_kind = pnpkit::ImageKind::pixels;
  problem.image_points = s.pixels;
  problem.intrinsics = pnpkit::Intrinsics{kFocal, kFocal, kCx, kCy, 0.0};
  const pnpkit::Options options{};

  const auto start = Clock::now();
  const auto out = pnpkit::solve(problem, options);
  const auto stop = Clock::now();
  r.micros.push_back(micros_since(start, stop));
  if (!out.ok()) {
    ++r.errors;
    note(r, "seed " + hex(seed) + ": " + pnpkit::status_name(out.error.status) + ": " + out.error.message);
    return;
  }
  if (out.value.least_squares.empty()) {
    ++r.no_pose;
    note(r, "seed " + hex(seed) + ": ok but least_squares is empty (has_least_squares = " +
                (out.value.has_least_squares ? "true" : "false") + ")");
    return;
  }
  const auto& best = out.value.least_squares[0];
  add_pose(r, s, best.R, best.t);
}

// --- OpenCV ------------------------------------------------------------------------------------
#ifdef PNPKIT_HAVE_OPENCV
CvInput to_cv(const Sample& s) { return pnpkit::bench::to_cv(s.object_points, s.pixels, {kFocal, kFocal, kCx, kCy, 0.0}); }

void run_opencv(Record& r, const Sample& s, const CvInput& in, int flag, std::uint64_t seed) {
  cv::Mat rvec, tvec;
  bool ok = false;
  std::string what;
  const auto start = Clock::now();
  try {
    ok = cv::solvePnP(in.object, in.image, in.K, in.dist, rvec, tvec, false, flag);
  } catch (const cv::Exception& e) {
    what = "cv::Exception in " + e.func + ": " + e.err.substr(0, e.err.find('\n'));
  } catch (const std::exception& e) {
    what = e.what();
  }
  const auto stop = Clock::now();
  r.micros.push_back(micros_since(start, stop));
  if (!what.empty() || !ok) {
    ++r.errors;
    if (what.empty()) what = "solvePnP returned false";
    note(r, "seed " + hex(seed) + ": " + what);
    return;
  }
  Mat3 R;
  Vec3 t;
  if (!from_cv(rvec, tvec, R, t)) {
    ++r.no_pose;
    note(r, "seed " + hex(seed) + ": solvePnP succeeded without a 3-vector pose");
    return;
  }
  add_pose(r, s, R, t);
}
#endif

// --- machine -----------------------------------------------------------------------------------
long cpus_online() { return sysconf(_SC_NPROCESSORS_ONLN); }

std::string opencv_version() {
#ifdef PNPKIT_HAVE_OPENCV
  return CV_VERSION;
#else
  return "";
#endif
}

struct Verdict {
  int n = 0;
  bool comparable = false;  // both medians exist
  bool met = false;
  double pnpkit = 0, sqpnp = 0;
};

bool write_json(const std::string& path, std::uint64_t problems, std::uint64_t seed, double seconds,
                const std::vector<Record>& records, const std::vector<Verdict>& verdicts) {
  std::ofstream out(path);
  if (!out) return false;
  out << "{\n";
  out << "  \"benchmark\": \"pnp_noisy_accuracy\",\n";
  out << "  \"pnpkit_version\": " << json_string(PNP_VERSION_STRING) << ",\n";
  out << "  \"opencv_version\": " << (opencv_version().empty() ? "null" : json_string(opencv_version()))
      << ",\n";
  out << "  \"problems_per_n\": " << problems << ",\n";
  out << "  \"seed\": " << json_string(std::to_string(seed)) << ",\n";
  out << "  \"camera\": {\"fx\": " << json_number(kFocal) << ", \"fy\": " << json_number(kFocal)
      << ", \"cx\": " << json_number(kCx) << ", \"cy\": " << json_number(kCy)
      << ", \"skew\": 0, \"width\": " << json_number(kWidth) << ", \"height\": " << json_number(kHeight)
      << "},\n";
  out << "  \"noise_sigma_px\": " << json_number(kSigmaPx) << ",\n";
  out << "  \"depths\": [" << json_number(kDepthMin) << ", " << json_number(kDepthMax) << "],\n";
  out << "  \"machine\": {\"cpu\": " << json_string(cpu_model()) << ", \"nproc\": " << cpu_count()
      << ", \"online\": " << cpus_online() << "},\n";
  out << "  \"compiler\": " << json_string(compiler()) << ",\n";
  out << "  \"build_type\": " << json_string(PNPKIT_BENCH_BUILD_TYPE) << ",\n";
  out << "  \"seconds\": " << json_number(seconds) << ",\n";
  out << "  \"results\": [";
  bool first = true;
  for (const Record& r : records) {
    if (!r.available) continue;
    out << (first ? "\n" : ",\n");
    first = false;
    out << "    {\"n\": " << r.n << ", \"method\": " << json_string(r.method) << ", \"problems\": " << r.problems
        << ", \"poses\": " << r.rot_deg.size()
        << ", \"median_rotation_error_deg\": " << json_number(r.med_rot)
        << ", \"p90_rotation_error_deg\": " << json_number(r.p90_rot)
        << ", \"median_relative_translation_error\": " << json_number(r.med_t)
        << ", \"median_time_us\": " << json_number(r.med_us) << ", \"errors\": " << r.errors
        << ", \"no_pose\": " << r.no_pose << ", \"gross_errors\": " << r.gross
        << ", \"gross_threshold_deg\": " << json_number(kGrossDeg) << ", \"first_messages\": [";
    for (std::size_t i = 0; i < r.messages.size(); ++i) out << (i ? ", " : "") << json_string(r.messages[i]);
    out << "]}";
  }
  out << (first ? "],\n" : "\n  ],\n");
  out << "  \"target\": {\"statement\": \"pnpkit median rotation error <= SQPnP's\", \"per_n\": [";
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    const Verdict& v = verdicts[i];
    out << (i ? ", " : "") << "{\"n\": " << v.n << ", \"pnpkit_deg\": " << json_number(v.pnpkit)
        << ", \"sqpnp_deg\": " << json_number(v.sqpnp) << ", \"met\": "
        << (v.comparable ? (v.met ? "true" : "false") : "null") << "}";
  }
  out << "]}\n";
  out << "}\n";
  return static_cast<bool>(out);
}

// --- command line ------------------------------------------------------------------------------
void usage(std::ostream& os) {
  os << "usage: pnpkit_bench_pnp_noisy [--problems P] [--seed S] [--json FILE] [--sizes LIST]\n"
        "  --problems P   problems per n (default 2000)\n"
        "  --seed S       run seed (default 1)\n"
        "  --json FILE    also write a JSON summary to FILE\n"
        "  --sizes LIST   comma-separated n values, each >= 4 (default 4,6,10,50,200)\n";
}

bool parse_sizes(const std::string& text, std::vector<int>& out) {
  out.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::uint64_t v = 0;
    if (!parse_u64(item, v) || v < 4 || v > 100000) return false;
    out.push_back(static_cast<int>(v));
  }
  return !out.empty();
}

std::string fmt(double v, int precision, bool scientific = false) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  if (scientific) {
    os << std::scientific;
  } else {
    os << std::fixed;
  }
  os << std::setprecision(precision) << v;
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t problems = 2000;
  std::uint64_t run_seed = 1;
  std::string json_path;
  std::vector<int> sizes{4, 6, 10, 50, 200};

  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--problems") {
      problems = u64_value(argc, argv, i, usage);
    } else if (arg == "--seed") {
      run_seed = u64_value(argc, argv, i, usage);
    } else if (arg == "--json") {
      json_path = file_value(argc, argv, i, usage);
    } else if (arg == "--sizes") {
      if (i + 1 >= argc || !parse_sizes(argv[i + 1], sizes))
        usage_error("--sizes needs a comma-separated list of integers >= 4", usage);
      ++i;
    } else {
      other_argument(arg, usage);
    }
  }

  const std::vector<std::string> methods{"pnpkit", "sqpnp", "epnp", "iterative"};
#ifdef PNPKIT_HAVE_OPENCV
  const int cv_flags[] = {0, cv::SOLVEPNP_SQPNP, cv::SOLVEPNP_EPNP, cv::SOLVEPNP_ITERATIVE};
  // One thread for OpenCV too, so the times compare with pnpkit's single-threaded solve.
  cv::setNumThreads(1);
#endif

  std::vector<Record> records;
  const auto run_start = Clock::now();
  for (int n : sizes) {
    std::vector<Record> here(methods.size());
    for (std::size_t m = 0; m < methods.size(); ++m) {
      here[m].method = methods[m];
      here[m].n = n;
      here[m].problems = problems;
#ifndef PNPKIT_HAVE_OPENCV
      here[m].available = m == 0;
#endif
      here[m].rot_deg.reserve(static_cast<std::size_t>(problems));
      here[m].rel_t.reserve(static_cast<std::size_t>(problems));
      here[m].micros.reserve(static_cast<std::size_t>(problems));
    }
    const auto n_start = Clock::now();
    for (std::uint64_t index = 0; index < problems; ++index) {
      const std::uint64_t seed = problem_seed(run_seed, static_cast<std::uint64_t>(n), index);
      const Sample s = make_sample(seed, n);
      run_pnpkit(here[0], s, seed);
#ifdef PNPKIT_HAVE_OPENCV
      const CvInput in = to_cv(s);
      for (std::size_t m = 1; m < methods.size(); ++m) run_opencv(here[m], s, in, cv_flags[m], seed);
#endif
    }
    for (Record& r : here) {
      summarize(r);
      records.push_back(std::move(r));
    }
    std::cerr << "  n = " << n << ": " << problems << " problems in " << std::fixed << std::setprecision(1)
              << std::chrono::duration<double>(Clock::now() - n_start).count() << " s\n"
              << std::defaultfloat;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - run_start).count();

  // Verdicts: pnpkit's median rotation error <= SQPnP's.
  std::vector<Verdict> verdicts;
  for (int n : sizes) {
    Verdict v;
    v.n = n;
    const Record* pk = nullptr;
    const Record* sq = nullptr;
    for (const Record& r : records) {
      if (r.n != n || !r.available) continue;
      if (r.method == "pnpkit") pk = &r;
      if (r.method == "sqpnp") sq = &r;
    }
    v.pnpkit = pk ? pk->med_rot : std::numeric_limits<double>::quiet_NaN();
    v.sqpnp = sq ? sq->med_rot : std::numeric_limits<double>::quiet_NaN();
    v.comparable = std::isfinite(v.pnpkit) && std::isfinite(v.sqpnp);
    v.met = v.comparable && v.pnpkit <= v.sqpnp;
    verdicts.push_back(v);
  }

  std::cout << "pnpkit " << PNP_VERSION_STRING << " PnP accuracy under pixel noise (n >= 4)\n";
  std::cout << "  machine  : " << machine_description() << " (" << cpus_online() << " online)\n";
  std::cout << "  compiler : " << build_description() << "\n";
  std::cout << "  opencv   : "
            << (opencv_version().empty() ? std::string("not built (no OpenCV found): pnpkit alone")
                                         : opencv_version() + ", cv::setNumThreads(1)")
            << "\n";
  std::cout << "  camera   : fx = fy = " << kFocal << ", cx = " << kCx << ", cy = " << kCy << ", skew 0, "
            << kWidth << " x " << kHeight << " image\n";
  std::cout << "  problems : " << problems << " per n, seed " << run_seed
            << "; pixels uniform over the image, depths uniform in [" << kDepthMin << ", " << kDepthMax
            << "], R uniform, t in [-1,1]x[-1,1]x[" << kDepthMin << "," << kDepthMax << "]; sigma = "
            << kSigmaPx << " px Gaussian noise\n";
  std::cout << "  pnpkit   : solve(Problem{pixels, intrinsics}, Options{}).least_squares[0]\n";
  std::cout << "  time     : steady_clock around each solve call, single thread; whole run "
            << std::fixed << std::setprecision(1) << seconds << " s\n"
            << std::defaultfloat;
  std::cout << "  medians over the problems where a pose came back; gross = pose with rotation error > "
            << kGrossDeg << " deg\n\n";

  std::cout << std::left << "  " << std::setw(6) << "n" << std::setw(11) << "method" << std::right
            << std::setw(13) << "med rot deg" << std::setw(13) << "p90 rot deg" << std::setw(13) << "med rel t"
            << std::setw(12) << "med us" << std::setw(9) << "errors" << std::setw(9) << "no pose"
            << std::setw(8) << "gross" << "\n";
  std::cout << "  " << std::string(92, '-') << "\n";
  int last_n = -1;
  for (const Record& r : records) {
    if (!r.available) continue;
    if (last_n != -1 && r.n != last_n) std::cout << "\n";
    last_n = r.n;
    std::cout << std::left << "  " << std::setw(6) << r.n << std::setw(11) << r.method << std::right
              << std::setw(13) << fmt(r.med_rot, 4) << std::setw(13) << fmt(r.p90_rot, 4) << std::setw(13)
              << fmt(r.med_t, 3, true) << std::setw(12) << fmt(r.med_us, 1) << std::setw(9) << r.errors
              << std::setw(9) << r.no_pose << std::setw(8) << r.gross << "\n";
  }

  std::cout << "\n  target: pnpkit median rotation error <= SQPnP's\n";
  for (const Verdict& v : verdicts) {
    std::cout << "    n = " << std::setw(4) << v.n << ": ";
    if (v.comparable) {
      std::cout << "pnpkit " << fmt(v.pnpkit, 4) << " deg vs SQPnP " << fmt(v.sqpnp, 4) << " deg: "
                << (v.met ? "met" : "NOT MET") << "\n";
    } else if (!std::isfinite(v.pnpkit)) {
      std::cout << "no pnpkit poses: NOT MET\n";
    } else {
      std::cout << "no SQPnP to compare with (pnpkit " << fmt(v.pnpkit, 4) << " deg)\n";
    }
  }

  bool any_message = false;
  for (const Record& r : records) {
    if (!r.available || r.messages.empty()) continue;
    if (!any_message) std::cout << "\n  failures (all messages up to " << kMaxMessages << " per row in the JSON):\n";
    any_message = true;
    std::cout << "    " << r.method << " n = " << r.n << " (" << r.errors << " errors, " << r.no_pose
              << " no pose), first: " << r.messages.front() << "\n";
  }

  if (!json_path.empty()) report_json(json_path, write_json(json_path, problems, run_seed, seconds, records, verdicts));
  return 0;
}
