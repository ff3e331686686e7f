// The JSON interchange layer (cli/json_io.hpp): shapes of results, round trips, error messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "json_io.hpp"
#include "test_helpers.hpp"

namespace {

using pnpkit::Status;
using pnpkit::json::Json;
using pnpkit::json::OrderedJson;
namespace pj = pnpkit::json;
using namespace pnpkit::testing;

// The equilateral triangle with circumradius 1 seen from O = (0, 0, 2), looking down
// (R = diag(1, -1, -1)): the first line of examples/equilateral.jsonl.
const char* const kEquilateral =
    R"({"id": "eq", "object_points": [[1.0, 0.0, 0.0], [-0.5, 0.8660254037844386, 0.0], [-0.5, -0.8660254037844386, 0.0]],)"
    R"( "image_points": [[0.5, 0.0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]]})";

Json equilateral() { return Json::parse(kEquilateral); }

// Parses and maps; fails the test with the message when it is an error.
pj::ParsedProblem parse_ok(const Json& j) {
  const pnpkit::Outcome<pj::ParsedProblem> p = pj::problem_from_json(j);
  if (!p.ok()) FAIL(std::string(pnpkit::status_name(p.error.status)) + ": " + p.error.message);
  return p.value;
}

// The error of a problem that must be rejected by the JSON layer.
pnpkit::Error parse_error_of(const Json& j) {
  const pnpkit::Outcome<pj::ParsedProblem> p = pj::problem_from_json(j);
  REQUIRE_FALSE(p.ok());
  return p.error;
}

void require_vector(const OrderedJson& v, std::size_t size, const std::string& what) {
  INFO(what << " = " << v.dump());
  REQUIRE(v.is_array());
  REQUIRE(v.size() == size);
  for (const auto& x : v) REQUIRE(x.is_number());
}

void require_matrix3(const OrderedJson& m, const std::string& what) {
  INFO(what << " = " << m.dump());
  REQUIRE(m.is_array());
  REQUIRE(m.size() == 3);
  for (const auto& row : m) require_vector(row, 3, what + " row");
}

// The same double, bit for bit.
void require_same(double a, double b, const std::string& what) {
  if (std::memcmp(&a, &b, sizeof a) != 0) {
    assert_near(a, b, 0.0, what);  // reports both values
    FAIL(what << ": differ in sign of zero");
  }
}

// Every field of a pose solution, equal to the struct it was made from.
void require_pose(const OrderedJson& j, const pnpkit::PoseSolution& s, bool orthogonal) {
  INFO(j.dump());
  require_matrix3(j.at("R"), "R");
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      require_same(j.at("R")[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(), s.R(r, c),
                   "R(" + std::to_string(r) + "," + std::to_string(c) + ")");
    }
  }
  require_vector(j.at("t"), 3, "t");
  require_vector(j.at("center"), 3, "center");
  for (int k = 0; k < 3; ++k) {
    require_same(j.at("t")[static_cast<std::size_t>(k)].get<double>(), s.t(k), "t");
    require_same(j.at("center")[static_cast<std::size_t>(k)].get<double>(), s.center(k), "center");
  }
  require_vector(j.at("depths"), s.depths.size(), "depths");
  require_vector(j.at("distances"), s.distances.size(), "distances");
  REQUIRE(s.depths.size() >= 3);
  for (std::size_t k = 0; k < s.depths.size(); ++k) {
    require_same(j.at("depths")[k].get<double>(), s.depths[k], "depths");
    require_same(j.at("distances")[k].get<double>(), s.distances[k], "distances");
  }
  require_same(j.at("y2").get<double>(), s.y2, "y2");
  require_same(j.at("y3").get<double>(), s.y3, "y3");
  require_same(j.at("residual").get<double>(), s.residual, "residual");
  REQUIRE(j.at("case") == pnpkit::case_name(s.p3p_case));
  REQUIRE(j.at("case_meaning") == pnpkit::case_meaning(s.p3p_case));
  if (orthogonal) {
    REQUIRE(j.at("det").is_number_integer());
    REQUIRE(j.at("det").get<int>() == s.det);
    if (s.mirror_of < 0) {
      REQUIRE(j.at("mirror_of").is_null());
    } else {
      REQUIRE(j.at("mirror_of").is_number_integer());
      REQUIRE(j.at("mirror_of").get<int>() == s.mirror_of);
    }
  } else {
    REQUIRE_FALSE(j.contains("det"));
  }
}

}  // namespace

TEST_CASE("json: a result carries every documented field, equal to the C++ result", "[json]") {
  const pj::ParsedProblem p = parse_ok(equilateral());
  REQUIRE(p.id == std::optional<std::string>("eq"));
  const pnpkit::Normalized n = require_ok(pnpkit::normalize(p.problem, p.options));
  const pnpkit::Result r = require_ok(pnpkit::solve(n, p.options));
  // Through text and back, so the check covers the printed numbers too.
  const Json j = Json::parse(pj::to_line(pj::result_to_json(p.id, r, &n)));
  INFO(j.dump());

  REQUIRE(j.at("id") == "eq");
  REQUIRE_FALSE(j.contains("error"));
  const Json& c = j.at("configuration");
  REQUIRE(c.at("n") == 3);
  REQUIRE(c.at("points") == pnpkit::point_configuration_name(r.configuration.points));
  REQUIRE(c.at("rays") == pnpkit::ray_configuration_name(r.configuration.rays));
  REQUIRE(c.at("points") == "general");
  REQUIRE(c.at("notes").is_array());
  REQUIRE(c.at("notes").size() == r.configuration.notes.size());

  const Json& d = j.at("distance");
  REQUIRE(d.at("count") == 4);
  REQUIRE(d.at("upper_bound") == 4);
  REQUIRE(d.at("solutions").size() == 4);
  for (std::size_t i = 0; i < r.distance.solutions.size(); ++i) {
    const pnpkit::DistanceSolution& s = r.distance.solutions[i];
    const Json& js = d.at("solutions")[i];
    const OrderedJson o = js;  // same checks as poses
    require_vector(o.at("distances"), 3, "distances");
    for (std::size_t k = 0; k < 3; ++k) require_same(js.at("distances")[k].get<double>(), s.distances[k], "X");
    require_same(js.at("y2").get<double>(), s.y2, "y2");
    require_same(js.at("y3").get<double>(), s.y3, "y3");
    require_same(js.at("residual").get<double>(), s.residual, "residual");
    REQUIRE(js.at("case") == pnpkit::case_name(s.p3p_case));
    REQUIRE(js.at("case_meaning").is_string());
  }

  const Json& rot = j.at("rotation");
  REQUIRE(rot.at("count") == 4);
  REQUIRE(rot.at("upper_bound") == 4);
  REQUIRE(rot.at("solutions").size() == r.rotation.solutions.size());
  for (std::size_t i = 0; i < r.rotation.solutions.size(); ++i) {
    require_pose(OrderedJson(rot.at("solutions")[i]), r.rotation.solutions[i], false);
  }

  const Json& orth = j.at("orthogonal");
  REQUIRE(orth.at("count") == 8);
  REQUIRE(orth.at("upper_bound") == 8);
  REQUIRE(orth.at("solutions").size() == r.orthogonal.solutions.size());
  for (std::size_t i = 0; i < r.orthogonal.solutions.size(); ++i) {
    const Json& js = orth.at("solutions")[i];
    require_pose(OrderedJson(js), r.orthogonal.solutions[i], true);
    const int det = js.at("det").get<int>();
    REQUIRE((det == 1 || det == -1));
    if (!js.at("mirror_of").is_null()) {
      const int m = js.at("mirror_of").get<int>();
      REQUIRE(m >= 0);
      REQUIRE(m < 8);
    }
  }
}

