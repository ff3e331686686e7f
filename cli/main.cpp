// pnpkit: the command-line tool. A thin layer over the JSON layer (json_io.hpp).
//
//   pnpkit solve [FILE]        JSON Lines (or one pretty-printed document) in, one result per line out
//   pnpkit construct ...       a Theorem 3 four-solution problem, as one line ready for `pnpkit solve`
//
// Exit status: 0 when every problem was solved, 1 when any gave an error, 2 for a usage error.
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "json_io.hpp"
#include "pnpkit/pnpkit.hpp"
#include "pnpkit/version.h"

namespace {

namespace pj = pnpkit::json;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

const char* const kMainUsage =
    "pnpkit " PNP_VERSION_STRING
    ": Perspective-n-Point solver after Wu & Hu, \"PnP Problem Revisited\" (2006)\n"
    "\n"
    "Usage:\n"
    "  pnpkit solve [FILE]          solve the problems in FILE (JSON Lines; \"-\" or none: stdin)\n"
    "  pnpkit construct --triangle x1 y1 z1 x2 y2 z2 x3 y3 z3 --height h [--id ID]\n"
    "                               print a Theorem 3 four-solution problem for `pnpkit solve`\n"
    "  pnpkit --help                this help\n"
    "  pnpkit --version             print the version\n"
    "  pnpkit COMMAND --help        help on one command\n"
    "\n"
    "Exit status: 0 when every problem was solved, 1 when any problem gave an error,\n"
    "2 for a usage error (unknown command or option, missing file).\n"
    "Run 'pnpkit solve --help' for the problem and result format; its JSON Schemas are\n"
    "schema/problem.schema.json and schema/result.schema.json in the source tree.\n";

const char* const kSolveUsage =
    "Usage: pnpkit solve [FILE]\n"
    "\n"
    "Reads problems from FILE, or from standard input when FILE is \"-\" or left out, and writes\n"
    "one compact JSON result per problem to standard output, in the same order, flushed per line.\n"
    "The format is json-format.md's; JSON Schemas (draft 2020-12) of both sides are in the source\n"
    "tree: schema/problem.schema.json and schema/result.schema.json.\n"
    "\n"
    "Input:\n"
    "  - JSON Lines: one problem object per line; blank lines are skipped.\n"
    "  - Or a single JSON document spanning several lines (pretty-printed): one problem object, or\n"
    "    an array of problem objects (one result line each).\n"
    "  A problem object:\n"
    "    {\"id\": \"...\" (optional, echoed back), \"object_points\": [[x,y,z],...] (n >= 3),\n"
    "     one image side:  \"image_points\": [[u,v],...] with \"intrinsics\": {\"fx\",\"fy\",\"cx\",\"cy\",\"skew\"}\n"
    "                      (pixels; fx, fy > 0, skew optional, default 0; K = [[fx,skew,cx],[0,fy,cy],\n"
    "                      [0,0,1]]) or without (normalized coordinates, K = I),\n"
    "                  or  \"bearings\": [[bx,by,bz],...] (rays of any non-zero length),\n"
    "                  or  \"distances\" (d_ij) and \"ray_angles\" (theta_ij, radians), n x n matrices,\n"
    "                      without object_points: Def 1 only, n = 3,\n"
    "     \"definitions\": [\"distance\",\"rotation\",\"orthogonal\"] (optional, default all three),\n"
    "     \"tolerance\": 1e-9 (optional, radians, in (0, 1)),\n"
    "     \"ransac\": robust estimation with outliers (optional, n >= 4 with object_points):\n"
    "               {\"threshold_px\": inlier threshold in pixels, with intrinsics,\n"
    "                or \"threshold\": in normalized image units (radians, below pi, for bearings),\n"
    "                without; \"confidence\": 0.999 (in (0, 1)), \"max_iterations\": 10000 (>= 1),\n"
    "                \"seed\": 0 (a non-negative integer) (optional)}}\n"
    "  Unknown fields, here and in intrinsics and ransac, are refused (invalid_input); \"construction\"\n"
    "  (written by `pnpkit construct`) is ignored.\n"
    "\n"
    "Output, one line per problem:\n"
    "  {\"id\" (null when absent or unreadable),\n"
    "   \"configuration\": {\"n\", \"points\" (general, collinear, coincident, coplanar),\n"
    "                     \"rays\" (general, coplanar, coincident), \"notes\", \"ill_conditioned\",\n"
    "                     \"condition_number\" (null if infinite), and for n >= 4 \"triple\"},\n"
    "   then for each requested definition a set {\"count\", \"upper_bound\", \"solutions\"}:\n"
    "   \"distance\":   {\"distances\", \"y2\", \"y3\", \"residual\", \"case\", \"case_meaning\"}\n"
    "   \"rotation\":   {\"R\" (rows), \"t\", \"center\", \"depths\", \"distances\", \"y2\", \"y3\",\n"
    "                 \"residual\", \"case\", \"case_meaning\"}   with X_cam = R M + t, center = -R^T t\n"
    "   \"orthogonal\": the same plus \"det\" (+1 or -1) and \"mirror_of\" (index of the twin, or null)\n"
    "   \"case\" is the P3P case \"i\", \"ii\", \"iii\" or \"iv\" of Section 5.1.\n"
    "   For collinear points rotation and orthogonal have \"upper_bound\": null and a \"family\"\n"
    "   {\"line_point\", \"line_direction\", \"circle_center\", \"circle_radius\"} (Theorem 6).\n"
    "   For n >= 4: \"least_squares\": {\"solutions\": [{\"R\", \"t\", \"center\", \"residual\", \"cost\",\n"
    "   \"rms_px\" (with intrinsics)}]}, best first, and where Result 3 applies \"mirror_pair\":\n"
    "   {\"orthogonal\": [i, j], \"rotation\", \"line_distance\", \"image_spread\", \"only_solutions\"}.\n"
    "   With \"ransac\" in the problem, last: \"ransac\": {\"inliers\" (ascending indices), \"iterations\",\n"
    "   \"R\", \"t\", \"center\", \"rms_px\" (with intrinsics), \"residual\"}: the pose most points fit,\n"
    "   refined on its inliers; the sets above are still those of all the points}\n"
    "  or, for a bad problem, {\"id\", \"error\": {\"code\", \"message\"}}; the problems after it are\n"
    "  still solved. Codes:\n"
    "    invalid_input             a wrong shape, type or value (e.g. a ransac option), a missing,\n"
    "                              unknown or conflicting field, a text beyond the limits below\n"
    "    parse_error               malformed JSON (with its line and column)\n"
    "    not_finite                a number too large for a double (1e400), or rays that overflow\n"
    "    invalid_intrinsics        fx or fy not positive\n"
    "    invalid_tolerance         tolerance not in (0, 1)\n"
    "    invalid_count             too few points (3; 4 for ransac) or too many\n"
    "    coincident_points         two control points coincide\n"
    "    coincident_rays           two image rays coincide or are antipodal (n = 3)\n"
    "    degenerate_configuration  no finite answer, e.g. no ransac sample that is not degenerate\n"
    "    internal_error            a bug in pnpkit: please report it\n"
    "  (null_pointer and buffer_too_small are the C ABI's only; the CLI never writes them.)\n"
    "\n"
    "Limits: a line (or a whole document) of at most 64 MiB, 4194304 JSON values and 64 levels of\n"
    "nesting (a longer line is skipped as it is read and gets an invalid_input line); at most 4096\n"
    "points per problem (invalid_count beyond).\n"
    "\n"
    "Exit status: 0 when every problem was solved, 1 when any gave an error, 2 for a usage error\n"
    "(unknown option, more than one FILE, a FILE that cannot be opened).\n";

const char* const kConstructUsage =
    "Usage: pnpkit construct --triangle x1 y1 z1 x2 y2 z2 x3 y3 z3 --height h [--id ID]\n"
    "\n"
    "Builds the four-solution P3P configuration of Theorem 3 (Wu & Hu, Section 4) for the given\n"
    "triangle: the optical centre O = G + h n sits at height h over G (the orthocentre, or for a\n"
    "right triangle the foot of the altitude from the right-angle vertex), and the camera at O looks\n"
    "at the triangle's centroid. Prints one problem line, ready for `pnpkit solve`:\n"
    "  {\"id\", \"object_points\", \"bearings\",\n"
    "   \"construction\": {\"case\", \"right_angle_vertex\", \"foot\", \"center\", \"distances\",\n"
    "                    \"geometric_count\"}}\n"
    "The \"construction\" object is informational; `pnpkit solve` ignores it.\n"
    "\n"
    "Options:\n"
    "  --triangle x1 y1 z1 x2 y2 z2 x3 y3 z3   the three control points (required)\n"
    "  --height h                              the height of O over the plane (required, non-zero)\n"
    "  --id ID                                 the problem's id (default \"theorem3\")\n"
    "  --help                                  this help\n"
    "\n"
    "Example: pnpkit construct --triangle 1 0 0 -0.5 0.8660254037844386 0 -0.5 -0.8660254037844386 0 \\\n"
    "           --height 2 | pnpkit solve\n"
    "\n"
    "Exit status: 0 on success; 1 when the construction fails (collinear points, h = 0, or |h| too\n"
    "small for four positive solutions), with the error object on standard output; 2 for a usage error.\n";

int usage_error(const std::string& command, const std::string& message) {
  std::cerr << "pnpkit" << (command.empty() ? "" : " " + command) << ": " << message << "\n"
            << "Try 'pnpkit" << (command.empty() ? "" : " " + command) << " --help'.\n";
  return kExitUsage;
}

bool is_blank(const std::string& s) { return s.find_first_not_of(" \t\r\n\f\v") == std::string::npos; }

// One line of the input: its text (without the '\n'), its number (from 1), and whether it was
// longer than pj::kMaxTextBytes (then the text is dropped as it is read, never held whole).
struct Line {
  std::string text;
  int number = 0;
  bool too_long = false;
};

// Reads lines of at most pj::kMaxTextBytes bytes, and skips past longer ones.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : buffer_(in.rdbuf()) {}

