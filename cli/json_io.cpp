// The JSON interchange layer. Shape and type checks and mapping only: no maths lives here.
#include "json_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <set>
#include <utility>
#include <vector>

namespace pnpkit::json {

namespace {

using Fail = std::optional<Error>;

Error invalid(std::string message) { return Error{Status::invalid_input, std::move(message)}; }

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// ---- Readers: each checks one value's shape and type and names its place on failure. ----

Fail read_number(const Json& v, const std::string& where, double& out) {
  if (!v.is_number()) return invalid(where + " is not a number");
  out = v.get<double>();
  return std::nullopt;
}

// A list of fixed-width rows, e.g. object_points: [[x, y, z], ...].
template <int W>
Fail read_rows(const Json& v, const std::string& name, std::vector<Eigen::Matrix<double, W, 1>>& out) {
  if (!v.is_array()) return invalid(name + " is not an array");
  out.clear();
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string row_name = name + "[" + std::to_string(i) + "]";
    const Json& row = v[i];
    if (!row.is_array()) return invalid(row_name + " is not an array of " + std::to_string(W) + " numbers");
    if (row.size() != static_cast<std::size_t>(W)) {
      return invalid(row_name + " has " + std::to_string(row.size()) + " entries, expected " + std::to_string(W));
    }
    Eigen::Matrix<double, W, 1> value;
    for (int k = 0; k < W; ++k) {
      if (Fail f = read_number(row[static_cast<std::size_t>(k)], row_name + "[" + std::to_string(k) + "]", value(k))) {
        return f;
      }
    }
    out.push_back(value);
  }
  return std::nullopt;
}

// A square n x n matrix given as a list of n rows of n numbers.
Fail read_square(const Json& v, const std::string& name, Eigen::MatrixXd& out) {
  if (!v.is_array()) return invalid(name + " is not an array");
  const std::size_t n = v.size();
  out.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string row_name = name + "[" + std::to_string(i) + "]";
    const Json& row = v[i];
    if (!row.is_array()) return invalid(row_name + " is not an array");
    if (row.size() != n) {
      return invalid(row_name + " has " + std::to_string(row.size()) + " entries but " + name + " has " +
                     std::to_string(n) + " rows");
    }
    for (std::size_t j = 0; j < n; ++j) {
      double x = 0;
      if (Fail f = read_number(row[j], row_name + "[" + std::to_string(j) + "]", x)) return f;
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = x;
    }
  }
  return std::nullopt;
}

Fail read_intrinsics(const Json& v, Intrinsics& k) {
  if (!v.is_object()) return invalid("intrinsics is not an object");
  static const std::set<std::string> known = {"fx", "fy", "cx", "cy", "skew"};
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (known.count(it.key()) == 0) return invalid("unknown field " + quoted("intrinsics." + it.key()));
  }
  const std::pair<const char*, double*> required[] = {{"fx", &k.fx}, {"fy", &k.fy}, {"cx", &k.cx}, {"cy", &k.cy}};
  for (const auto& [name, slot] : required) {
    const std::string where = std::string("intrinsics.") + name;
    if (!v.contains(name)) return invalid(where + " is missing");
    if (Fail f = read_number(v.at(name), where, *slot)) return f;
  }
  k.skew = 0;
  if (v.contains("skew")) {
    if (Fail f = read_number(v.at("skew"), "intrinsics.skew", k.skew)) return f;
  }
  return std::nullopt;
}

// "definitions": a non-empty list of "distance", "rotation", "orthogonal".
Fail read_definitions(const Json& v, Options& options) {
  if (!v.is_array()) return invalid("definitions is not an array");
  if (v.empty()) return invalid("definitions is empty: give one or more of \"distance\", \"rotation\", \"orthogonal\"");
  options.distance = options.rotation = options.orthogonal = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = "definitions[" + std::to_string(i) + "]";
    if (!v[i].is_string()) return invalid(where + " is not a string");
    const std::string& d = v[i].get_ref<const std::string&>();
    if (d == "distance") {
      options.distance = true;
    } else if (d == "rotation") {
      options.rotation = true;
    } else if (d == "orthogonal") {
      options.orthogonal = true;
    } else {
      return invalid(where + " " + quoted(d) + " is not one of \"distance\", \"rotation\", \"orthogonal\"");
    }
  }
  return std::nullopt;
}