TEST_CASE("json: result fields come in the documented order, id first", "[json]") {
  const OrderedJson out = pj::solve_json(equilateral());
  std::vector<std::string> keys;
  for (auto it = out.begin(); it != out.end(); ++it) keys.push_back(it.key());
  REQUIRE(keys == std::vector<std::string>{"id", "configuration", "distance", "rotation", "orthogonal"});
  std::vector<std::string> config_keys;
  for (auto it = out.at("configuration").begin(); it != out.at("configuration").end(); ++it) {
    config_keys.push_back(it.key());
  }
  REQUIRE(config_keys ==
          std::vector<std::string>{"n", "points", "rays", "notes", "ill_conditioned", "condition_number"});
  std::vector<std::string> set_keys;
  for (auto it = out.at("rotation").begin(); it != out.at("rotation").end(); ++it) set_keys.push_back(it.key());
  REQUIRE(set_keys == std::vector<std::string>{"count", "upper_bound", "solutions"});
}

TEST_CASE("json: an empty upper bound is printed as null", "[json]") {
  pnpkit::Result r;
  r.configuration.n = 3;
  r.rotation.requested = true;  // upper_bound left empty, as for an infinite set
  const OrderedJson j = pj::result_to_json(std::nullopt, r);
  REQUIRE(j.at("id").is_null());
  REQUIRE(j.at("rotation").at("upper_bound").is_null());
  REQUIRE(j.at("rotation").at("count") == 0);
  REQUIRE(j.at("rotation").at("solutions").empty());
  REQUIRE_FALSE(j.contains("distance"));
  REQUIRE_FALSE(j.contains("orthogonal"));
}

TEST_CASE("json: doubles are printed short and round-trip exactly", "[json]") {
  REQUIRE(pj::to_line(OrderedJson(0.1)) == "0.1");
  REQUIRE(pj::to_line(OrderedJson(0.1 + 0.2)) == "0.30000000000000004");
  REQUIRE(pj::to_line(OrderedJson(2.0)) == "2.0");
  REQUIRE(pj::to_line(OrderedJson(1e-9)) == "1e-09");

  Rng rng(Catch::getResultCapture().getCurrentTestName());
  std::vector<double> values = {0.1, 1.0 / 3.0, std::sqrt(2.0), -0.0, 5e-324, 1e308, -2.2250738585072014e-308,
                                std::nextafter(1.0, 2.0), std::numeric_limits<double>::max()};
  for (int i = 0; i < 2000; ++i) {
    values.push_back(rng.normal() * std::pow(10.0, rng.uniform(-300, 300)));
    values.push_back(rng.uniform(-1, 1));
  }
  OrderedJson array = OrderedJson::array();
  for (double v : values) array.push_back(v);
  const std::string text = pj::to_line(array);
  const Json back = Json::parse(text);
  REQUIRE(back.size() == values.size());
  for (std::size_t i = 0; i < values.size(); ++i) require_same(back[i].get<double>(), values[i], "value " + std::to_string(i));

  // Input numbers reach the problem unchanged.
  Json j = equilateral();
  j["object_points"][2][0] = values[20];
  j["image_points"][1][1] = values[21];
  const pj::ParsedProblem p = parse_ok(Json::parse(j.dump()));
  require_same(p.problem.object_points[2].x(), values[20], "object_points[2][0]");
  require_same(p.problem.image_points[1].y(), values[21], "image_points[1][1]");
}

TEST_CASE("json: each image side maps onto the Problem", "[json]") {
  SECTION("normalized") {
    const pj::ParsedProblem p = parse_ok(equilateral());
    REQUIRE_FALSE(p.is_distance_problem);
    REQUIRE(p.problem.image_kind == pnpkit::ImageKind::normalized);
    REQUIRE(p.problem.object_points.size() == 3);
    REQUIRE(p.problem.image_points.size() == 3);
    assert_near(p.problem.object_points[1], pnpkit::Vec3(-0.5, 0.8660254037844386, 0.0), 0.0, "M2");
    assert_near(p.problem.image_points[2], pnpkit::Vec2(-0.25, 0.4330127018922193), 0.0, "m3");
    REQUIRE(p.options.distance);
    REQUIRE(p.options.rotation);
    REQUIRE(p.options.orthogonal);
    REQUIRE(p.options.tolerance == 1e-9);
  }
  SECTION("pixels, skew defaults to 0") {
    Json j = equilateral();
    j["intrinsics"] = {{"fx", 800}, {"fy", 810.5}, {"cx", 320}, {"cy", 240}};
    j["tolerance"] = 1e-7;
    const pj::ParsedProblem p = parse_ok(j);
    REQUIRE(p.problem.image_kind == pnpkit::ImageKind::pixels);
    REQUIRE(p.problem.intrinsics.fx == 800);
    REQUIRE(p.problem.intrinsics.fy == 810.5);
    REQUIRE(p.problem.intrinsics.cx == 320);
    REQUIRE(p.problem.intrinsics.cy == 240);
    REQUIRE(p.problem.intrinsics.skew == 0);
    REQUIRE(p.options.tolerance == 1e-7);
    j["intrinsics"]["skew"] = 0.25;
    REQUIRE(parse_ok(j).problem.intrinsics.skew == 0.25);
  }
  SECTION("bearings") {
    Json j = equilateral();
    j.erase("image_points");
    j["bearings"] = {{1, 0, 2}, {-0.5, -0.8660254037844386, 2}, {-0.5, 0.8660254037844386, -2}};
    const pj::ParsedProblem p = parse_ok(j);
    REQUIRE(p.problem.image_kind == pnpkit::ImageKind::bearings);
    REQUIRE(p.problem.bearings.size() == 3);
    assert_near(p.problem.bearings[2], pnpkit::Vec3(-0.5, 0.8660254037844386, -2), 0.0, "b3");
  }
  SECTION("distances and ray_angles: only distance solutions by default") {
    const Json j = Json::parse(R"({"distances": [[0, 1, 2], [1, 0, 1.5], [2, 1.5, 0]],
                                   "ray_angles": [[0, 0.1, 0.2], [0.1, 0, 0.15], [0.2, 0.15, 0]]})");
    const pj::ParsedProblem p = parse_ok(j);
    REQUIRE(p.is_distance_problem);
    REQUIRE_FALSE(p.id.has_value());
    REQUIRE(p.distance_problem.distances.rows() == 3);
    REQUIRE(p.distance_problem.distances.cols() == 3);
    REQUIRE(p.distance_problem.distances(1, 2) == 1.5);
    REQUIRE(p.distance_problem.ray_angles(2, 0) == 0.2);
    REQUIRE(p.options.distance);
    REQUIRE_FALSE(p.options.rotation);
    REQUIRE_FALSE(p.options.orthogonal);
  }
  SECTION("construction is informational and ignored") {
    Json j = equilateral();
    j["construction"] = {{"case", 1}, {"anything", {1, 2, 3}}};
    parse_ok(j);
  }
}

