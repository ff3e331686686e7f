// fuzz_json: the CLI's JSON reader (cli/json_io.hpp, the pnpkit_json library) on any bytes, as
// one line of a JSON Lines file.
//
// Checks: nothing throws (an escaped exception aborts, which libFuzzer reports); solve_text's
// output is one line that parses back as a JSON object with either a result or an "error" with a
// known code; and a line that problem_from_json accepts round-trips: dumped and read again it is
// accepted again, solves with the same outcome, and its result line parses.
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_check.hpp"
#include "json_io.hpp"

namespace {

const std::string* g_text = nullptr;
void print_context() {
  if (g_text != nullptr) std::fprintf(stderr, "  line (%zu bytes): %.400s\n", g_text->size(), g_text->c_str());
}

// The object solve_text / solve_json returned, printed and parsed back.
void check_output(const char* what, const pnpkit::json::OrderedJson& out, bool ok) {
  const std::string line = pnpkit::json::to_line(out);
  FUZZ_CHECK(line.find('\n') == std::string::npos, "%s: output line contains a newline", what);
  const pnpkit::Outcome<pnpkit::json::Json> back = pnpkit::json::parse_text(line);
  FUZZ_CHECK(back.ok(), "%s: its own output does not parse: %s", what, back.error.message.c_str());
  FUZZ_CHECK(back.value.is_object(), "%s: output is not an object", what);
  const bool has_error = back.value.contains("error");
  FUZZ_CHECK(has_error == !ok, "%s: ok = %d but \"error\" %s", what, ok, has_error ? "present" : "absent");
  if (has_error) {
    const auto& e = back.value["error"];
    FUZZ_CHECK(e.is_object() && e.contains("code") && e["code"].is_string() && e.contains("message") &&
                   e["message"].is_string(),
               "%s: malformed error object %s", what, line.c_str());
    const std::string code = e["code"].get<std::string>();
    bool known = false;
    for (int s = 1; s < PNP_STATUS_COUNT; ++s) known = known || code == pnp_status_name(static_cast<pnp_status_t>(s));
    FUZZ_CHECK(known, "%s: unknown error code \"%s\"", what, code.c_str());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One line: the CLI splits its input at newlines, so a line never contains one.
  std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = text.find('\n');
  if (newline != std::string::npos) text.resize(newline);
  g_text = &text;
  fuzz::g_context = print_context;

  bool ok = false;
  const pnpkit::json::OrderedJson out = pnpkit::json::solve_text(text, &ok, 7);
  check_output("solve_text", out, ok);

  std::optional<std::string> id;
  const pnpkit::Outcome<pnpkit::json::Json> parsed = pnpkit::json::parse_text(text, 1, &id);
  if (!parsed.ok()) {
    FUZZ_CHECK(!ok, "solve_text accepted a line that parse_text rejects");
    g_text = nullptr;
    return 0;
  }
  const pnpkit::Outcome<pnpkit::json::ParsedProblem> problem = pnpkit::json::problem_from_json(parsed.value);
  if (!problem.ok()) {
    FUZZ_CHECK(!ok, "solve_text accepted a line that problem_from_json rejects");
    g_text = nullptr;
    return 0;
  }
  // Accepted: it must round-trip, and solve with the same outcome.
  const std::string again = parsed.value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const pnpkit::Outcome<pnpkit::json::Json> reparsed = pnpkit::json::parse_text(again);
  FUZZ_CHECK(reparsed.ok(), "an accepted problem, dumped, does not parse: %s", reparsed.error.message.c_str());
  const pnpkit::Outcome<pnpkit::json::ParsedProblem> reread = pnpkit::json::problem_from_json(reparsed.value);
  FUZZ_CHECK(reread.ok(), "an accepted problem, dumped and read again, is rejected: %s", reread.error.message.c_str());
  bool ok2 = false;
  const pnpkit::json::OrderedJson out2 = pnpkit::json::solve_json(reparsed.value, &ok2);
  check_output("solve_json (round trip)", out2, ok2);
  FUZZ_CHECK(ok2 == ok, "solve_text ok = %d but the round-tripped problem gives ok = %d", ok, ok2);
  g_text = nullptr;
  return 0;
}
