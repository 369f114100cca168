// llrr-canload: worst-case bus load of the drive protocol for a board (see PROTOCOL.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/cli/checks.h"
#include "hal/can_protocol/bus_load.h"
#include "hal/can_protocol/can_config.h"

namespace {

constexpr int kExitWithinBudget = 0;
constexpr int kExitOverBudget = 1;
constexpr int kExitCannotRun = 2;

int run(int argc, char** argv) {
  CLI::App app{"Worst-case CAN bus load (bit stuffing included) of the LLRR drive protocol"};
  app.footer(llrr::cli::exit_codes_footer(
      {{kExitWithinBudget, "computed (over the budget only with a warning on stderr, unless --check)"},
       {kExitOverBudget, "--check and the worst case is over the budget"},
       {kExitCannotRun, "bad arguments, or the board cannot be read"}}));
  std::string board;
  double rate_hz = 1000.0;
  double bitrate = 0.0;
  bool json = false;
  bool check = false;
  app.add_option("--board", board, "The board's can.yaml, or its board.yaml")->required()->check(llrr::cli::non_empty());
  app.add_option("--rate-hz", rate_hz, "Control loop rate")->check(llrr::cli::finite_in(1.0, 100000.0));
  CLI::Option* bitrate_opt = app.add_option("--bitrate", bitrate, "Bus bit rate in bit/s (default: the board's bitrate_bps)")
                                 ->check(llrr::cli::finite_in(1000.0, 1e7));
  app.add_flag("--json", json, "One JSON object with bits_per_cycle and load_percent");
  app.add_flag("--check", check, "Exit 1 when the worst case is over the budget");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, kExitCannotRun);
  }

  llrr::hal::CanConfig config;
  try {
    config = llrr::hal::load_can_config(llrr::hal::resolve_can_config_path(board));
  } catch (const std::exception& e) {
    std::cerr << "llrr-canload: " << e.what() << '\n';
    return kExitCannotRun;
  }
  if (!*bitrate_opt) bitrate = static_cast<double>(config.bitrate_bps);
  const llrr::hal::BusLoad load = llrr::hal::worst_case_bus_load(config, rate_hz, bitrate);
  const double budget = llrr::hal::kBusLoadBudgetPercent;
  const bool over = load.load_percent > budget;

  if (json) {
    nlohmann::json frames = nlohmann::json::array();
    for (std::size_t i = 0; i < load.item_count; ++i) {
      const auto& it = load.items[i];
      frames.push_back({{"name", it.name},
                        {"payload_bytes", it.payload_bytes},
                        {"frame_bits", it.frame_bits},
                        {"frames_per_cycle", it.frames_per_cycle},
                        {"bits_per_cycle", it.bits_per_cycle}});
    }
    nlohmann::json j{{"bits_per_cycle", load.bits_per_cycle},
                     {"load_percent", load.load_percent},
                     {"budget_percent", budget},
                     {"over_budget", over},
                     {"rate_hz", rate_hz},
                     {"bitrate_bps", bitrate},
                     {"frames", frames}};
    std::cout << j.dump() << '\n';
  } else {
    std::printf("worst case per %.6g Hz cycle at %.6g bit/s (bit stuffing included):\n", rate_hz, bitrate);
    std::printf("  %-12s %5s %10s %16s %14s\n", "frame", "bytes", "bits/frame", "frames/cycle", "bits/cycle");
    for (std::size_t i = 0; i < load.item_count; ++i) {
      const auto& it = load.items[i];
      std::printf("  %-12s %5d %10d %16.4f %14.2f\n", it.name, it.payload_bytes, it.frame_bits,
                  it.frames_per_cycle, it.bits_per_cycle);
    }
    std::printf("bits_per_cycle %.2f\nload_percent %.2f (budget %.0f %%)\n", load.bits_per_cycle, load.load_percent,
                budget);
  }
  std::fflush(stdout);
  if (!over) return kExitWithinBudget;
  std::fprintf(stderr, "llrr-canload: %s: worst-case load %.2f %% is over the %.0f %% budget at %.6g Hz, %.6g bit/s\n",
               check ? "error" : "warning", load.load_percent, budget, rate_hz, bitrate);
  return check ? kExitOverBudget : kExitWithinBudget;
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-canload", run, argc, argv, kExitCannotRun); }
