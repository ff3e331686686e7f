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
  REQUIRE(s.depths.size() == 3);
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
  REQUIRE(config_keys == std::vector<std::string>{"n", "points", "rays", "notes"});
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
  SECTION("four points are not a P3P problem") {
    Json j = equilateral();
    j["object_points"].push_back({0, 0, 1});
    j["image_points"].push_back({0, 0});
    const OrderedJson out = pj::solve_json(j);
    INFO(out.dump());
    REQUIRE(out.contains("error"));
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