Fail read_tolerance(const Json& v, double& tolerance) {
  if (!v.is_number()) return invalid("tolerance is not a number");
  tolerance = v.get<double>();
  if (!(tolerance > 0) || !std::isfinite(tolerance)) {
    return Error{Status::invalid_tolerance, "tolerance must be a positive finite number, got " + v.dump()};
  }
  return std::nullopt;
}

// An integer that fits an int.
Fail read_int(const Json& v, const std::string& where, int& out) {
  if (!v.is_number_integer()) return invalid(where + " is not an integer");
  const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= std::numeric_limits<int>::max()
                                           : v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                                 v.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) return invalid(where + " is " + v.dump() + ", out of range");
  out = v.get<int>();
  return std::nullopt;
}

// "ransac": {"threshold_px" with intrinsics, or "threshold" without, and optional "confidence",
// "max_iterations", "seed"}. Value checks are ransac()'s.
Fail read_ransac(const Json& v, bool has_intrinsics, RansacOptions& o) {
  if (!v.is_object()) return invalid("ransac is not an object");
  static const std::set<std::string> known = {"threshold_px", "threshold", "confidence", "max_iterations", "seed"};
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (known.count(it.key()) == 0) return invalid("unknown field " + quoted("ransac." + it.key()));
  }
  const bool px = v.contains("threshold_px"), plain = v.contains("threshold");
  if (px && plain) {
    return invalid("ransac.threshold_px and ransac.threshold are both given: give threshold_px (pixels) with "
                   "intrinsics, threshold (normalized image units, radians for bearings) without");
  }
  if (has_intrinsics && plain) {
    return invalid("ransac.threshold is given with intrinsics: give ransac.threshold_px, in pixels");
  }
  if (!has_intrinsics && px) {
    return invalid("ransac.threshold_px is given without intrinsics: give ransac.threshold, in normalized image "
                   "units (radians for bearings)");
  }
  const char* field = has_intrinsics ? "threshold_px" : "threshold";
  const std::string where = std::string("ransac.") + field;
  if (!v.contains(field)) {
    return invalid(where + (has_intrinsics ? " is missing: the inlier threshold in pixels"
                                           : " is missing: the inlier threshold in normalized image units (radians "
                                             "for bearings)"));
  }
  if (Fail f = read_number(v.at(field), where, o.threshold)) return f;
  if (v.contains("confidence")) {
    if (Fail f = read_number(v.at("confidence"), "ransac.confidence", o.confidence)) return f;
  }
  if (v.contains("max_iterations")) {
    if (Fail f = read_int(v.at("max_iterations"), "ransac.max_iterations", o.max_iterations)) return f;
  }
  if (v.contains("seed")) {
    const Json& seed = v.at("seed");
    if (!seed.is_number_integer() || (!seed.is_number_unsigned() && seed.get<std::int64_t>() < 0)) {
      return invalid("ransac.seed is not a non-negative integer");
    }
    o.seed = seed.get<std::uint64_t>();
  }
  return std::nullopt;
}

Fail check_row_count(std::size_t rows, const char* name, std::size_t n) {
  if (rows == n) return std::nullopt;
  return invalid(std::string(name) + " has " + std::to_string(rows) + " rows but object_points has " +
                 std::to_string(n));
}

// ---- Output helpers. ----

OrderedJson vec(const Vec3& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }

OrderedJson rows(const Mat3& m) {
  OrderedJson out = OrderedJson::array();
  for (int r = 0; r < 3; ++r) out.push_back(OrderedJson::array({m(r, 0), m(r, 1), m(r, 2)}));
  return out;
}

OrderedJson list(const std::vector<double>& xs) {
  OrderedJson out = OrderedJson::array();
  for (double x : xs) out.push_back(x);
  return out;
}

// The fields every solution carries after its unknowns.
template <class S>
void ratios_residual_case(OrderedJson& o, const S& s) {
  o["y2"] = s.y2;
  o["y3"] = s.y3;
  o["residual"] = s.residual;
  o["case"] = case_name(s.p3p_case);
  o["case_meaning"] = case_meaning(s.p3p_case);
}

