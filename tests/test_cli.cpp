// The `pnpkit` command-line tool, run as a user would run it (PNPKIT_CLI_PATH).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pnpkit/pnpkit.h"
#include "pnpkit/version.h"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string cli() { return quote(PNPKIT_CLI_PATH); }
std::string example(const std::string& name) { return quote(std::string(PNPKIT_EXAMPLES_DIR) + "/" + name); }

// A scratch directory for one test, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() /
           ("pnpkit_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    std::ofstream(p) << text;
    return p.string();
  }
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

struct Run {
  int status = -1;
  std::string out;
  std::string err;
  std::vector<std::string> lines() const {
    std::vector<std::string> v;
    std::istringstream in(out);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }
  std::vector<Json> results() const {
    std::vector<Json> v;
    for (const std::string& l : lines()) {
      INFO("line: " << l);
      v.push_back(Json::parse(l));
    }
    return v;
  }
  // The one result line of a run.
  Json only_result() const {
    const std::vector<Json> v = results();
    REQUIRE(v.size() == 1);
    INFO(v[0].dump());
    return v[0];
  }
};

// Runs a shell command line, capturing stdout, stderr and the exit status.
Run run(const std::string& command) {
  TempDir dir;
  const std::string out = (dir.path / "stdout").string();
  const std::string err = (dir.path / "stderr").string();
  const int raw = std::system(("(" + command + ") >" + quote(out) + " 2>" + quote(err)).c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

#define REQUIRE_STATUS(r, s)                                             \
  do {                                                                   \
    INFO("stdout:\n" << (r).out << "stderr:\n" << (r).err);              \
    REQUIRE((r).status == (s));                                          \
  } while (false)

}  // namespace

TEST_CASE("cli: examples/equilateral.jsonl solves every line, 4/4/8 for images", "[cli]") {
  const Run r = run(cli() + " solve " + example("equilateral.jsonl"));
  REQUIRE_STATUS(r, 0);
  const std::vector<Json> results = r.results();
  REQUIRE(results.size() == 4);
  const std::vector<std::string> ids = {"equilateral-normalized", "equilateral-pixels", "equilateral-bearings",
                                        "equilateral-distances"};
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Json& j = results[i];
    INFO(j.dump());
    REQUIRE(j.at("id") == ids[i]);
    REQUIRE_FALSE(j.contains("error"));
    REQUIRE(j.at("configuration").at("n") == 3);
    REQUIRE(j.at("distance").at("count") == 4);
    if (i < 3) {
      REQUIRE(j.at("rotation").at("count") == 4);
      REQUIRE(j.at("orthogonal").at("count") == 8);
    } else {
      REQUIRE_FALSE(j.contains("rotation"));
      REQUIRE_FALSE(j.contains("orthogonal"));
    }
  }
  // Each result is one compact line.
  for (const std::string& l : r.lines()) REQUIRE(l.find("\": ") == std::string::npos);
}

TEST_CASE("cli: standard input, with or without \"-\", gives the same output", "[cli]") {
  const Run a = run(cli() + " solve " + example("equilateral.jsonl"));
  const Run b = run(cli() + " solve < " + example("equilateral.jsonl"));
  const Run c = run("cat " + example("equilateral.jsonl") + " | " + cli() + " solve -");
  REQUIRE_STATUS(b, 0);
  REQUIRE_STATUS(c, 0);
  REQUIRE(a.out == b.out);
  REQUIRE(a.out == c.out);
}