TEST_CASE("json: shape and type errors name the place", "[json]") {
  struct Case {
    const char* what;
    Status status;
    const char* message;  // a part of the message
  };
  const std::string op = R"("object_points": [[1.0, 0.0, 0.0], [-0.5, 0.8660254037844386, 0.0], [-0.5, -0.8660254037844386, 0.0]])";
  const std::string ip = R"("image_points": [[0.5, 0.0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]])";
  const std::string k = R"("intrinsics": {"fx": 800, "fy": 800, "cx": 320, "cy": 240})";
  const std::string dm = R"("distances": [[0, 1, 1], [1, 0, 1], [1, 1, 0]])";
  const std::string am = R"("ray_angles": [[0, 0.1, 0.1], [0.1, 0, 0.1], [0.1, 0.1, 0]])";
  const std::vector<std::pair<std::string, Case>> cases = {
      {R"({"id": "a", "object_points": [[0, 0, 0], [1, 0, 0], [0, "x", 0]], )" + ip + "}",
       {"entry not a number", Status::invalid_input, "object_points[2][1] is not a number"}},
      {R"({"id": "a", "object_points": [[0, 0, 0], [1, 0, 0], [0, true, 0]], )" + ip + "}",
       {"boolean entry", Status::invalid_input, "object_points[2][1] is not a number"}},
      {R"({"object_points": [[0, 0, 0], [1, 0], [0, 1, 0]], )" + ip + "}",
       {"short row", Status::invalid_input, "object_points[1] has 2 entries, expected 3"}},
      {R"({"object_points": [[0, 0, 0], 7, [0, 1, 0]], )" + ip + "}",
       {"row not an array", Status::invalid_input, "object_points[1] is not an array"}},
      {R"({"object_points": {"a": 1}, )" + ip + "}",
       {"not an array", Status::invalid_input, "object_points is not an array"}},
      {"{" + op + R"(, "image_points": [[0.5, 0.0], [-0.25, -0.43]]})",
       {"row count", Status::invalid_input, "image_points has 2 rows but object_points has 3"}},
      {"{" + op + R"(, "image_points": [[0.5, 0.0], [-0.25, -0.43, 1], [0, 0]]})",
       {"image row width", Status::invalid_input, "image_points[1] has 3 entries, expected 2"}},
      {"{" + op + R"(, "image_points": [[0.5, 0.0], [-0.25, null], [0, 0]]})",
       {"null entry", Status::invalid_input, "image_points[1][1] is not a number"}},
      {"{" + op + R"(, "bearings": [[0, 0, 1], [0, 1, 1]]})",
       {"bearings count", Status::invalid_input, "bearings has 2 rows but object_points has 3"}},
      {"{" + op + R"(, "bearings": [[0, 0, 1], [0, 1], [1, 0, 1]]})",
       {"bearing width", Status::invalid_input, "bearings[1] has 2 entries, expected 3"}},
      {"{" + op + ", " + ip + R"(, "intrinsics": {"fy": 800, "cx": 320, "cy": 240}})",
       {"fx missing", Status::invalid_input, "intrinsics.fx is missing"}},
      {"{" + op + ", " + ip + R"(, "intrinsics": {"fx": 800, "fy": 800, "cx": 320}})",
       {"cy missing", Status::invalid_input, "intrinsics.cy is missing"}},
      {"{" + op + ", " + ip + R"(, "intrinsics": {"fx": 800, "fy": "800", "cx": 320, "cy": 240}})",
       {"fy a string", Status::invalid_input, "intrinsics.fy is not a number"}},
      {"{" + op + ", " + ip + R"(, "intrinsics": {"fx": 800, "fy": 800, "cx": 320, "cy": 240, "skew": []}})",
       {"skew an array", Status::invalid_input, "intrinsics.skew is not a number"}},
      {"{" + op + ", " + ip + R"(, "intrinsics": {"fx": 800, "fy": 800, "cx": 320, "cy": 240, "k1": 0}})",
       {"unknown intrinsics field", Status::invalid_input, R"(unknown field "intrinsics.k1")"}},
      {"{" + op + ", " + ip + R"(, "intrinsics": [800, 800, 320, 240]})",
       {"intrinsics an array", Status::invalid_input, "intrinsics is not an object"}},
      {"{" + op + ", " + ip + R"(, "tolerence": 1e-6})",
       {"unknown field", Status::invalid_input, R"(unknown field "tolerence")"}},
      {"{" + op + ", " + ip + R"(, "bearings": [[0, 0, 1], [0, 1, 1], [1, 0, 1]]})",
       {"two image sides", Status::invalid_input, "image_points and bearings are both given"}},
      {"{" + op + ", " + ip + ", " + dm + ", " + am + "}",
       {"image points and distances", Status::invalid_input, "image_points and distances are both given"}},
      {"{" + op + "}", {"no image side", Status::invalid_input, "no image side"}},
      {"{" + ip + "}", {"no object points", Status::invalid_input, "object_points is missing"}},
      {"{" + op + R"(, "bearings": [[0, 0, 1], [0, 1, 1], [1, 0, 1]], )" + k + "}",
       {"intrinsics with bearings", Status::invalid_input, "intrinsics is given without image_points"}},
      {"{" + op + ", " + ip + R"(, "definitions": ["distance", "rotaton"]})",
       {"bad definition", Status::invalid_input, R"(definitions[1] "rotaton" is not one of)"}},
      {"{" + op + ", " + ip + R"(, "definitions": []})",
       {"no definitions", Status::invalid_input, "definitions is empty"}},
      {"{" + op + ", " + ip + R"(, "definitions": "rotation"})",
       {"definitions a string", Status::invalid_input, "definitions is not an array"}},
      {"{" + op + ", " + ip + R"(, "definitions": [2]})",
       {"definition a number", Status::invalid_input, "definitions[0] is not a string"}},
      {"{" + op + ", " + ip + R"(, "tolerance": 0})",
       {"tolerance zero", Status::invalid_tolerance, "tolerance must be a positive"}},
      {"{" + op + ", " + ip + R"(, "tolerance": -1e-9})",
       {"tolerance negative", Status::invalid_tolerance, "tolerance"}},
      {"{" + op + ", " + ip + R"(, "tolerance": "1e-9"})",
       {"tolerance a string", Status::invalid_input, "tolerance is not a number"}},
      {R"({"id": 7, )" + op + ", " + ip + "}", {"id a number", Status::invalid_input, "id is not a string"}},
      {"[1, 2, 3]", {"not an object", Status::invalid_input, "must be a JSON object"}},
      {"{" + dm + "}", {"distances alone", Status::invalid_input, "ray_angles is missing"}},
      {"{" + am + "}", {"ray_angles alone", Status::invalid_input, "distances is missing"}},
      {"{" + op + ", " + dm + ", " + am + "}",
       {"distances with object points", Status::invalid_input, "object_points is given with distances"}},
      {R"({"distances": [[0, 1, 1], [1, 0], [1, 1, 0]], )" + am + "}",
       {"distances not square", Status::invalid_input, "distances[1] has 2 entries but distances has 3 rows"}},
      {R"({"distances": [[0, 1], [1, 0]], )" + am + "}",
       {"matrix sizes differ", Status::invalid_input, "ray_angles has 3 rows but distances has 2"}},
      {"{" + dm + R"(, "ray_angles": [[0, 0.1, 0.1], [0.1, 0, "a"], [0.1, 0.1, 0]]})",
       {"angle a string", Status::invalid_input, "ray_angles[1][2] is not a number"}},
      {"{" + dm + ", " + am + R"(, "definitions": ["distance", "rotation"]})",
       {"rotation of a distance problem", Status::invalid_input, "needs object_points"}},
      {"{" + op + ", " + ip + R"(, "ransac": 3})", {"ransac a number", Status::invalid_input, "ransac is not an object"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "treshold": 1}})",
       {"unknown ransac field", Status::invalid_input, R"(unknown field "ransac.treshold")"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "threshold_px": 2}})",
       {"both thresholds", Status::invalid_input, "ransac.threshold_px and ransac.threshold are both given"}},
      {"{" + op + ", " + ip + ", " + k + R"(, "ransac": {"threshold": 0.01, "threshold_px": 2}})",
       {"both thresholds, intrinsics", Status::invalid_input, "ransac.threshold_px and ransac.threshold are both given"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold_px": 2}})",
       {"threshold_px without intrinsics", Status::invalid_input, "ransac.threshold_px is given without intrinsics"}},
      {"{" + op + R"(, "bearings": [[0, 0, 1], [0, 1, 1], [1, 0, 1]], "ransac": {"threshold_px": 2}})",
       {"threshold_px with bearings", Status::invalid_input, "ransac.threshold_px is given without intrinsics"}},
      {"{" + op + ", " + ip + ", " + k + R"(, "ransac": {"threshold": 0.01}})",
       {"threshold with intrinsics", Status::invalid_input, "ransac.threshold is given with intrinsics"}},
      {"{" + op + ", " + ip + R"(, "ransac": {}})", {"no threshold", Status::invalid_input, "ransac.threshold is missing"}},
      {"{" + op + ", " + ip + ", " + k + R"(, "ransac": {"seed": 1}})",
       {"no threshold_px", Status::invalid_input, "ransac.threshold_px is missing"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": "0.01"}})",
       {"threshold a string", Status::invalid_input, "ransac.threshold is not a number"}},
      {"{" + op + ", " + ip + ", " + k + R"(, "ransac": {"threshold_px": null}})",
       {"threshold_px null", Status::invalid_input, "ransac.threshold_px is not a number"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "confidence": "high"}})",
       {"confidence a string", Status::invalid_input, "ransac.confidence is not a number"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "max_iterations": 2.5}})",
       {"max_iterations a fraction", Status::invalid_input, "ransac.max_iterations is not an integer"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "max_iterations": 10000000000}})",
       {"max_iterations too large", Status::invalid_input, "ransac.max_iterations is 10000000000, out of range"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "seed": -1}})",
       {"seed negative", Status::invalid_input, "ransac.seed is not a non-negative integer"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "seed": 1.5}})",
       {"seed a fraction", Status::invalid_input, "ransac.seed is not a non-negative integer"}},
      {"{" + op + ", " + ip + R"(, "ransac": {"threshold": 0.01, "seed": "1"}})",
       {"seed a string", Status::invalid_input, "ransac.seed is not a non-negative integer"}},
  };
  for (const auto& [text, c] : cases) {
    INFO(c.what << ": " << text);
    const Json j = Json::parse(text);
    const pnpkit::Error e = parse_error_of(j);
    INFO("got " << pnpkit::status_name(e.status) << ": " << e.message);
    REQUIRE(e.status == c.status);
    REQUIRE_THAT(e.message, Catch::Contains(c.message));

    // The same through the whole pipeline, as an error object.
    bool ok = true;
    const OrderedJson out = pj::solve_json(j, &ok);
    REQUIRE_FALSE(ok);
    REQUIRE(out.size() == 2);
    REQUIRE(out.at("error").at("code") == pnpkit::status_name(c.status));
    REQUIRE(out.at("error").at("message") == e.message);
    const bool has_id = j.is_object() && j.contains("id") && j.at("id").is_string();
    if (has_id) {
      REQUIRE(out.at("id") == j.at("id").get<std::string>());
    } else {
      REQUIRE(out.at("id").is_null());
    }
  }
}