  // The next line; false at the end of the input.
  bool next(Line& line) {
    line.text.clear();
    line.too_long = false;
    if (buffer_ == nullptr) return false;
    int c = buffer_->sbumpc();
    if (c == std::char_traits<char>::eof()) return false;
    line.number = ++number_;
    while (c != std::char_traits<char>::eof() && c != '\n') {
      if (line.text.size() < pj::kMaxTextBytes) {
        line.text.push_back(static_cast<char>(c));
      } else if (!line.too_long) {
        line.too_long = true;
        std::string().swap(line.text);
      }
      c = buffer_->sbumpc();
    }
    return true;
  }

 private:
  std::streambuf* buffer_;
  int number_ = 0;
};

// The error of a line beyond pj::kMaxTextBytes.
pnpkit::Error too_long_error(int number) {
  return {pnpkit::Status::invalid_input, "line " + std::to_string(number) + " is longer than the " +
                                             std::to_string(pj::kMaxTextBytes) + " bytes (64 MiB) one problem may take"};
}

// Writes results, one per line, flushed, and remembers whether any was an error.
class Writer {
 public:
  void emit(const pj::OrderedJson& value, bool ok) {
    std::cout << pj::to_line(value) << '\n' << std::flush;
    if (!ok) any_error_ = true;
  }
  // One parsed JSON value: a problem object, or an array of them (one result each).
  void solve_value(const pj::Json& value) {
    if (value.is_array()) {
      for (const pj::Json& element : value) solve_one(element);
    } else {
      solve_one(value);
    }
  }
  // One line of text (or one whole document).
  void solve_text(const std::string& text, int first_line) {
    std::optional<std::string> id;
    const pnpkit::Outcome<pj::Json> parsed = pj::parse_text(text, first_line, &id);
    if (!parsed.ok()) {
      emit(pj::error_to_json(id, parsed.error), false);
    } else {
      solve_value(parsed.value);
    }
  }
  // One line of JSON Lines: blank lines are skipped, a line too long is an error.
  void solve_line(const Line& line) {
    if (line.too_long) {
      emit(pj::error_to_json(std::nullopt, too_long_error(line.number)), false);
    } else if (!is_blank(line.text)) {
      solve_text(line.text, line.number);
    }
  }
  bool any_error() const { return any_error_; }

