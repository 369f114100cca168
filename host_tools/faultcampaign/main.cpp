// llrr-faultcampaign: randomized llrr-firmware fault sessions on the plant, each checked
// against the safety invariants (host_tools/faultcampaign/README.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <thread>

#include "host_tools/faultcampaign/campaign.h"
#include "sim/cli/checks.h"

namespace {

constexpr int kExitClean = 0;
constexpr int kExitViolations = 1;
constexpr int kExitCannotRun = 2;

int run(int argc, char** argv) {
  using llrr::tools::faultcampaign::CampaignOptions;
  CLI::App app{"Randomized fault sessions of llrr-firmware on the plant, each checked against the safety invariants"};
  app.footer(llrr::cli::exit_codes_footer({{kExitClean, "every session kept every invariant"},
                                           {kExitViolations, "at least one session violated an invariant (each is printed with its command)"},
                                           {kExitCannotRun, "bad arguments, a board it cannot read, llrr-firmware missing"}}));
  CampaignOptions o;
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--board", o.board, "board file (plant backend), e.g. boards/sim/board.yaml")->required()->check(llrr::cli::non_empty());
  app.add_option("--sessions", o.sessions, "number of sessions")->required()->check(CLI::Range(std::size_t{1}, std::size_t{10000000}));
  app.add_option("--seed", o.seed, "campaign seed (session i runs with a seed derived from it)")->required();
  app.add_option("--jobs", o.jobs, "sessions run at once (default: the CPU count)")->check(CLI::Range(1, 256));
  app.add_option("--out", o.out_dir, "output directory: sessions.csv, summary.json, campaign.png")->required()->check(llrr::cli::non_empty());
  app.add_option("--firmware", o.firmware, "llrr-firmware to run (default: the one next to this program)")->check(llrr::cli::non_empty());
  app.add_option("--worlds", o.worlds, "world files to draw from (default: the board's own world)")->delimiter(',');
  app.add_option("--exercises", o.exercises, "exercises to draw from (default: cpm-knee, cpm-ankle and the board's exercises/)")->delimiter(',');
  app.add_option("--controllers", o.controllers, "controllers to draw from (default: all three)")
      ->delimiter(',')
      ->check(CLI::IsMember({"pid", "computed-torque", "impedance"}));
  app.add_option("--observe-after-fault", o.observe_after_fault_s, "seconds each session keeps observing after a fault (passed to llrr-firmware)")
      ->check(llrr::cli::finite_in(0.0, 30.0));
  app.add_option("--timeout", o.timeout_s, "wall seconds after which a session is killed and counted as a hang")->check(llrr::cli::finite_in(1.0, 86400.0));
  app.add_flag("--keep-all", o.keep_all, "keep every session's folder (default: only violating sessions')");
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "skip campaign.png");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, kExitCannotRun);
  }
  o.plots = !no_plots;
  const auto totals = llrr::tools::faultcampaign::run_campaign(o);
  std::printf("%zu sessions in %.1f s, %zu violating\n", totals.sessions, totals.wall_s, totals.violating);
  return totals.violating == 0 ? kExitClean : kExitViolations;
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-faultcampaign", run, argc, argv, kExitCannotRun); }