TEST_CASE("json: unknown-field errors echo the id", "[json]") {
  Json j = equilateral();
  j["tolerence"] = 1e-6;
  const OrderedJson out = pj::solve_json(j);
  REQUIRE(out.at("id") == "eq");
  REQUIRE(out.at("error").at("code") == "invalid_input");
  REQUIRE(out.at("error").at("message") == R"(unknown field "tolerence")");
}

TEST_CASE("json: value errors come from the core, mapped to the error object", "[json]") {
  SECTION("zero focal length") {
    Json j = equilateral();
    j["intrinsics"] = {{"fx", 0}, {"fy", 800}, {"cx", 320}, {"cy", 240}};
    const OrderedJson out = pj::solve_json(j);
    INFO(out.dump());
    REQUIRE(out.at("id") == "eq");
    REQUIRE(out.at("error").at("code") == "invalid_intrinsics");
  }
  SECTION("coincident control points") {
    Json j = equilateral();
    j["object_points"][1] = j["object_points"][0];
    const OrderedJson out = pj::solve_json(j);
    INFO(out.dump());
    REQUIRE(out.at("error").at("code") == "coincident_points");
  }
  SECTION("two points are too few") {
    Json j = equilateral();
    j["object_points"].erase(2);
    j["image_points"].erase(2);
    const OrderedJson out = pj::solve_json(j);
    INFO(out.dump());
    REQUIRE(out.at("id") == "eq");
    REQUIRE(out.at("error").at("code") == "invalid_count");
  }
  SECTION("four points are solved (n >= 4 is no longer an error)") {
    Json j = equilateral();
    j["object_points"].push_back({0.3, 0.2, 0.4});  // seen by the camera at (0, 0, 2) looking down
    j["image_points"].push_back({0.3 / 1.6, -0.2 / 1.6});
    bool ok = false;
    const OrderedJson out = pj::solve_json(j, &ok);
    INFO(out.dump());
    REQUIRE(ok);
    REQUIRE(out.at("configuration").at("n") == 4);
    REQUIRE(out.at("rotation").at("count").get<int>() >= 1);
    REQUIRE(out.contains("least_squares"));
  }
}

TEST_CASE("json: a number too large for a double is not_finite and names its place", "[json]") {
  const std::string text =
      R"({"object_points": [[1.0, 1e400, 0.0], [-0.5, 0.8660254037844386, 0.0], [-0.5, -0.8660254037844386, 0.0]],)"
      R"( "image_points": [[0.5, 0.0], [-0.25, -0.4330127018922193], [-0.25, -1e999]], "id": "big"})";
  std::optional<std::string> id;
  const pnpkit::Outcome<Json> parsed = pj::parse_text(text, 1, &id);
  REQUIRE_FALSE(parsed.ok());
  REQUIRE(parsed.error.status == Status::not_finite);
  REQUIRE_THAT(parsed.error.message, Catch::Contains("object_points[0][1]"));
  REQUIRE_THAT(parsed.error.message, Catch::Contains("1e400"));
  REQUIRE(id == std::optional<std::string>("big"));  // read although it comes after the huge numbers

  bool ok = true;
  const OrderedJson out = pj::solve_text(text, &ok);
  REQUIRE_FALSE(ok);
  REQUIRE(out.at("id") == "big");
  REQUIRE(out.at("error").at("code") == "not_finite");
}

TEST_CASE("json: malformed JSON is parse_error with the position", "[json]") {
  const pnpkit::Outcome<Json> a = pj::parse_text(R"({"id": "x", "object_points": [[1, 2, 3]], oops})", 1);
  REQUIRE_FALSE(a.ok());
  REQUIRE(a.error.status == Status::parse_error);
  REQUIRE_THAT(a.error.message, Catch::StartsWith("parse error at line 1, column 43"));

  // Lines of a JSON Lines file are counted from first_line; columns within the line.
  const pnpkit::Outcome<Json> b = pj::parse_text(R"({"a": x})", 7);
  REQUIRE(b.error.status == Status::parse_error);
  REQUIRE_THAT(b.error.message, Catch::StartsWith("parse error at line 7, column 7"));

  const pnpkit::Outcome<Json> c = pj::parse_text("{\n  \"a\": 1\n  \"b\": 2\n}", 1);
  REQUIRE(c.error.status == Status::parse_error);
  REQUIRE_THAT(c.error.message, Catch::StartsWith("parse error at line 3, column 5"));

  const pnpkit::Outcome<Json> d = pj::parse_text(R"({"a": 1)", 1);
  REQUIRE(d.error.status == Status::parse_error);
  REQUIRE_THAT(d.error.message, Catch::Contains("unexpected end of input"));

  bool ok = true;
  const OrderedJson out = pj::solve_text("{not json", &ok);
  REQUIRE_FALSE(ok);
  REQUIRE(out.at("id").is_null());
  REQUIRE(out.at("error").at("code") == "parse_error");
  REQUIRE(pnpkit::status_name(Status::parse_error) == std::string("parse_error"));
}