OrderedJson distance_solution(const DistanceSolution& s) {
  OrderedJson o = OrderedJson::object();
  o["distances"] = list(s.distances);
  ratios_residual_case(o, s);
  return o;
}

OrderedJson pose_solution(const PoseSolution& s, bool orthogonal) {
  OrderedJson o = OrderedJson::object();
  o["R"] = rows(s.R);
  o["t"] = vec(s.t);
  o["center"] = vec(s.center);
  if (orthogonal) {
    o["det"] = s.det;
    o["mirror_of"] = s.mirror_of < 0 ? OrderedJson(nullptr) : OrderedJson(s.mirror_of);
  }
  o["depths"] = list(s.depths);
  o["distances"] = list(s.distances);
  ratios_residual_case(o, s);
  return o;
}

// An index, or null where there is none (negative).
OrderedJson index_json(int index) { return index < 0 ? OrderedJson(nullptr) : OrderedJson(index); }

// Theorem 6's circle of optical centres.
OrderedJson family_json(const Family& f) {
  OrderedJson o = OrderedJson::object();
  o["line_point"] = vec(f.line_point);
  o["line_direction"] = vec(f.line_direction);
  o["circle_center"] = vec(f.circle_center);
  o["circle_radius"] = f.circle_radius;
  return o;
}

// Result 3's pair of mirrored solutions.
OrderedJson mirror_pair_json(const MirrorPair& m) {
  OrderedJson o = OrderedJson::object();
  o["orthogonal"] = OrderedJson::array({index_json(m.orthogonal[0]), index_json(m.orthogonal[1])});
  o["rotation"] = index_json(m.rotation);
  o["line_distance"] = m.line_distance;
  o["image_spread"] = m.image_spread;
  o["only_solutions"] = m.only_solutions;
  return o;
}

// A local minimum of the reprojection error; rms_px only where there are intrinsics.
OrderedJson least_squares_solution(const LeastSquaresSolution& s) {
  OrderedJson o = OrderedJson::object();
  o["R"] = rows(s.R);
  o["t"] = vec(s.t);
  o["center"] = vec(s.center);
  o["residual"] = s.residual;
  o["cost"] = s.cost;
  if (s.rms_px) o["rms_px"] = *s.rms_px;
  return o;
}

// count, upper_bound, the family where the set is infinite (nullptr: none), solutions.
template <class S, class F>
OrderedJson solution_set(const SolutionSet<S>& set, F&& one, const Family* family = nullptr) {
  OrderedJson o = OrderedJson::object();
  o["count"] = set.count();
  o["upper_bound"] = set.upper_bound ? OrderedJson(*set.upper_bound) : OrderedJson(nullptr);
  if (family != nullptr) o["family"] = family_json(*family);
  OrderedJson solutions = OrderedJson::array();
  for (const S& s : set.solutions) solutions.push_back(one(s));
  o["solutions"] = std::move(solutions);
  return o;
}

OrderedJson id_json(const std::optional<std::string>& id) {
  return id ? OrderedJson(*id) : OrderedJson(nullptr);
}

// Where a SAX parse stopped: used to name the place of a number that overflows a double.
class PathTracker final : public nlohmann::json_sax<Json> {
 public:
  std::string path;       // e.g. "object_points[0][1]"
  std::string token;      // the offending token, e.g. "1e400"
  std::size_t position = 0;  // characters read when the parse stopped: the token ends there
  bool failed = false;

