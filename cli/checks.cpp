#include "cli/checks.h"

#include <cstdio>

#include "cli/number_text.h"

namespace llrr::cli {
namespace {

std::string bound_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

CLI::Validator finite_in(double min, double max) {
  const std::string range = "[" + bound_text(min) + ", " + bound_text(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        const ParsedNumber n = parse_number_text(text);
        if (n.status != NumberStatus::kFinite) return number_problem(text, n);
        if (n.value < min || n.value > max) return "'" + text + "' is not in " + range;
        return {};
      },
      "NUMBER in " + range);
}

CLI::Validator non_empty() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? std::string("must not be empty") : std::string(); },
      "NON-EMPTY");
}

int exit_for(const CLI::App& app, const CLI::ParseError& e, int bad_arguments_code) {
  const int rc = app.exit(e);
  return rc == 0 ? 0 : bad_arguments_code;
}

}  // namespace llrr::cli