TEST_CASE("json: the requested definitions give only those sets", "[json]") {
  const auto keys_of = [](const Json& definitions) {
    Json j = equilateral();
    if (!definitions.is_null()) j["definitions"] = definitions;
    bool ok = false;
    const OrderedJson out = pj::solve_json(j, &ok);
    INFO(out.dump());
    REQUIRE(ok);
    std::vector<std::string> keys;
    for (const char* k : {"distance", "rotation", "orthogonal"}) {
      if (out.contains(k)) keys.emplace_back(k);
    }
    return keys;
  };
  using V = std::vector<std::string>;
  REQUIRE(keys_of(Json()) == V{"distance", "rotation", "orthogonal"});
  REQUIRE(keys_of(Json{"rotation"}) == V{"rotation"});
  REQUIRE(keys_of(Json{"orthogonal", "distance"}) == V{"distance", "orthogonal"});
  REQUIRE(keys_of(Json{"distance"}) == V{"distance"});
  REQUIRE(keys_of(Json{"rotation", "rotation"}) == V{"rotation"});

  // A distance problem gives the distance set only.
  const Json dp = Json::parse(R"({"id": "d",
      "distances": [[0.0, 1.7320508075688772, 1.7320508075688772], [1.7320508075688772, 0.0, 1.7320508075688772],
                    [1.7320508075688772, 1.7320508075688772, 0.0]],
      "ray_angles": [[0.0, 0.7953988301841436, 0.7953988301841436], [0.7953988301841436, 0.0, 0.7953988301841436],
                     [0.7953988301841436, 0.7953988301841436, 0.0]]})");
  bool ok = false;
  const OrderedJson out = pj::solve_json(dp, &ok);
  INFO(out.dump());
  REQUIRE(ok);
  REQUIRE(out.at("id") == "d");
  REQUIRE(out.at("distance").at("count") == 4);
  REQUIRE_FALSE(out.contains("rotation"));
  REQUIRE_FALSE(out.contains("orthogonal"));
}

TEST_CASE("json: a Theorem 3 construction is a problem line that solves to four poses", "[json]") {
  const std::array<pnpkit::Vec3, 3> triangle = {pnpkit::Vec3(1, 0, 0), pnpkit::Vec3(-0.5, 0.8660254037844386, 0),
                                                pnpkit::Vec3(-0.5, -0.8660254037844386, 0)};
  const pnpkit::Theorem3Construction c = require_ok(pnpkit::construct_theorem3(triangle, 2.0));
  const OrderedJson line = pj::construction_to_json("t3", c);
  INFO(line.dump());
  REQUIRE(line.at("id") == "t3");
  REQUIRE(line.at("object_points").size() == 3);
  REQUIRE(line.at("bearings").size() == 3);
  const OrderedJson& info = line.at("construction");
  REQUIRE(info.at("case") == c.case_number);
  require_vector(info.at("foot"), 3, "foot");
  require_vector(info.at("center"), 3, "center");
  REQUIRE(info.at("distances").size() == c.distances.size());
  for (const auto& x : info.at("distances")) require_vector(x, 3, "distances");
  REQUIRE(info.at("geometric_count") == c.geometric_count);

  bool ok = false;
  const OrderedJson out = pj::solve_text(pj::to_line(line), &ok);
  INFO(out.dump());
  REQUIRE(ok);
  REQUIRE(out.at("id") == "t3");
  REQUIRE(out.at("rotation").at("count") == 4);
}

// ---- n >= 4 ----

namespace {

// Points seen by the camera (R, t): normalized image points, or pixels through K.
pnpkit::Problem seen_by(const std::vector<pnpkit::Vec3>& points, const pnpkit::Mat3& R, const pnpkit::Vec3& t,
                        bool pixels = false) {
  pnpkit::Problem p;
  p.image_kind = pixels ? pnpkit::ImageKind::pixels : pnpkit::ImageKind::normalized;
  p.intrinsics = pnpkit::Intrinsics{800, 780, 320, 240, 0.5};
  for (const pnpkit::Vec3& M : points) {
    const pnpkit::Vec3 X = R * M + t;
    const double u = X.x() / X.z(), v = X.y() / X.z();
    p.object_points.push_back(M);
    if (pixels) {
      p.image_points.emplace_back(p.intrinsics.fx * u + p.intrinsics.skew * v + p.intrinsics.cx,
                                  p.intrinsics.fy * v + p.intrinsics.cy);
    } else {
      p.image_points.emplace_back(u, v);
    }
  }
  return p;
}

// Solves and prints; the JSON through text and back, so the printed numbers are covered too.
struct Solved {
  pnpkit::Normalized normalized;
  pnpkit::Result result;
  Json json;
};

Solved solve_to_json(const pnpkit::Problem& p, const std::string& id) {
  Solved s;
  s.normalized = require_ok(pnpkit::normalize(p));
  s.result = require_ok(pnpkit::solve(s.normalized));
  s.json = Json::parse(pj::to_line(pj::result_to_json(id, s.result, &s.normalized)));
  return s;
}

void require_same_vec(const Json& j, const pnpkit::Vec3& v, const std::string& what) {
  require_vector(OrderedJson(j), 3, what);
  for (std::size_t k = 0; k < 3; ++k) require_same(j[k].get<double>(), v(static_cast<Eigen::Index>(k)), what);
}

// The configuration's n >= 4 fields, equal to the C++ ones.
void require_configuration(const Json& c, const pnpkit::Configuration& cc) {
  REQUIRE(c.at("n") == cc.n);
  REQUIRE(c.at("ill_conditioned").is_boolean());
  REQUIRE(c.at("ill_conditioned").get<bool>() == cc.ill_conditioned);
  REQUIRE(c.at("condition_number").is_number());
  require_same(c.at("condition_number").get<double>(), cc.condition_number, "condition_number");
  REQUIRE(c.at("triple").is_array());
  REQUIRE(c.at("triple").size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    REQUIRE(c.at("triple")[k].is_number_integer());
    REQUIRE(c.at("triple")[k].get<int>() == cc.triple[k]);
  }
}

// least_squares {solutions: [{R, t, center, residual, cost, rms_px?}]}, equal to the C++ set.
void require_least_squares(const Json& j, const pnpkit::Result& r, bool with_rms) {
  REQUIRE(r.has_least_squares);
  const Json& ls = j.at("least_squares");
  REQUIRE(ls.is_object());
  REQUIRE(ls.at("solutions").is_array());
  REQUIRE(ls.at("solutions").size() == r.least_squares.size());
  for (std::size_t i = 0; i < r.least_squares.size(); ++i) {
    const Json& js = ls.at("solutions")[i];
    const pnpkit::LeastSquaresSolution& s = r.least_squares[i];
    INFO("least_squares[" << i << "] = " << js.dump());
    require_matrix3(OrderedJson(js.at("R")), "R");
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        require_same(js.at("R")[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)].get<double>(), s.R(a, b), "R");
    require_same_vec(js.at("t"), s.t, "t");
    require_same_vec(js.at("center"), s.center, "center");
    require_same(js.at("residual").get<double>(), s.residual, "residual");
    require_same(js.at("cost").get<double>(), s.cost, "cost");
    REQUIRE(js.contains("rms_px") == with_rms);
    REQUIRE(s.rms_px.has_value() == with_rms);
    if (with_rms) require_same(js.at("rms_px").get<double>(), *s.rms_px, "rms_px");
  }
}