TEST_CASE("cli: bad lines give error objects and the lines after them are still solved", "[cli]") {
  const Run r = run(cli() + " solve " + example("bad.jsonl"));
  REQUIRE_STATUS(r, 1);
  const std::vector<Json> results = r.results();
  // id, or null for a line whose id cannot be read, and the error code ("" for a solved line).
  const std::vector<std::pair<Json, std::string>> expected = {
      {"good-normalized", ""},
      {"typo", "invalid_input"},
      {nullptr, "parse_error"},
      {"short", "invalid_input"},
      {"both-sides", "invalid_input"},
      {"zero-tolerance", "invalid_tolerance"},
      {"coincident-points", "coincident_points"},
      {"coincident-rays", "coincident_rays"},
      {"huge", "not_finite"},
      {"zero-focal", "invalid_intrinsics"},
      {"bad-definition", "invalid_input"},
      {"good-bearings", ""},
      {"missing-fy", "invalid_input"},
      {"good-distances", ""},
  };
  REQUIRE(results.size() == expected.size());  // the blank line is skipped
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Json& j = results[i];
    INFO("result " << i << ": " << j.dump());
    REQUIRE(j.at("id") == expected[i].first);
    if (expected[i].second.empty()) {
      REQUIRE_FALSE(j.contains("error"));
      REQUIRE(j.at("distance").at("count") == 4);
    } else {
      REQUIRE(j.size() == 2);
      REQUIRE(j.at("error").at("code") == expected[i].second);
      REQUIRE(j.at("error").at("message").is_string());
      REQUIRE_FALSE(j.at("error").at("message").get<std::string>().empty());
    }
  }
  REQUIRE_THAT(results[1].at("error").at("message").get<std::string>(), Catch::Contains("\"tolerence\""));
  // The parse error gives the line of the file it is on.
  REQUIRE_THAT(results[2].at("error").at("message").get<std::string>(), Catch::StartsWith("parse error at line 3,"));
  REQUIRE_THAT(results[3].at("error").at("message").get<std::string>(),
               Catch::Contains("image_points has 2 rows but object_points has 3"));
  REQUIRE_THAT(results[8].at("error").at("message").get<std::string>(), Catch::Contains("object_points[0][0]"));
  REQUIRE_THAT(results[10].at("error").at("message").get<std::string>(), Catch::Contains("\"projective\""));
  REQUIRE_THAT(results[12].at("error").at("message").get<std::string>(), Catch::Contains("intrinsics.fy is missing"));
}

TEST_CASE("cli: a malformed line is parse_error, and exit status 1", "[cli]") {
  TempDir dir;
  const std::string file = dir.write("in.jsonl", "{\"id\": \"x\", \"object_points\": [[1, 2, 3]] oops\n");
  const Run r = run(cli() + " solve " + quote(file));
  REQUIRE_STATUS(r, 1);
  const std::vector<Json> results = r.results();
  REQUIRE(results.size() == 1);
  REQUIRE(results[0].at("id").is_null());
  REQUIRE(results[0].at("error").at("code") == "parse_error");
  REQUIRE_THAT(results[0].at("error").at("message").get<std::string>(), Catch::Contains("line 1, column"));
}

TEST_CASE("cli: a pretty-printed document is accepted", "[cli]") {
  std::ifstream in(std::string(PNPKIT_EXAMPLES_DIR) + "/equilateral.jsonl");
  std::vector<Json> problems;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) problems.push_back(Json::parse(l));
  }
  REQUIRE(problems.size() >= 3);
  TempDir dir;

  SECTION("one object") {
    const std::string file = dir.write("one.json", "\n" + problems[1].dump(2) + "\n\n");
    const Run r = run(cli() + " solve " + quote(file));
    REQUIRE_STATUS(r, 0);
    const std::vector<Json> results = r.results();
    REQUIRE(results.size() == 1);
    REQUIRE(results[0].at("id") == problems[1].at("id"));
    REQUIRE(results[0].at("rotation").at("count") == 4);
  }
  SECTION("an array of objects, from standard input") {
    const std::string file = dir.write("list.json", Json(problems).dump(4));
    const Run r = run(cli() + " solve < " + quote(file));
    REQUIRE_STATUS(r, 0);
    const std::vector<Json> results = r.results();
    REQUIRE(results.size() == problems.size());
    for (std::size_t i = 0; i < problems.size(); ++i) REQUIRE(results[i].at("id") == problems[i].at("id"));
  }
  SECTION("a pretty-printed document with a bad field still echoes its id") {
    Json bad = problems[0];
    bad["tolerence"] = 1;
    const std::string file = dir.write("bad.json", bad.dump(2));
    const Run r = run(cli() + " solve " + quote(file));
    REQUIRE_STATUS(r, 1);
    const std::vector<Json> results = r.results();
    REQUIRE(results.size() == 1);
    REQUIRE(results[0].at("id") == problems[0].at("id"));
    REQUIRE(results[0].at("error").at("code") == "invalid_input");
  }
  SECTION("JSON Lines with blank lines") {
    const std::string file =
        dir.write("blank.jsonl", "\n  \n" + problems[0].dump() + "\n\n\t\n" + problems[2].dump() + "\r\n\n");
    const Run r = run(cli() + " solve " + quote(file));
    REQUIRE_STATUS(r, 0);
    const std::vector<Json> results = r.results();
    REQUIRE(results.size() == 2);
    REQUIRE(results[0].at("id") == problems[0].at("id"));
    REQUIRE(results[1].at("id") == problems[2].at("id"));
  }
  SECTION("empty input") {
    const std::string file = dir.write("empty.jsonl", "");
    const Run r = run(cli() + " solve " + quote(file));
    REQUIRE_STATUS(r, 0);
    REQUIRE(r.out.empty());
  }
}