  // Limits: the parse stops (returns false) at the first value beyond them, with `exceeded` set
  // and `path` naming where.
  std::size_t max_values = std::numeric_limits<std::size_t>::max();
  std::size_t max_depth = std::numeric_limits<std::size_t>::max();
  std::size_t values = 0;
  bool track_paths = true;  // false: no path, and no memory per level (for text of any depth)
  enum class Exceeded { none, values, depth } exceeded = Exceeded::none;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    if (!start()) return false;
    if (track_paths) frames_.push_back(Frame{false, 0, {}});
    return true;
  }
  bool key(string_t& k) override {
    if (!frames_.empty()) frames_.back().key = k;
    return true;
  }
  bool end_object() override {
    if (!frames_.empty()) frames_.pop_back();
    return next();
  }
  bool start_array(std::size_t) override {
    if (!start()) return false;
    if (track_paths) frames_.push_back(Frame{true, 0, {}});
    return true;
  }
  bool end_array() override {
    if (!frames_.empty()) frames_.pop_back();
    return next();
  }
  std::optional<Json::parse_error> syntax_error;  // the parse error, when the text is malformed

  bool parse_error(std::size_t at, const std::string& last_token, const nlohmann::detail::exception& e) override {
    if (const auto* syntax = dynamic_cast<const Json::parse_error*>(&e)) syntax_error.emplace(*syntax);
    failed = true;
    position = at;
    token = last_token;
    set_path();
    return false;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
  };
  std::vector<Frame> frames_;

  void set_path() {
    path.clear();
    for (const Frame& f : frames_) {
      if (f.array) {
        path += "[" + std::to_string(f.index) + "]";
      } else {
        path += (path.empty() ? "" : ".") + f.key;
      }
    }
  }
  // One more value, and, for an array or object, one more level.
  bool start() {
    if (++values > max_values) return stop(Exceeded::values);
    if (frames_.size() + 1 > max_depth) return stop(Exceeded::depth);
    return true;
  }
  bool stop(Exceeded what) {
    exceeded = what;
    set_path();
    return false;
  }
  // A scalar value, counted.
  bool value() {
    if (++values > max_values) return stop(Exceeded::values);
    return next();
  }
  // The end of one element of the enclosing array.
  bool next() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
};

// "parse error at line L, column C: <what went wrong>", with L counted from first_line.
std::string parse_error_message(const std::string& text, const Json::parse_error& e, int first_line) {
  const std::string what = e.what();
  std::string detail;
  const std::size_t at = what.find("parse error at line ");
  const std::size_t colon = at == std::string::npos ? std::string::npos : what.find(": ", at);
  if (colon != std::string::npos) {
    detail = what.substr(colon + 2);
  } else {
    const std::size_t bracket = what.find("] ");
    detail = bracket == std::string::npos ? what : what.substr(bracket + 2);
  }
  // e.byte counts the characters read, the offending one included.
  const std::size_t read = std::min<std::size_t>(e.byte, text.size());
  const std::size_t offending = read == 0 ? 0 : read - 1;
  long line = first_line;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offending; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  const std::size_t column = e.byte > text.size() ? text.size() - line_start + 1 : offending - line_start + 1;
  return "parse error at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + detail;
}

}  // namespace

std::optional<std::string> read_id(const Json& problem) {
  if (!problem.is_object()) return std::nullopt;
  const auto it = problem.find("id");
  if (it == problem.end() || !it->is_string()) return std::nullopt;
  return it->get<std::string>();
}