 private:
  bool any_error_ = false;
  void solve_one(const pj::Json& problem) {
    bool ok = false;
    const pj::OrderedJson out = pj::solve_json(problem, &ok);
    emit(out, ok);
  }
};

// JSON Lines, streamed; or, when the first non-blank line is not complete JSON by itself, the
// whole input as one document if it parses as one and fits pj::kMaxTextBytes (else line by line
// after all). No line, and no document, is held beyond that size.
int solve_stream(std::istream& in) {
  Writer writer;
  LineReader reader(in);
  Line line;
  bool have_first = false;
  while (reader.next(line)) {
    if (line.too_long || !is_blank(line.text)) {
      have_first = true;
      break;
    }
  }
  if (!have_first) return kExitOk;

  if (line.too_long) {
    writer.solve_line(line);
  } else {
    const int first_number = line.number;
    const pnpkit::Outcome<pj::Json> first = pj::parse_text(line.text, first_number);
    if (first.ok()) {
      writer.solve_value(first.value);
    } else if (first.error.status != pnpkit::Status::parse_error) {
      writer.solve_text(line.text, first_number);  // reports the error, with the id where it can be read
    } else {
      // Perhaps a pretty-printed document: read the rest, up to the size limit, and try it whole.
      const Line first_line = line;
      std::vector<Line> rest;
      std::size_t size = first_line.text.size();
      bool fits = true;
      while (fits && reader.next(line)) {
        size += 1 + line.text.size();
        fits = !line.too_long && size <= pj::kMaxTextBytes;
        rest.push_back(line);
      }
      if (fits) {
        std::string document = first_line.text;
        for (const Line& l : rest) {
          document += '\n';
          document += l.text;
        }
        const pnpkit::Outcome<pj::Json> whole = pj::parse_text(document, first_number);
        if (whole.ok()) {
          writer.solve_value(whole.value);
          return writer.any_error() ? kExitError : kExitOk;
        }
        if (whole.error.status != pnpkit::Status::parse_error) {  // one well-formed document, e.g. with 1e400
          writer.solve_text(document, first_number);
          return kExitError;
        }
      }
      // Not one document either: line by line after all.
      writer.solve_text(first_line.text, first_number);
      for (const Line& l : rest) writer.solve_line(l);
    }
  }

  while (reader.next(line)) writer.solve_line(line);
  return writer.any_error() ? kExitError : kExitOk;
}