// A Problem as a problem object: object_points and its image side (intrinsics with pixels).
Json problem_json(const pnpkit::Problem& p) {
  Json j = Json::object();
  j["object_points"] = Json::array();
  for (const pnpkit::Vec3& m : p.object_points) j["object_points"].push_back({m.x(), m.y(), m.z()});
  if (p.image_kind == pnpkit::ImageKind::bearings) {
    j["bearings"] = Json::array();
    for (const pnpkit::Vec3& b : p.bearings) j["bearings"].push_back({b.x(), b.y(), b.z()});
    return j;
  }
  j["image_points"] = Json::array();
  for (const pnpkit::Vec2& u : p.image_points) j["image_points"].push_back({u.x(), u.y()});
  if (p.image_kind == pnpkit::ImageKind::pixels) {
    const pnpkit::Intrinsics& K = p.intrinsics;
    j["intrinsics"] = {{"fx", K.fx}, {"fy", K.fy}, {"cx", K.cx}, {"cy", K.cy}, {"skew", K.skew}};
  }
  return j;
}

std::vector<std::string> keys_of(const OrderedJson& j) {
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  return keys;
}

// Ten points in general position, in front of a camera with a generic pose.
std::vector<pnpkit::Vec3> ten_points(const pnpkit::Mat3& R, const pnpkit::Vec3& t, Rng& rng) {
  std::vector<pnpkit::Vec3> points;
  for (int i = 0; i < 10; ++i) {
    const pnpkit::Vec3 X(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(4, 8));  // camera frame
    points.push_back(R.transpose() * (X - t));
  }
  return points;
}

}  // namespace

TEST_CASE("json: a noise-free 10-point problem carries least_squares and the configuration fields", "[json]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  const pnpkit::Mat3 R = rng.rotation();
  const pnpkit::Vec3 t(0.3, -0.2, 0.5);
  const std::vector<pnpkit::Vec3> points = ten_points(R, t, rng);
  for (const bool pixels : {false, true}) {
    INFO((pixels ? "pixels" : "normalized"));
    const Solved s = solve_to_json(seen_by(points, R, t, pixels), "ten");
    const Json& j = s.json;
    INFO(j.dump());
    REQUIRE(j.at("id") == "ten");
    REQUIRE(j.at("configuration").at("points") == "general");
    require_configuration(j.at("configuration"), s.result.configuration);
    REQUIRE(j.at("configuration").at("ill_conditioned") == false);
    REQUIRE(j.at("rotation").at("count") == 1);
    REQUIRE(j.at("rotation").at("upper_bound") == 4);
    REQUIRE_FALSE(j.at("rotation").contains("family"));
    REQUIRE_FALSE(j.at("orthogonal").contains("family"));
    REQUIRE_FALSE(j.contains("mirror_pair"));
    const Json& rot = j.at("rotation").at("solutions")[0];
    REQUIRE(rot.at("depths").size() == 10);
    REQUIRE(rot.at("distances").size() == 10);
    REQUIRE_FALSE(rot.contains("cost"));  // exact solutions carry no cost
    REQUIRE(s.result.least_squares.size() >= 1);
    require_least_squares(j, s.result, pixels);
    // The best minimum is the true pose, at zero cost.
    const pnpkit::LeastSquaresSolution& best = s.result.least_squares[0];
    assert_near(best.R, R, 1e-8, "least_squares[0].R");
    assert_near(best.t, t, 1e-8, "least_squares[0].t");
    REQUIRE(best.cost < 1e-12);
    // Keys in order: the extra sets after the documented ones.
    std::vector<std::string> keys;
    const OrderedJson ordered = pj::result_to_json(std::string("ten"), s.result, &s.normalized);
    for (auto it = ordered.begin(); it != ordered.end(); ++it) keys.push_back(it.key());
    REQUIRE(keys == std::vector<std::string>{"id", "configuration", "distance", "rotation", "orthogonal", "least_squares"});
  }
}

TEST_CASE("json: a coplanar 6-point problem has one rotation and its reflection", "[json]") {
  const std::vector<pnpkit::Vec3> points = {{-1, -0.5, 0}, {1.2, -0.7, 0}, {0.9, 1.1, 0},
                                            {-0.8, 0.9, 0}, {0.1, 0.2, 0},  {0.4, -1.3, 0}};
  const pnpkit::Mat3 R = Eigen::AngleAxisd(0.4, pnpkit::Vec3(0.2, 0.9, 0.3).normalized()).toRotationMatrix();
  const pnpkit::Vec3 t(0.1, -0.2, 5);
  const Solved s = solve_to_json(seen_by(points, R, t), "plane");
  const Json& j = s.json;
  INFO(j.dump());
  REQUIRE(j.at("configuration").at("points") == "coplanar");
  require_configuration(j.at("configuration"), s.result.configuration);
  REQUIRE(j.at("rotation").at("count") == 1);
  REQUIRE(j.at("rotation").at("upper_bound") == 1);
  REQUIRE(j.at("orthogonal").at("count") == 2);
  REQUIRE(j.at("orthogonal").at("upper_bound") == 2);
  REQUIRE(j.at("distance").at("count") == 1);
  REQUIRE_FALSE(j.at("rotation").contains("family"));
  REQUIRE_FALSE(j.contains("mirror_pair"));
  const Json& orth = j.at("orthogonal").at("solutions");
  REQUIRE(orth[0].at("det").get<int>() == -orth[1].at("det").get<int>());
  REQUIRE(orth[0].at("mirror_of") == 1);
  REQUIRE(orth[1].at("mirror_of") == 0);
  for (std::size_t i = 0; i < 2; ++i) require_pose(OrderedJson(orth[i]), s.result.orthogonal.solutions[i], true);
  assert_near(s.result.rotation.solutions.at(0).R, R, 1e-9, "R");
  require_least_squares(j, s.result, false);
  REQUIRE(s.result.least_squares.size() >= 1);
}