TEST_CASE("cli: usage errors exit 2", "[cli]") {
  for (const std::string args : {"", "frobnicate", "--frobnicate", "solve --frobnicate",
                                  "solve /nonexistent/pnpkit/problems.jsonl", "solve a.jsonl b.jsonl",
                                  "construct", "construct --triangle 1 0 0 0 1 0", "construct --height 2",
                                  "construct --triangle 1 0 0 0 1 0 0 0 x --height 2",
                                  "construct --triangle 1 0 0 0 1 0 0 0 1 --height", "construct --bogus"}) {
    INFO("pnpkit " << args);
    const Run r = run(cli() + " " + args + " < /dev/null");
    REQUIRE_STATUS(r, 2);
    REQUIRE(r.out.empty());
    REQUIRE_FALSE(r.err.empty());
  }
}

TEST_CASE("cli: construct piped into solve gives four rotation solutions", "[cli]") {
  const std::string triangle = " --triangle 1 0 0 -0.5 0.8660254037844386 0 -0.5 -0.8660254037844386 0";
  const Run c = run(cli() + " construct" + triangle + " --height 2");
  REQUIRE_STATUS(c, 0);
  const Json p = c.only_result();
  INFO(p.dump());
  REQUIRE(p.at("id") == "theorem3");
  REQUIRE(p.at("object_points").size() == 3);
  REQUIRE(p.at("bearings").size() == 3);
  REQUIRE(p.at("construction").at("case") == 1);
  REQUIRE(p.at("construction").at("foot").size() == 3);
  REQUIRE(p.at("construction").at("center").size() == 3);
  REQUIRE(p.at("construction").at("distances").size() == 4);
  REQUIRE(p.at("construction").at("geometric_count").is_number_integer());

  const Run s = run(cli() + " construct" + triangle + " --height 2 --id mine | " + cli() + " solve");
  REQUIRE_STATUS(s, 0);
  const std::vector<Json> results = s.results();
  REQUIRE(results.size() == 1);
  INFO(results[0].dump());
  REQUIRE(results[0].at("id") == "mine");
  REQUIRE(results[0].at("rotation").at("count") == 4);
  REQUIRE(results[0].at("distance").at("count") == 4);

  SECTION("a right triangle, negative numbers and a negative height") {
    const Run r = run(cli() + " construct --triangle -1 0 0 0 -2 0 3 0 0 --height -4 | " + cli() + " solve -");
    REQUIRE_STATUS(r, 0);
    const std::vector<Json> rr = r.results();
    REQUIRE(rr.size() == 1);
    INFO(rr[0].dump());
    REQUIRE(rr[0].at("rotation").at("count") == 4);
  }
}

