// llrr-report SESSION_DIR: plots and a one-page HTML report of a session (host_tools/report/README.md).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "host_tools/report/session_report_page.h"
#include "sim/cli/checks.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitCannotRun = 2;

int run(int argc, char** argv) {
  CLI::App app{"Plots (PNG) and a one-page HTML report of an LLRR session, from its summary.json and telemetry.csv"};
  app.footer(llrr::cli::exit_codes_footer({{kExitOk, "report written (a plot gnuplot could not render is a warning)"},
                                           {kExitCannotRun, "bad arguments, or the session folder cannot be read or written"}}));
  std::string dir;
  bool no_plots = false;
  llrr::tools::report::ReportOptions o;
  app.add_option("SESSION_DIR", dir, "a session's output folder (llrr-firmware / llrr-controller --out)")->required()->check(CLI::ExistingDirectory);
  app.add_flag("--no-plots", no_plots, "the HTML page only");
  app.add_option("--gnuplot", o.gnuplot, "gnuplot executable")->check(llrr::cli::non_empty());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, kExitCannotRun);
  }
  o.plots = !no_plots;
  const auto r = llrr::tools::report::write_report(dir, o);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "llrr-report: warning: %s\n", w.c_str());
  for (const std::string& f : r.files) std::printf("wrote %s\n", f.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-report", run, argc, argv, kExitCannotRun); }