Outcome<ParsedProblem> problem_from_json(const Json& j) {
  using O = Outcome<ParsedProblem>;
  const auto fail = [](const Error& e) { return O::failure(e.status, e.message); };
  if (!j.is_object()) return O::failure(Status::invalid_input, "a problem must be a JSON object");

  ParsedProblem p;
  if (j.contains("id")) {
    if (!j.at("id").is_string()) return O::failure(Status::invalid_input, "id is not a string");
    p.id = j.at("id").get<std::string>();
  }

  // "construction" is informational (written by `pnpkit construct`) and ignored here.
  static const std::set<std::string> known = {"id",        "object_points", "image_points", "intrinsics",
                                              "bearings",  "distances",     "ray_angles",   "definitions",
                                              "tolerance", "ransac",        "construction"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (known.count(it.key()) == 0) return O::failure(Status::invalid_input, "unknown field " + quoted(it.key()));
  }

  const bool has_definitions = j.contains("definitions");
  if (has_definitions) {
    if (Fail f = read_definitions(j.at("definitions"), p.options)) return fail(*f);
  }
  if (j.contains("tolerance")) {
    if (Fail f = read_tolerance(j.at("tolerance"), p.options.tolerance)) return fail(*f);
  }
  if (j.contains("ransac")) {
    p.ransac.emplace();
    if (Fail f = read_ransac(j.at("ransac"), j.contains("intrinsics"), *p.ransac)) return fail(*f);
  }

  // Exactly one image side.
  const bool has_image = j.contains("image_points");
  const bool has_bearings = j.contains("bearings");
  const bool has_distances = j.contains("distances") || j.contains("ray_angles");
  std::vector<std::string> sides;
  if (has_image) sides.emplace_back("image_points");
  if (has_bearings) sides.emplace_back("bearings");
  if (has_distances) sides.emplace_back(j.contains("distances") ? "distances" : "ray_angles");
  if (sides.empty()) {
    return O::failure(Status::invalid_input,
                      "no image side: give image_points (with or without intrinsics), bearings, or distances "
                      "with ray_angles");
  }
  if (sides.size() > 1) {
    std::string both = sides[0];
    for (std::size_t i = 1; i < sides.size(); ++i) both += (i + 1 == sides.size() ? " and " : ", ") + sides[i];
    return O::failure(Status::invalid_input,
                      both + (sides.size() == 2 ? " are both given" : " are all given") + ": give exactly one image side (image_points, bearings, or distances "
                      "with ray_angles)");
  }
  if (j.contains("intrinsics") && !has_image) {
    return O::failure(Status::invalid_input, "intrinsics is given without image_points");
  }

  if (has_distances) {
    p.is_distance_problem = true;
    if (!j.contains("distances")) return O::failure(Status::invalid_input, "distances is missing (ray_angles is given)");
    if (!j.contains("ray_angles")) return O::failure(Status::invalid_input, "ray_angles is missing (distances is given)");
    if (j.contains("object_points")) {
      return O::failure(Status::invalid_input,
                        "object_points is given with distances and ray_angles: a distance problem leaves it out");
    }
    if (Fail f = read_square(j.at("distances"), "distances", p.distance_problem.distances)) return fail(*f);
    if (Fail f = read_square(j.at("ray_angles"), "ray_angles", p.distance_problem.ray_angles)) return fail(*f);
    const Eigen::Index n = p.distance_problem.distances.rows();
    if (p.distance_problem.ray_angles.rows() != n) {
      return O::failure(Status::invalid_input, "ray_angles has " + std::to_string(p.distance_problem.ray_angles.rows()) +
                                                   " rows but distances has " + std::to_string(n));
    }
    // Only distance solutions are asked of a distance problem.
    if (!has_definitions) {
      p.options.rotation = p.options.orthogonal = false;
    } else if (p.options.rotation || p.options.orthogonal) {
      return O::failure(Status::invalid_input,
                        std::string("definitions asks for \"") + (p.options.rotation ? "rotation" : "orthogonal") +
                            "\", which needs object_points: a distance problem has only \"distance\" solutions");
    }
    return O{std::move(p), Error{}};
  }

  if (!j.contains("object_points")) return O::failure(Status::invalid_input, "object_points is missing");
  if (Fail f = read_rows<3>(j.at("object_points"), "object_points", p.problem.object_points)) return fail(*f);
  const std::size_t n = p.problem.object_points.size();
  if (has_image) {
    if (Fail f = read_rows<2>(j.at("image_points"), "image_points", p.problem.image_points)) return fail(*f);
    if (Fail f = check_row_count(p.problem.image_points.size(), "image_points", n)) return fail(*f);
    if (j.contains("intrinsics")) {
      p.problem.image_kind = ImageKind::pixels;
      if (Fail f = read_intrinsics(j.at("intrinsics"), p.problem.intrinsics)) return fail(*f);
    } else {
      p.problem.image_kind = ImageKind::normalized;
    }
  } else {
    p.problem.image_kind = ImageKind::bearings;
    if (Fail f = read_rows<3>(j.at("bearings"), "bearings", p.problem.bearings)) return fail(*f);
    if (Fail f = check_row_count(p.problem.bearings.size(), "bearings", n)) return fail(*f);
  }
  return O{std::move(p), Error{}};
}

