// Helpers shared by the accuracy benchmarks (p3p_accuracy.cpp, pnp_noisy_accuracy.cpp): per-problem
// seeds, the machine and compiler description, nearest-rank quantiles and medians, command-line
// options and hand-written JSON. Reports, not tests.
#ifndef PNPKIT_BENCH_COMMON_HPP
#define PNPKIT_BENCH_COMMON_HPP

#include <algorithm>
#include <cmath>
#include <cstddef>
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

#include <sched.h>
#include <unistd.h>

// Set by bench/CMakeLists.txt for each benchmark target.
#ifndef PNPKIT_BENCH_COMPILER
#define PNPKIT_BENCH_COMPILER "unknown"
#endif
#ifndef PNPKIT_BENCH_BUILD_TYPE
#define PNPKIT_BENCH_BUILD_TYPE "unknown"
#endif

namespace pnpkit::bench {

// --- seeds -------------------------------------------------------------------------------------

// SplitMix64: mixes a run seed and a problem's index into that problem's own seed, so any problem
// replays alone.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A seed as printed in reports and accepted back by --replay: 0x and 16 hex digits.
inline std::string hex(std::uint64_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << std::setw(16) << std::setfill('0') << v;
  return os.str();
}

// --- machine -----------------------------------------------------------------------------------

// The CPU's "model name" from /proc/cpuinfo, or "unknown".
inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) {
        const std::size_t start = line.find_first_not_of(" \t", colon + 1);
        return start == std::string::npos ? std::string() : line.substr(start);
      }
    }
  }
  return "unknown";
}

// What nproc prints: the CPUs this process may run on.
inline long cpu_count() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return CPU_COUNT(&set);
  return sysconf(_SC_NPROCESSORS_ONLN);
}

// The compiler as CMake names it, with __VERSION__ where that adds to it, and the C++ standard.
inline std::string compiler() {
  std::string s = PNPKIT_BENCH_COMPILER;
#if defined(__VERSION__)
  const std::string v = __VERSION__;
  if (s.find(v) == std::string::npos) s += " (" + v + ")";
#endif
  s += ", C++ " + std::to_string(__cplusplus);
  return s;
}

// "<cpu model>, nproc <n>", for a report's header.
inline std::string machine_description() { return cpu_model() + ", nproc " + std::to_string(cpu_count()); }

// "<compiler>, build type <type>", with ", NDEBUG" when assertions are off, for a report's header.
inline std::string build_description() {
  std::string s = compiler() + ", build type " + PNPKIT_BENCH_BUILD_TYPE;
#ifdef NDEBUG
  s += ", NDEBUG";
#endif
  return s;
}

// --- statistics --------------------------------------------------------------------------------

// Quantile q of a sorted vector (nearest rank); NaN when empty.
inline double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = std::ceil(q * static_cast<double>(sorted.size()));
  std::size_t k = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
  if (k >= sorted.size()) k = sorted.size() - 1;
  return sorted[k];
}

// Median of a sorted vector (the mean of the middle two for an even size); NaN when empty.
inline double median(const std::vector<double>& sorted) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = sorted.size();
  return n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

// The same for a vector in any order (sorted here, on a copy).
inline double quantile_of(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return quantile(v, q);
}
inline double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return median(v);
}

// --- command line ------------------------------------------------------------------------------

// A non-negative integer (decimal, 0x hex or 0 octal) taking the whole of text.
inline bool parse_u64(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text[0] == '-') return false;
  try {
    std::size_t used = 0;
    const unsigned long long v = std::stoull(text, &used, 0);
    if (used != text.size()) return false;
    out = static_cast<std::uint64_t>(v);
    return true;
  } catch (...) {
    return false;
  }
}

// Prints a benchmark's usage.
using Usage = void (*)(std::ostream&);

// A command-line error: "error: <what>" and the usage on stderr, then exit status 2.
[[noreturn]] inline void usage_error(const std::string& what, Usage usage) {
  std::cerr << "error: " << what << "\n";
  usage(std::cerr);
  std::exit(2);
}

// The value of option argv[i] as a non-negative integer, i moved onto it; a usage_error when it is
// missing or not such a number.
inline std::uint64_t u64_value(int argc, char** argv, int& i, Usage usage) {
  std::uint64_t v = 0;
  if (i + 1 >= argc || !parse_u64(argv[i + 1], v))
    usage_error(std::string(argv[i]) + " needs a non-negative integer", usage);
  ++i;
  return v;
}

// The value of option argv[i] as a file name, i moved onto it; a usage_error when it is missing.
inline std::string file_value(int argc, char** argv, int& i, Usage usage) {
  if (i + 1 >= argc) usage_error(std::string(argv[i]) + " needs a file name", usage);
  return argv[++i];
}

// An argument no option of the benchmark took: -h or --help prints the usage to stdout and exits
// 0; anything else is a usage_error.
[[noreturn]] inline void other_argument(const std::string& arg, Usage usage) {
  if (arg == "-h" || arg == "--help") {
    usage(std::cout);
    std::exit(0);
  }
  usage_error("unknown argument " + arg, usage);
}

// The options of the timing benchmarks (ransac_vs_opencv.cpp, pnp_speed.cpp): --problems P,
// --seed S and --json FILE; anything else is other_argument's.
struct RunOptions {
  std::uint64_t problems = 0, seed = 1;
  std::string json_path;
};

inline RunOptions run_options(int argc, char** argv, std::uint64_t default_problems, Usage usage) {
  RunOptions o;
  o.problems = default_problems;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--problems") o.problems = u64_value(argc, argv, i, usage);
    else if (arg == "--seed") o.seed = u64_value(argc, argv, i, usage);
    else if (arg == "--json") o.json_path = file_value(argc, argv, i, usage);
    else other_argument(arg, usage);
  }
  return o;
}

// --- JSON (hand-written: numbers round-trip with 17 significant digits, non-finite -> null) -----

inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A JSON string literal: quotes and backslashes escaped, control characters as \u00XX.
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A timing benchmark's JSON summary: its name, the machine, build, run options and fields (each
// "\"key\": value", or none), then one JSON object per result row.
inline bool write_json_report(const std::string& path, const std::string& benchmark, const RunOptions& run,
                              const std::vector<std::string>& fields, const std::vector<std::string>& rows) {
  std::ofstream out(path);
  if (!out) return false;
  out << "{\n  \"benchmark\": " << json_string(benchmark) << ",\n  \"machine\": " << json_string(machine_description())
      << ",\n  \"build\": " << json_string(build_description()) << ",\n  \"problems_per_setting\": " << run.problems
      << ",\n  \"seed\": " << run.seed;
  for (const std::string& f : fields) out << ",\n  " << f;
  out << ",\n  \"results\": [";
  for (std::size_t k = 0; k < rows.size(); ++k) out << (k ? ",\n    " : "\n    ") << rows[k];
  out << "\n  ]\n}\n";
  return static_cast<bool>(out);
}

// The last line of a report: where the JSON summary went (stdout), or that it could not be written
// (stderr).
inline void report_json(const std::string& path, bool written) {
  if (written) {
    std::cout << "\n  JSON summary written to " << path << "\n";
  } else {
    std::cerr << "error: cannot write " << path << "\n";
  }
}

}  // namespace pnpkit::bench

#endif