TEST_CASE("json: collinear points give a family inside rotation and orthogonal, upper_bound null", "[json]") {
  std::vector<pnpkit::Vec3> points;
  for (double step : {-1.5, -0.7, 0.0, 0.6, 1.4}) points.push_back(pnpkit::Vec3(0.2, -0.1, 0.3) + step * pnpkit::Vec3(1, 0.5, 0.2));
  const pnpkit::Mat3 R = Eigen::AngleAxisd(0.3, pnpkit::Vec3(-0.4, 0.2, 0.9).normalized()).toRotationMatrix();
  const pnpkit::Vec3 t(0.3, 0.2, 6);
  const Solved s = solve_to_json(seen_by(points, R, t), "line");
  const Json& j = s.json;
  INFO(j.dump());
  REQUIRE(j.at("configuration").at("points") == "collinear");
  require_configuration(j.at("configuration"), s.result.configuration);
  REQUIRE(s.result.family.has_value());
  const pnpkit::Family& f = *s.result.family;
  for (const char* set : {"rotation", "orthogonal"}) {
    INFO(set);
    const Json& js = j.at(set);
    REQUIRE(js.at("upper_bound").is_null());
    REQUIRE(js.at("count") == 0);
    const Json& fam = js.at("family");
    require_same_vec(fam.at("line_point"), f.line_point, "line_point");
    require_same_vec(fam.at("line_direction"), f.line_direction, "line_direction");
    require_same_vec(fam.at("circle_center"), f.circle_center, "circle_center");
    require_same(fam.at("circle_radius").get<double>(), f.circle_radius, "circle_radius");
    // Next to upper_bound, before the solutions.
    std::vector<std::string> keys;
    const OrderedJson ordered = pj::result_to_json(std::string("line"), s.result, &s.normalized);
    for (auto it = ordered.at(set).begin(); it != ordered.at(set).end(); ++it) keys.push_back(it.key());
    REQUIRE(keys == std::vector<std::string>{"count", "upper_bound", "family", "solutions"});
  }
  REQUIRE(j.at("distance").at("count") == 1);
  REQUIRE_FALSE(j.at("distance").contains("family"));
  const Json& X = j.at("distance").at("solutions")[0].at("distances");
  REQUIRE(X.size() == points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    assert_near(X[i].get<double>(), (R * points[i] + t).norm(), 1e-9 * (R * points[i] + t).norm(), "X_i");
  REQUIRE_FALSE(j.contains("mirror_pair"));
  require_least_squares(j, s.result, false);
}

TEST_CASE("json: a Result 3 problem from construct_mirror_pair carries mirror_pair", "[json]") {
  const pj::ParsedProblem p3 = parse_ok(equilateral());
  const pnpkit::Result r3 = require_ok(pnpkit::solve(p3.problem));
  // The true camera: at (0, 0, 2), looking down.
  const pnpkit::Mat3 R_true = pnpkit::Vec3(1, -1, -1).asDiagonal();
  int truth = -1;
  for (int k = 0; k < r3.rotation.count(); ++k)
    if ((r3.rotation.solutions[static_cast<std::size_t>(k)].R - R_true).cwiseAbs().maxCoeff() < 1e-9) truth = k;
  REQUIRE(truth >= 0);
  const pnpkit::Problem five = require_ok(pnpkit::construct_mirror_pair(p3.problem, truth, {0.25, 0.8}));
  REQUIRE(five.object_points.size() == 5);
  const Solved s = solve_to_json(five, "mirror");
  const Json& j = s.json;
  INFO(j.dump());
  require_configuration(j.at("configuration"), s.result.configuration);
  REQUIRE(s.result.mirror_pair.has_value());
  const pnpkit::MirrorPair& m = *s.result.mirror_pair;
  const Json& jm = j.at("mirror_pair");
  REQUIRE(jm.at("orthogonal").is_array());
  REQUIRE(jm.at("orthogonal").size() == 2);
  REQUIRE(jm.at("orthogonal")[0] == m.orthogonal[0]);
  REQUIRE(jm.at("orthogonal")[1] == m.orthogonal[1]);
  REQUIRE(jm.at("rotation") == m.rotation);
  require_same(jm.at("line_distance").get<double>(), m.line_distance, "line_distance");
  require_same(jm.at("image_spread").get<double>(), m.image_spread, "image_spread");
  REQUIRE(jm.at("only_solutions") == true);
  REQUIRE(j.at("orthogonal").at("count") == 2);
  REQUIRE(j.at("rotation").at("count") == 1);
  const Json& orth = j.at("orthogonal").at("solutions");
  REQUIRE(orth[jm.at("orthogonal")[0].get<std::size_t>()].at("det") == 1);
  REQUIRE(orth[jm.at("orthogonal")[1].get<std::size_t>()].at("det") == -1);
  REQUIRE(jm.at("line_distance").get<double>() < 1e-9);
  REQUIRE(jm.at("image_spread").get<double>() < 1e-9);
  std::vector<std::string> keys;
  const OrderedJson ordered = pj::result_to_json(std::string("mirror"), s.result, &s.normalized);
  for (auto it = ordered.begin(); it != ordered.end(); ++it) keys.push_back(it.key());
  REQUIRE(keys == std::vector<std::string>{"id", "configuration", "distance", "rotation", "orthogonal", "mirror_pair",
                                           "least_squares"});
}

TEST_CASE("json: the n >= 4 fields map a hand-made Result field by field", "[json]") {
  pnpkit::Result r;
  r.configuration.n = 5;
  r.configuration.ill_conditioned = true;
  r.configuration.condition_number = 1234.5;
  r.configuration.triple = {0, 2, 4};
  r.rotation.requested = r.orthogonal.requested = true;
  pnpkit::MirrorPair m;
  m.orthogonal = {1, 0};
  m.rotation = -1;  // e.g. rotation not requested: printed as null
  m.line_distance = 0.125;
  m.image_spread = 0.25;
  m.only_solutions = false;
  r.mirror_pair = m;
  r.has_least_squares = true;
  pnpkit::LeastSquaresSolution a, b;
  a.cost = 0.5;
  a.rms_px = 0.75;
  b.cost = 2;
  r.least_squares = {a, b};
  const OrderedJson j = pj::result_to_json(std::string("made"), r);
  INFO(j.dump());
  const OrderedJson& c = j.at("configuration");
  REQUIRE(c.at("ill_conditioned") == true);
  REQUIRE(c.at("condition_number") == 1234.5);
  REQUIRE(c.at("triple") == OrderedJson::array({0, 2, 4}));
  REQUIRE(j.at("mirror_pair").at("orthogonal") == OrderedJson::array({1, 0}));
  REQUIRE(j.at("mirror_pair").at("rotation").is_null());
  REQUIRE(j.at("mirror_pair").at("only_solutions") == false);
  REQUIRE(j.at("least_squares").at("solutions").size() == 2);
  REQUIRE(j.at("least_squares").at("solutions")[0].at("rms_px") == 0.75);
  REQUIRE_FALSE(j.at("least_squares").at("solutions")[1].contains("rms_px"));
  REQUIRE(j.at("least_squares").at("solutions")[1].at("cost") == 2.0);
  REQUIRE_FALSE(j.at("rotation").contains("family"));
  REQUIRE(j.at("rotation").at("upper_bound").is_null());

  // A family, and an empty least-squares set (collinear points).
  pnpkit::Family f;
  f.circle_radius = 1.5;
  r.family = f;
  r.mirror_pair.reset();
  r.least_squares.clear();
  const OrderedJson k = pj::result_to_json(std::nullopt, r);
  REQUIRE(k.at("rotation").at("family").at("circle_radius") == 1.5);
  REQUIRE(k.at("orthogonal").at("family").at("line_direction") == OrderedJson::array({1.0, 0.0, 0.0}));
  REQUIRE_FALSE(k.contains("mirror_pair"));
  REQUIRE(k.at("least_squares").at("solutions").empty());

  // n = 3: no triple, no least squares.
  pnpkit::Result p3;
  p3.configuration.n = 3;
  const OrderedJson l = pj::result_to_json(std::nullopt, p3);
  REQUIRE_FALSE(l.at("configuration").contains("triple"));
  REQUIRE(l.at("configuration").at("ill_conditioned") == false);
  REQUIRE_FALSE(l.contains("least_squares"));
}

TEST_CASE("json: a ransac object maps onto RansacOptions, with the defaults for the rest", "[json]") {
  const pnpkit::RansacOptions defaults;
  SECTION("no ransac object, no RANSAC") { REQUIRE_FALSE(parse_ok(equilateral()).ransac); }
  SECTION("normalized points: threshold; the defaults") {
    Json j = equilateral();
    j["ransac"] = {{"threshold", 0.004}};
    const pj::ParsedProblem p = parse_ok(j);
    REQUIRE(p.ransac);
    REQUIRE(p.ransac->threshold == 0.004);
    REQUIRE(p.ransac->confidence == defaults.confidence);
    REQUIRE(p.ransac->max_iterations == defaults.max_iterations);
    REQUIRE(p.ransac->seed == defaults.seed);
  }
  SECTION("every field, integers as C++ writes them (signed)") {
    Json j = equilateral();
    j["ransac"] = {{"threshold", 1}, {"confidence", 0.99}, {"max_iterations", 500}, {"seed", 7}};
    const pj::ParsedProblem p = parse_ok(j);
    REQUIRE(p.ransac->threshold == 1);
    REQUIRE(p.ransac->confidence == 0.99);
    REQUIRE(p.ransac->max_iterations == 500);
    REQUIRE(p.ransac->seed == 7);
  }
  SECTION("pixels: threshold_px; a seed up to 2^64 - 1") {
    Json j = equilateral();
    j["intrinsics"] = {{"fx", 800}, {"fy", 800}, {"cx", 320}, {"cy", 240}};
    j["ransac"] = Json::parse(R"({"threshold_px": 2.5, "seed": 18446744073709551615})");
    const pj::ParsedProblem p = parse_ok(j);
    REQUIRE(p.ransac->threshold == 2.5);
    REQUIRE(p.ransac->seed == 18446744073709551615ull);
  }
  SECTION("bearings: threshold, in radians") {
    const Json j = Json::parse(
        R"({"object_points": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "bearings": [[0, 0, 1], [0.2, 0, 1], [0, 0.2, 1]],)"
        R"( "ransac": {"threshold": 0.002}})");
    REQUIRE(parse_ok(j).ransac->threshold == 0.002);
  }
}

TEST_CASE("json: ransac's value errors come from the core, with the id", "[json]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  Json j = problem_json(outlier_scene(rng, 20, 0.2, 1.0).problem);
  j["id"] = "robust";
  const std::vector<std::pair<Json, std::string>> cases = {
      {{{"threshold_px", 0}}, "ransac threshold"},
      {{{"threshold_px", -1.5}}, "ransac threshold"},
      {{{"threshold_px", 2}, {"confidence", 1}}, "ransac confidence"},
      {{{"threshold_px", 2}, {"confidence", -0.1}}, "ransac confidence"},
      {{{"threshold_px", 2}, {"max_iterations", 0}}, "ransac max_iterations"},
  };
  for (const auto& [options, field] : cases) {
    j["ransac"] = options;
    INFO(j["ransac"].dump());
    bool ok = true;
    const OrderedJson out = pj::solve_json(j, &ok);
    REQUIRE_FALSE(ok);
    REQUIRE(out.at("id") == "robust");
    REQUIRE(out.at("error").at("code") == "invalid_input");
    REQUIRE_THAT(out.at("error").at("message").get<std::string>(), Catch::Contains(field));
  }
  SECTION("n = 3 has no redundancy") {
    Json p3p = equilateral();
    p3p["ransac"] = {{"threshold", 0.01}};
    const OrderedJson out = pj::solve_json(p3p);
    REQUIRE(out.at("error").at("code") == "invalid_count");
    REQUIRE_THAT(out.at("error").at("message").get<std::string>(), Catch::Contains("at least 4 points"));
  }
}

TEST_CASE("json: with ransac the result adds a ransac object last, equal to the C++ answer", "[json]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  for (const pnpkit::ImageKind kind :
       {pnpkit::ImageKind::pixels, pnpkit::ImageKind::normalized, pnpkit::ImageKind::bearings}) {
    const bool pixels = kind == pnpkit::ImageKind::pixels;
    const pnpkit::testing::OutlierScene s = outlier_scene(rng, 40, 0.25, 1.0, kind);
    Json j = problem_json(s.problem);
    j["id"] = "robust";
    const Json plain = Json::parse(pj::to_line(pj::solve_json(j)));
    pnpkit::RansacOptions o;
    o.threshold = pixels ? 3 : 3.0 / 800;
    o.max_iterations = 3000;
    o.seed = 11;
    j["ransac"] = {{pixels ? "threshold_px" : "threshold", o.threshold}, {"max_iterations", 3000}, {"seed", 11}};
    INFO(j["ransac"].dump());
    bool ok = false;
    const OrderedJson out = pj::solve_json(j, &ok);
    REQUIRE(ok);
    REQUIRE(keys_of(out) == std::vector<std::string>{"id", "configuration", "distance", "rotation", "orthogonal",
                                                           "least_squares", "ransac"});
    Json back = Json::parse(pj::to_line(out));
    const Json robust = back.at("ransac");
    back.erase("ransac");
    REQUIRE(back == plain);  // the ordinary solve of all the points, unchanged

    const pnpkit::RansacResult r = require_ok(pnpkit::ransac(s.problem, o));
    std::vector<std::string> keys = {"inliers", "iterations", "R", "t", "center", "rms_px", "residual"};
    if (!pixels) keys.erase(keys.begin() + 5);
    REQUIRE(keys_of(out.at("ransac")) == keys);
    REQUIRE(robust.at("inliers").get<std::vector<int>>() == r.inliers);
    REQUIRE(robust.at("iterations").get<int>() == r.iterations);
    require_matrix3(OrderedJson(robust.at("R")), "R");
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t b = 0; b < 3; ++b)
        require_same(robust.at("R")[a][b].get<double>(), r.pose.R(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)), "R");
    require_same_vec(robust.at("t"), r.pose.t, "t");
    require_same_vec(robust.at("center"), r.center, "center");
    if (pixels) require_same(robust.at("rms_px").get<double>(), *r.rms_px, "rms_px");
    require_same(robust.at("residual").get<double>(), r.residual, "residual");
  }
}