TEST_CASE("cli: construct with a height too small exits 1 with an error object", "[cli]") {
  const Run r = run(cli() +
                    " construct --triangle 1 0 0 -0.5 0.8660254037844386 0 -0.5 -0.8660254037844386 0 --height 1"
                    " --id low");
  REQUIRE_STATUS(r, 1);
  const std::vector<Json> results = r.results();
  REQUIRE(results.size() == 1);
  INFO(results[0].dump());
  REQUIRE(results[0].at("id") == "low");
  REQUIRE(results[0].at("error").at("code") == "invalid_input");
  REQUIRE_FALSE(results[0].at("error").at("message").get<std::string>().empty());

  const Run collinear = run(cli() + " construct --triangle 0 0 0 1 0 0 2 0 0 --height 3");
  REQUIRE_STATUS(collinear, 1);
  REQUIRE(collinear.results().at(0).at("error").at("code") == "invalid_input");
}

TEST_CASE("cli: --version and --help", "[cli]") {
  const Run v = run(cli() + " --version");
  REQUIRE_STATUS(v, 0);
  REQUIRE(v.out == std::string("pnpkit ") + PNP_VERSION_STRING + "\n");
  REQUIRE(v.out == std::string("pnpkit ") + pnp_version() + "\n");  // the library the CLI links agrees
  REQUIRE(v.err.empty());

  for (const std::string args : {"--help", "solve --help", "construct --help", "-h", "solve -h", "construct -h"}) {
    INFO("pnpkit " << args);
    const Run h = run(cli() + " " + args);
    REQUIRE_STATUS(h, 0);
    REQUIRE_THAT(h.out, Catch::Contains("Usage"));
    REQUIRE(h.err.empty());
  }
  REQUIRE_THAT(run(cli() + " --help").out, Catch::Contains("construct"));
  REQUIRE_THAT(run(cli() + " construct --help").out, Catch::Contains("--height"));
  REQUIRE_THAT(run(cli() + " solve --help").out, Catch::Contains("bearings"));
  REQUIRE_THAT(run(cli() + " solve --help").out, Catch::Contains("\"ransac\": {\"inliers\""));
}

namespace {

// The schema file of schema/, beside examples/.
Json schema(const std::string& name) {
  return Json::parse(read_file(fs::path(PNPKIT_EXAMPLES_DIR) / ".." / "schema" / (name + ".schema.json")));
}

// Whether text has word as a whole word (not inside a longer identifier).
bool mentions_word(const std::string& text, const std::string& word) {
  const auto part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; };
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const std::size_t end = at + word.size();
    if ((at == 0 || !part(text[at - 1])) && (end == text.size() || !part(text[end]))) return true;
  }
  return false;
}

// Every key that some "properties" of the schema names, at any depth.
void property_names(const Json& node, std::set<std::string>& out) {
  if (node.is_object()) {
    if (node.contains("properties") && node.at("properties").is_object()) {
      for (auto it = node.at("properties").begin(); it != node.at("properties").end(); ++it) out.insert(it.key());
    }
    for (const auto& item : node.items()) property_names(item.value(), out);
  } else if (node.is_array()) {
    for (const Json& item : node) property_names(item, out);
  }
}

}  // namespace

