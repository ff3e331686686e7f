// The JSON interchange layer: problems in, results and errors out (see docs/json-format.md).
//
// A thin layer over the C++ API in pnpkit.hpp. It checks the shape and type of every field and
// maps it onto the C++ structs; value checks (NaN and infinity, focal lengths, coincident points
// or rays, n, the ransac options) are left to pnpkit::normalize(), pnpkit::solve() and
// pnpkit::ransac(), whose Error is only mapped to the JSON error object. No function here throws.
//
// Results are built as nlohmann::ordered_json, so the fields come out in the documented order
// ("id" first). It converts to nlohmann::json where a sorted object is wanted.
#ifndef PNPKIT_CLI_JSON_IO_HPP
#define PNPKIT_CLI_JSON_IO_HPP

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::json {

using Json = nlohmann::json;           // input side

// Limits on one JSON text (a line of JSON Lines, or a whole document), checked before it is parsed
// into memory: more is an invalid_input error, and the lines after it are still read.
inline constexpr std::size_t kMaxTextBytes = std::size_t{64} << 20;  // 64 MiB
inline constexpr std::size_t kMaxValues = std::size_t{1} << 22;      // 4194304 JSON values (numbers, arrays, ...)
inline constexpr std::size_t kMaxDepth = 64;                         // nesting of arrays and objects
using OrderedJson = nlohmann::ordered_json;  // output side

// A problem as read from JSON: either a Problem (object points and an image side) or a
// DistanceProblem (distances and ray_angles), with its options and id.
struct ParsedProblem {
  std::optional<std::string> id;  // absent when the problem gives none
  bool is_distance_problem = false;
  Problem problem;                  // when !is_distance_problem
  DistanceProblem distance_problem; // when is_distance_problem
  Options options;
  std::optional<RansacOptions> ransac;  // the problem's "ransac" object, when it has one
};

// The problem's "id" when it is a string; std::nullopt otherwise (absent, or not a string).
// Used to echo the id in an error object even when the rest of the problem is bad.
std::optional<std::string> read_id(const Json& problem);

// Maps one problem object. Errors: invalid_input for a wrong shape, type, a missing, unknown or
// conflicting field (the message names the place, e.g. "object_points[2][1] is not a number");
// invalid_tolerance for a tolerance that is not a positive finite number. In "ransac",
// "threshold_px" is the threshold with intrinsics and "threshold" the one without; the other
// fields default to those of RansacOptions.
Outcome<ParsedProblem> problem_from_json(const Json& problem);

// The result object of json-format.md: id, configuration (with ill_conditioned, condition_number
// and, for n >= 4, the routing triple), then one set per requested definition; a "family" inside
// rotation and orthogonal for collinear points (their upper_bound is then null); "mirror_pair"
// (Result 3) and "least_squares" (n >= 4, with cost, and rms_px where there are intrinsics) where
// the result has them. With `normalized` given, rotation and orthogonal sets are left out for a
// problem without object points (a distance problem).
OrderedJson result_to_json(const std::optional<std::string>& id, const Result& result,
                           const Normalized* normalized = nullptr);

// The "ransac" object of a result: inliers, iterations, R (rows), t, center, rms_px (with
// intrinsics), residual, in that order.
OrderedJson ransac_to_json(const RansacResult& ransac);

// {"id": id or null, "error": {"code": status_name(status), "message": message}}.
OrderedJson error_to_json(const std::optional<std::string>& id, const Error& error);

// Parses JSON text. Text beyond the limits above gives invalid_input, saying which limit and, for
// the number of values or the nesting, where (e.g. "object_points[1398101][1]"), without building
// the value. Malformed text gives parse_error with the position as "line L, column C",
// counting lines from `first_line` (for a line of a JSON Lines file). A number too large for a
// double (1e400) gives not_finite and names where it is, e.g. "object_points[0][1]"; then, with
// `id` given, *id is the problem's id (the text is otherwise well-formed), so that the error can
// echo it. On any other failure *id is empty.
Outcome<Json> parse_text(const std::string& text, int first_line = 1, std::optional<std::string>* id = nullptr);

// The whole pipeline for one problem object: problem_from_json, normalize, solve, result_to_json,
// and with a "ransac" object also ransac(), whose ransac_to_json is added last. Returns the result,
// or the error object; `ok` (when given) says which.
OrderedJson solve_json(const Json& problem, bool* ok = nullptr);

// The same from text: parse_text first; a parse error becomes an error object with a null id
// (a number too large for a double: with the id when it can be read).
OrderedJson solve_text(const std::string& text, bool* ok = nullptr, int first_line = 1);

// A Theorem 3 construction as one problem line for `pnpkit solve`: id, object_points, bearings
// (what the constructed camera sees), and an informational "construction" object
// {case, right_angle_vertex, foot, center, distances, geometric_count}, ignored when solving.
OrderedJson construction_to_json(const std::string& id, const Theorem3Construction& construction);

// Compact one-line text. Doubles are printed so that they round-trip exactly (at most 17
// significant digits); invalid UTF-8 is replaced instead of throwing.
std::string to_line(const OrderedJson& value);

}  // namespace pnpkit::json

#endif
