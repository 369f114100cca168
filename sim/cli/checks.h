#pragma once
// CLI11 checks on the number syntax of number_text.h, shared by every command line of the
// project. CLI11's own CLI::Range lets "nan" through (every comparison with NaN is false)
// and calls "abc" "not in range"; these say which of the three it is. Each check runs on
// the option's text before CLI11 converts it, so the value CLI11 stores is one they passed.
#include <CLI/CLI.hpp>
#include <initializer_list>
#include <string>

namespace llrr::cli {

// A finite number in [min, max]: "'abc' is not a number", "'nan' is not a finite number",
// "'200' is not in [0, 100]".
CLI::Validator finite_in(double min, double max);

// A non-empty value ("--out ''" would otherwise mean "no output at all").
CLI::Validator non_empty();

// After a CLI::ParseError: prints it (or the help) as CLI11 does and returns 0 for --help,
// else the tool's own "bad arguments" code, so CLI11's internal codes (105, 106, 109...)
// never reach the shell.
int exit_for(const CLI::App& app, const CLI::ParseError& e, int bad_arguments_code);

// Runs a tool's `body` so that no exception escapes as an abort: one that does is printed
// as "TOOL: error: WHAT" and becomes `error_code`, one of the tool's documented codes.
int run_main(const char* tool, int (*body)(int, char**), int argc, char** argv, int error_code);

// The exit-code table of a tool's --help footer ("Exit codes:" then "  CODE  MEANING" lines),
// kept next to the constants the tool returns.
struct ExitCode {
  int code;
  const char* meaning;
};
std::string exit_codes_footer(std::initializer_list<ExitCode> codes);

}  // namespace llrr::cli
