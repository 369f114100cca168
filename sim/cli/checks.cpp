#include "sim/cli/checks.h"

#include <cstdio>
#include <exception>

#include "sim/cli/number_text.h"

namespace llrr::cli {

CLI::Validator finite_in(double min, double max) {
  const std::string range = "[" + number_g(min) + ", " + number_g(max) + "]";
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

int run_main(const char* tool, int (*body)(int, char**), int argc, char** argv, int error_code) {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: error: unknown exception\n", tool);
  }
  return error_code;
}

std::string exit_codes_footer(std::initializer_list<ExitCode> codes) {
  std::string out = "\nExit codes:\n";
  for (const ExitCode& c : codes) {
    out += "  ";
    out += std::to_string(c.code);
    out += "  ";
    out += c.meaning;
    out += '\n';
  }
  return out;
}

}  // namespace llrr::cli