OrderedJson result_to_json(const std::optional<std::string>& id, const Result& result, const Normalized* normalized) {
  OrderedJson out = OrderedJson::object();
  out["id"] = id_json(id);

  const Configuration& c = result.configuration;
  OrderedJson configuration = OrderedJson::object();
  configuration["n"] = c.n;
  configuration["points"] = point_configuration_name(c.points);
  configuration["rays"] = ray_configuration_name(c.rays);
  OrderedJson notes = OrderedJson::array();
  for (const std::string& note : c.notes) notes.push_back(note);
  configuration["notes"] = std::move(notes);
  configuration["ill_conditioned"] = c.ill_conditioned;
  configuration["condition_number"] = c.condition_number;
  if (c.n >= 4) configuration["triple"] = OrderedJson::array({c.triple[0], c.triple[1], c.triple[2]});
  out["configuration"] = std::move(configuration);

  const bool has_points = normalized == nullptr || normalized->has_points;
  const Family* family = result.family ? &*result.family : nullptr;
  if (result.distance.requested) out["distance"] = solution_set(result.distance, distance_solution);
  if (result.rotation.requested && has_points) {
    out["rotation"] =
        solution_set(result.rotation, [](const PoseSolution& s) { return pose_solution(s, false); }, family);
  }
  if (result.orthogonal.requested && has_points) {
    out["orthogonal"] =
        solution_set(result.orthogonal, [](const PoseSolution& s) { return pose_solution(s, true); }, family);
  }
  if (result.mirror_pair) out["mirror_pair"] = mirror_pair_json(*result.mirror_pair);
  if (result.has_least_squares) {
    OrderedJson solutions = OrderedJson::array();
    for (const LeastSquaresSolution& s : result.least_squares) solutions.push_back(least_squares_solution(s));
    OrderedJson least_squares = OrderedJson::object();
    least_squares["solutions"] = std::move(solutions);
    out["least_squares"] = std::move(least_squares);
  }
  return out;
}

OrderedJson ransac_to_json(const RansacResult& r) {
  OrderedJson o = OrderedJson::object();
  OrderedJson inliers = OrderedJson::array();
  for (int i : r.inliers) inliers.push_back(i);
  o["inliers"] = std::move(inliers);
  o["iterations"] = r.iterations;
  o["R"] = rows(r.pose.R);
  o["t"] = vec(r.pose.t);
  o["center"] = vec(r.center);
  if (r.rms_px) o["rms_px"] = *r.rms_px;
  o["residual"] = r.residual;
  return o;
}

OrderedJson error_to_json(const std::optional<std::string>& id, const Error& error) {
  OrderedJson out = OrderedJson::object();
  out["id"] = id_json(id);
  OrderedJson e = OrderedJson::object();
  e["code"] = status_name(error.status);
  e["message"] = error.message;
  out["error"] = std::move(e);
  return out;
}

Outcome<Json> parse_text(const std::string& text, int first_line, std::optional<std::string>* id) {
  using O = Outcome<Json>;
  if (id != nullptr) id->reset();
  if (text.size() > kMaxTextBytes) {
    return O::failure(Status::invalid_input, "the text is " + std::to_string(text.size()) + " bytes, more than the " +
                                                 std::to_string(kMaxTextBytes) + " (64 MiB) one problem may take");
  }
  {
    // The limits first, on the stream of values alone, so that nothing too large is ever built.
    PathTracker limits;
    limits.max_values = kMaxValues;
    limits.max_depth = kMaxDepth;
    try {
      Json::sax_parse(text, &limits);
    } catch (const std::exception&) {
      // Reported by the parse below.
    }
    const std::string where = limits.path.empty() ? "the top level" : limits.path;
    if (limits.exceeded != PathTracker::Exceeded::none) {
      // Malformed text is a parse error whatever its size: read on, without the limits, to see.
      PathTracker rest;
      rest.track_paths = false;
      try {
        Json::sax_parse(text, &rest);
      } catch (const std::exception&) {
      }
      if (rest.syntax_error) return O::failure(Status::parse_error, parse_error_message(text, *rest.syntax_error, first_line));
    }
    if (limits.exceeded == PathTracker::Exceeded::values) {
      return O::failure(Status::invalid_input, "the text holds more than " + std::to_string(kMaxValues) +
                                                   " JSON values (numbers, arrays, ...), the most one problem may "
                                                   "take: the limit is reached at " + where);
    }
    if (limits.exceeded == PathTracker::Exceeded::depth) {
      return O::failure(Status::invalid_input, "the text nests arrays and objects more than " +
                                                   std::to_string(kMaxDepth) + " deep, at " + where);
    }
  }
  try {
    return O{Json::parse(text), Error{}};
  } catch (const Json::parse_error& e) {
    return O::failure(Status::parse_error, parse_error_message(text, e, first_line));
  } catch (const Json::out_of_range& e) {
    if (e.id != 406) return O::failure(Status::parse_error, e.what());
  } catch (const std::exception& e) {
    return O::failure(Status::parse_error, e.what());
  }

  // A number literal that overflows a double, e.g. 1e400. Name its place; then, to echo the id,
  // parse again with each such literal replaced by 0 (the text is well-formed otherwise).
  PathTracker tracker;
  Json::sax_parse(text, &tracker);
  const std::string where = tracker.path.empty() ? "a number" : tracker.path;
  const O failure = O::failure(Status::not_finite, where + " is not finite: " +
                                                       (tracker.token.empty() ? std::string("it") : tracker.token) +
                                                       " is too large for a double");
  if (id == nullptr) return failure;
  std::string patched = text;
  for (std::size_t attempt = 0; attempt < patched.size(); ++attempt) {
    PathTracker t;
    if (Json::sax_parse(patched, &t)) break;
    const std::size_t size = t.token.size();
    if (!t.failed || t.position < size || patched.compare(t.position - size, size, t.token) != 0) return failure;
    patched.replace(t.position - size, size, "0");
  }
  try {
    *id = read_id(Json::parse(patched));
  } catch (const std::exception&) {
    id->reset();
  }
  return failure;
}