TEST_CASE("cli: solve --help names every error code, every schema field and the schema files", "[cli]") {
  const std::string help = run(cli() + " solve --help").out;
  // From the C ABI, so that a new code fails here until it is documented. PNP_OK is no error.
  for (int code = 1; code < PNP_STATUS_COUNT; ++code) {
    const std::string name = pnp_status_name(static_cast<pnp_status_t>(code));
    INFO("code " << code << ": " << name);
    REQUIRE(name != "unknown");
    REQUIRE(mentions_word(help, name));
  }

  std::set<std::string> result_fields;
  property_names(schema("result"), result_fields);
  // The problem's fields, but not construction's own: those are construct --help's.
  Json problem = schema("problem");
  const Json construction = problem.at("$defs").at("construction");
  problem.at("$defs").erase("construction");
  problem.at("$defs").erase("construct_output");
  std::set<std::string> problem_fields;
  property_names(problem, problem_fields);
  for (const std::string top : {"id", "configuration", "distance", "rotation", "orthogonal", "mirror_pair",
                                "least_squares", "ransac", "error"}) {
    REQUIRE(result_fields.count(top) == 1);  // the schema walk found the top-level keys
  }
  REQUIRE(problem_fields.count("max_iterations") == 1);
  REQUIRE(problem_fields.count("skew") == 1);
  for (const std::set<std::string>* fields : {&result_fields, &problem_fields}) {
    for (const std::string& field : *fields) {
      INFO("field " << field);
      REQUIRE_THAT(help, Catch::Contains("\"" + field + "\""));
    }
  }
  std::set<std::string> construction_fields;
  property_names(construction, construction_fields);
  REQUIRE(construction_fields.size() >= 6);
  const std::string construct_help = run(cli() + " construct --help").out;
  for (const std::string& field : construction_fields) {
    INFO("construction field " << field);
    REQUIRE_THAT(construct_help, Catch::Contains("\"" + field + "\""));
  }

  REQUIRE_THAT(help, Catch::Contains("schema/problem.schema.json"));
  REQUIRE_THAT(help, Catch::Contains("schema/result.schema.json"));
  REQUIRE_THAT(run(cli() + " --help").out, Catch::Contains("schema/"));
}

TEST_CASE("cli: examples/ransac.jsonl gives the ordinary sets and a ransac object", "[cli]") {
  // 100 points, 30 of them outliers, 1 px noise (see tests/test_ransac.cpp for how it was made).
  const Run r = run(cli() + " solve " + example("ransac.jsonl"));
  REQUIRE_STATUS(r, 0);
  const Json j = r.only_result();
  INFO(j.dump());
  REQUIRE(j.at("id") == "ransac-100");
  REQUIRE(j.at("configuration").at("n") == 100);
  REQUIRE_FALSE(j.at("least_squares").at("solutions").empty());
  const Json& ransac = j.at("ransac");
  const std::size_t inliers = ransac.at("inliers").size();
  REQUIRE(inliers >= 66);
  REQUIRE(inliers <= 70);
  REQUIRE(ransac.at("iterations").get<int>() >= 1);
  REQUIRE(ransac.at("iterations").get<int>() < 1000);
  REQUIRE(ransac.at("R").size() == 3);
  REQUIRE(ransac.at("t").size() == 3);
  REQUIRE(ransac.at("center").size() == 3);
  REQUIRE(ransac.at("rms_px").get<double>() > 0.9);
  REQUIRE(ransac.at("rms_px").get<double>() < 1.6);
  REQUIRE(ransac.at("residual").get<double>() < 0.01);
}