int run_solve(const std::vector<std::string>& args) {
  std::optional<std::string> file;
  bool options_done = false;
  for (const std::string& a : args) {
    if (!options_done && (a == "--help" || a == "-h")) {
      std::cout << kSolveUsage;
      return kExitOk;
    }
    if (!options_done && a == "--") {
      options_done = true;
      continue;
    }
    if (!options_done && a.size() > 1 && a[0] == '-') return usage_error("solve", "unknown option \"" + a + "\"");
    if (file) return usage_error("solve", "too many arguments: give at most one FILE");
    file = a;
  }
  if (!file || *file == "-") return solve_stream(std::cin);

  std::error_code ec;
  if (std::filesystem::is_directory(*file, ec)) return usage_error("solve", "\"" + *file + "\" is a directory");
  std::ifstream in(*file);
  if (!in) return usage_error("solve", "cannot open \"" + *file + "\": " + std::strerror(errno));
  return solve_stream(in);
}

// A finite number, the whole argument.
std::optional<double> parse_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x)) return std::nullopt;
  return x;
}

int run_construct(const std::vector<std::string>& args) {
  std::optional<std::array<pnpkit::Vec3, 3>> triangle;
  std::optional<double> height;
  std::string id = "theorem3";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kConstructUsage;
      return kExitOk;
    }
    if (a == "--triangle") {
      if (i + 9 >= args.size()) {
        return usage_error("construct", "--triangle needs 9 numbers: x1 y1 z1 x2 y2 z2 x3 y3 z3");
      }
      std::array<pnpkit::Vec3, 3> t;
      for (int k = 0; k < 9; ++k) {
        const std::string& v = args[i + 1 + static_cast<std::size_t>(k)];
        const std::optional<double> x = parse_number(v);
        if (!x) return usage_error("construct", "--triangle: \"" + v + "\" is not a finite number");
        t[static_cast<std::size_t>(k / 3)](k % 3) = *x;
      }
      triangle = t;
      i += 9;
    } else if (a == "--height") {
      if (i + 1 >= args.size()) return usage_error("construct", "--height needs a number");
      const std::optional<double> x = parse_number(args[i + 1]);
      if (!x) return usage_error("construct", "--height: \"" + args[i + 1] + "\" is not a finite number");
      height = *x;
      ++i;
    } else if (a == "--id") {
      if (i + 1 >= args.size()) return usage_error("construct", "--id needs a value");
      id = args[i + 1];
      ++i;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("construct", "unknown option \"" + a + "\"");
    } else {
      return usage_error("construct", "unexpected argument \"" + a + "\"");
    }
  }
  if (!triangle) return usage_error("construct", "--triangle is required");
  if (!height) return usage_error("construct", "--height is required");

  const pnpkit::Outcome<pnpkit::Theorem3Construction> c = pnpkit::construct_theorem3(*triangle, *height);
  if (!c.ok()) {
    std::cout << pj::to_line(pj::error_to_json(id, c.error)) << '\n' << std::flush;
    return kExitError;
  }
  std::cout << pj::to_line(pj::construction_to_json(id, c.value)) << '\n' << std::flush;
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  const std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  if (args.empty()) {
    std::cerr << kMainUsage;
    return kExitUsage;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kMainUsage;
    return kExitOk;
  }
  if (command == "--version" || command == "-V" || command == "version") {
    std::cout << "pnpkit " << PNP_VERSION_STRING << "\n";
    return kExitOk;
  }
  if (command == "solve") return run_solve(rest);
  if (command == "construct") return run_construct(rest);
  if (!command.empty() && command[0] == '-') return usage_error("", "unknown option \"" + command + "\"");
  return usage_error("", "unknown command \"" + command + "\"");
}