// The limits of one JSON text (issue 6): checked on the stream of values, before anything of that
// size is built, and named; malformed text stays a parse error whatever its size.
TEST_CASE("json: text beyond the limits is refused before it is built, and names where", "[json]") {
  std::string rows = R"({"id":"big","object_points":[)";
  for (std::size_t i = 0; i < pnpkit::json::kMaxValues / 4 + 10; ++i) rows += "[0,0,0],";
  const std::string too_many = rows + "[0,0,0]]}";
  const std::string malformed_and_big = rows + "[0,0,0]] oops}";
  const struct {
    std::string text;
    pnpkit::Status status;
    std::string mentions;
  } cases[] = {
      {too_many, pnpkit::Status::invalid_input, "more than 4194304 JSON values"},
      {too_many, pnpkit::Status::invalid_input, "object_points[1048575]"},
      {malformed_and_big, pnpkit::Status::parse_error, "parse error at line 1"},
      {std::string(65, '[') + std::string(65, ']'), pnpkit::Status::invalid_input, "more than 64 deep"},
      {R"({"a":)" + std::string(70, '[') + std::string(70, ']') + "}", pnpkit::Status::invalid_input, "at a[0][0]"},
      {std::string(70, '['), pnpkit::Status::parse_error, "parse error at line 1"},  // malformed, and deep
      {std::string(pnpkit::json::kMaxTextBytes + 1, ' '), pnpkit::Status::invalid_input, "67108865 bytes"},
      {"", pnpkit::Status::parse_error, "parse error at line 1"},
      {std::string("{\"id\":\"a\0b\"}", 12), pnpkit::Status::parse_error, "U+0000"},
      {"{\"id\":\"\xc0\xaf\"}", pnpkit::Status::parse_error, "ill-formed UTF-8"},
      {"[1, 2", pnpkit::Status::parse_error, "line 1, column"},
  };
  for (const auto& c : cases) {
    INFO("text of " << c.text.size() << " bytes: " << c.text.substr(0, 60));
    const pnpkit::Outcome<pnpkit::json::Json> o = pnpkit::json::parse_text(c.text);
    INFO(o.error.message);
    CHECK(o.error.status == c.status);
    CHECK_THAT(o.error.message, Catch::Contains(c.mentions));
  }
  // Right at the limit of depth a problem's arrays are still read (a problem needs 3 levels).
  CHECK(pnpkit::json::parse_text(std::string(64, '[') + std::string(64, ']')).ok());
}

// n beyond what solve takes, through the JSON pipeline: the core's invalid_count, named.
TEST_CASE("json: n above the solve limit is invalid_count naming object_points", "[json]") {
  nlohmann::json p;
  p["id"] = "big";
  p["object_points"] = nlohmann::json::array();
  p["image_points"] = nlohmann::json::array();
  for (int i = 0; i <= pnpkit::kMaxSolvePoints; ++i) {
    p["object_points"].push_back({i % 61, i / 61, 5});
    p["image_points"].push_back({0.2 * (i % 61), 0.2 * (i / 61)});
  }
  const nlohmann::json out = nlohmann::json::parse(pnpkit::json::to_line(pnpkit::json::solve_json(p)));
  CHECK(out.at("id") == "big");
  CHECK(out.at("error").at("code") == "invalid_count");
  CHECK_THAT(out.at("error").at("message").get<std::string>(), Catch::Contains("object_points has 4097 points"));
}