// Every kind of bad line in one file, the first one malformed (so the reader first tries the
// whole input as one document): each bad line gets its error line, in order, naming the place,
// and every good line between them is still solved.
TEST_CASE("cli: every kind of bad line gets its error, and every other line is solved", "[cli]") {
  const std::string good =
      R"({"id":"good","object_points":[[1,0,0],[-0.5,0.8660254037844386,0],[-0.5,-0.8660254037844386,0]],)"
      R"("image_points":[[0.5,0],[-0.25,-0.4330127018922193],[-0.25,0.4330127018922193]]})";
  std::string many_rows = R"({"id":"many","object_points":[)";
  for (int i = 0; i < 1100000; ++i) many_rows += "[0,0,0],";
  many_rows += "[0,0,0]]}";
  std::string n4097 = R"({"id":"n4097","object_points":[)", images = "[";
  for (int i = 0; i < 4097; ++i) {
    n4097 += (i ? "," : "") + std::string("[") + std::to_string(i % 61) + "," + std::to_string(i / 61) + ",5]";
    images += (i ? "," : "") + std::string("[") + std::to_string(0.2 * (i % 61)) + "," + std::to_string(0.2 * (i / 61)) + "]";
  }
  n4097 += "],\"image_points\":" + images + "]}";
  const struct {
    std::string line;
    std::string code;     // "" for a solved line, "skip" for a line with no output
    std::string mentions;  // in the message
  } lines[] = {
      {R"({"id":"malformed", "object_points": [[1, 2, 3]] oops)", "parse_error", "line 1, column"},
      {good, "", ""},
      {"", "skip", ""},
      {" \t\r", "skip", ""},
      {std::string("{\"id\":\"nul\0byte\"}", 17), "parse_error", "line 5,"},
      {good, "", ""},
      {"{\"id\":\"\xff\xfe\"}", "parse_error", "ill-formed UTF-8"},
      {"\xc3\x28", "parse_error", "line 8,"},
      {good, "", ""},
      {many_rows, "invalid_input", "object_points[1048575]"},
      {std::string(100, '[') + std::string(100, ']'), "invalid_input", "64 deep"},
      {good, "", ""},
      {n4097, "invalid_count", "object_points has 4097 points"},
      {R"({"id":"nan","object_points":[[1,0,0],[0,1,0],[0,0,1]],"image_points":[[0,0],[1e400,0],[0,1]]})",
       "not_finite", "image_points[1][0]"},
      {R"([1,2)", "parse_error", "line 15,"},
      {good, "", ""},
  };
  std::string text;
  for (const auto& l : lines) text += l.line + "\n";
  TempDir dir;
  const std::string file = dir.write("mixed.jsonl", text);
  const Run r = run(cli() + " solve " + quote(file));
  REQUIRE_STATUS(r, 1);
  const std::vector<Json> results = r.results();
  std::size_t k = 0;
  for (std::size_t i = 0; i < sizeof lines / sizeof lines[0]; ++i) {
    if (lines[i].code == "skip") continue;
    INFO("input line " << i + 1 << ", result " << k);
    REQUIRE(k < results.size());
    const Json& j = results[k++];
    INFO(j.dump().substr(0, 400));
    if (lines[i].code.empty()) {
      REQUIRE_FALSE(j.contains("error"));
      REQUIRE(j.at("id") == "good");
      REQUIRE(j.at("rotation").at("count") == 4);
    } else {
      REQUIRE(j.at("error").at("code") == lines[i].code);
      REQUIRE_THAT(j.at("error").at("message").get<std::string>(), Catch::Contains(lines[i].mentions));
    }
  }
  REQUIRE(k == results.size());
}

// A line beyond the 64 MiB limit is refused as it is read (never held whole), and the lines after
// it are solved.
TEST_CASE("cli: a line longer than 64 MiB is an error line, fast, and the next line is solved", "[cli]") {
  const std::string good =
      R"({"id":"good","object_points":[[1,0,0],[-0.5,0.8660254037844386,0],[-0.5,-0.8660254037844386,0]],)"
      R"("image_points":[[0.5,0],[-0.25,-0.4330127018922193],[-0.25,0.4330127018922193]]})";
  TempDir dir;
  const fs::path file = dir.path / "huge.jsonl";
  {
    std::ofstream out(file, std::ios::binary);
    out << good << "\n" << R"({"id":"huge","object_points":[)";
    const std::string chunk = [] {
      std::string c;
      for (int i = 0; i < 4096; ++i) c += "[0,0,0],";
      return c;
    }();
    for (std::size_t written = 0; written < (std::size_t{65} << 20); written += chunk.size()) out << chunk;
    out << "[0,0,0]]}\n" << good << "\n";
  }
  const Run r = run(cli() + " solve " + quote(file.string()));
  REQUIRE_STATUS(r, 1);
  const std::vector<Json> results = r.results();
  REQUIRE(results.size() == 3);
  REQUIRE(results[0].at("id") == "good");
  REQUIRE(results[1].at("error").at("code") == "invalid_input");
  REQUIRE_THAT(results[1].at("error").at("message").get<std::string>(), Catch::Contains("line 2 is longer than"));
  REQUIRE(results[2].at("id") == "good");
  REQUIRE_FALSE(results[2].contains("error"));
}