OrderedJson solve_json(const Json& problem, bool* ok) {
  const auto report = [ok](bool value) {
    if (ok != nullptr) *ok = value;
  };
  const std::optional<std::string> id = read_id(problem);
  try {
    const Outcome<ParsedProblem> parsed = problem_from_json(problem);
    if (!parsed.ok()) {
      report(false);
      return error_to_json(id, parsed.error);
    }
    const ParsedProblem& p = parsed.value;
    const Outcome<Normalized> normalized = p.is_distance_problem ? normalize(p.distance_problem, p.options)
                                                                 : normalize(p.problem, p.options);
    if (!normalized.ok()) {
      report(false);
      return error_to_json(p.id, normalized.error);
    }
    const Outcome<Result> result = solve(normalized.value, p.options);
    if (!result.ok()) {
      report(false);
      return error_to_json(p.id, result.error);
    }
    OrderedJson out = result_to_json(p.id, result.value, &normalized.value);
    if (p.ransac) {
      const Outcome<RansacResult> robust = ransac(normalized.value, *p.ransac, p.options);
      if (!robust.ok()) {
        report(false);
        return error_to_json(p.id, robust.error);
      }
      out["ransac"] = ransac_to_json(robust.value);
    }
    report(true);
    return out;
  } catch (const std::exception& e) {
    report(false);
    return error_to_json(id, Error{Status::internal_error, std::string("unexpected exception: ") + e.what()});
  }
}

OrderedJson solve_text(const std::string& text, bool* ok, int first_line) {
  std::optional<std::string> id;
  const Outcome<Json> parsed = parse_text(text, first_line, &id);
  if (!parsed.ok()) {
    if (ok != nullptr) *ok = false;
    return error_to_json(id, parsed.error);
  }
  return solve_json(parsed.value, ok);
}

OrderedJson construction_to_json(const std::string& id, const Theorem3Construction& c) {
  OrderedJson out = OrderedJson::object();
  out["id"] = id;
  OrderedJson points = OrderedJson::array();
  OrderedJson bearings = OrderedJson::array();
  for (int i = 0; i < 3; ++i) {
    points.push_back(vec(c.object_points[static_cast<std::size_t>(i)]));
    bearings.push_back(vec(c.bearings[static_cast<std::size_t>(i)]));
  }
  out["object_points"] = std::move(points);
  out["bearings"] = std::move(bearings);
  OrderedJson info = OrderedJson::object();
  info["case"] = c.case_number;
  info["right_angle_vertex"] = c.right_angle_vertex < 0 ? OrderedJson(nullptr) : OrderedJson(c.right_angle_vertex);
  info["foot"] = vec(c.foot);
  info["center"] = vec(c.center);
  OrderedJson distances = OrderedJson::array();
  for (const std::array<double, 3>& x : c.distances) distances.push_back(OrderedJson::array({x[0], x[1], x[2]}));
  info["distances"] = std::move(distances);
  info["geometric_count"] = c.geometric_count;
  out["construction"] = std::move(info);
  return out;
}

std::string to_line(const OrderedJson& value) {
  return value.dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
}

}  // namespace pnpkit::json
