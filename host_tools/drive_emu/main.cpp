// llrr-drive-emu: the three LLRR drives, with the simulated leg behind them, on a CAN
// interface, so the firmware's closed loop runs over a real SocketCAN stack (vcan).
// Options, their meaning and the exit codes: host_tools/drive_emu/README.md.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/config/backend_error.h"
#include "firmware/plant_backend/plant_backend.h"
#include "hal/plant/plant_hardware.h"
#include "sim/cli/checks.h"
#include "host_tools/drive_emu/emulator_config.h"
#include "host_tools/drive_emu/emulator_runner.h"

namespace {

constexpr int kExitStopped = 0;
constexpr int kExitBadArguments = 1;
constexpr int kExitCanError = 2;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// The plant being served, once at start: which world (or none), where the limb starts and
// what the drives' counters read at power-up.
void print_start_line(const std::string& board, const std::string& iface, const llrr::tools::EmulatorConfig& c,
                      const llrr::tools::EmulatedDrives& drives) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto& q = drives.plant().plant().state().q_rad;
  std::string world = "none (the board's robot alone, absolute encoders, no joint sensors)";
  if (c.plant.world) {
    const llrr::sim::World& w = *c.plant.world;
    world = w.path + " (" + w.description + "; encoder counts at power-up " + std::to_string(w.encoder_start_counts[0]) +
            ", " + std::to_string(w.encoder_start_counts[1]) + ", " + std::to_string(w.encoder_start_counts[2]) + ")";
  }
  std::fprintf(stderr, "llrr-drive-emu: board %s, world %s, start q %.2f, %.2f, %.2f deg; serving %s at %g Hz (lockstep)\n",
               board.c_str(), world.c_str(), q[0] * kDeg, q[1] * kDeg, q[2] * kDeg, iface.c_str(), c.rate_hz);
}

int run(int argc, char** argv) {
  using namespace llrr::tools;
  // "--stop-answering@T" and "--estop@T" are accepted as spelled; CLI11 wants "--OPTION T".
  std::vector<std::string> args(argv, argv + argc);
  std::vector<std::string> fixed;
  for (const std::string& a : args) {
    bool split = false;
    for (const char* option : {"--stop-answering@", "--estop@"}) {
      if (split || a.rfind(option, 0) != 0) continue;
      fixed.emplace_back(option, std::strlen(option) - 1);
      fixed.push_back(a.substr(std::strlen(option)));
      split = true;
    }
    if (!split) fixed.push_back(a);
  }
  std::vector<char*> argv2;
  for (std::string& a : fixed) argv2.push_back(a.data());

  CLI::App app{"llrr-drive-emu: the three LLRR drives and the simulated leg on a CAN interface"};
  app.footer(llrr::cli::exit_codes_footer(
      {{kExitStopped, "stopped by SIGINT/SIGTERM or --exit-after-idle"},
       {kExitBadArguments, "bad arguments, or the board cannot be read"},
       {kExitCanError, "the CAN interface failed (cannot be opened, read or written), or another run-time error"}}));
  std::string iface = "vcan0", board;
  std::string world, start_q;
  std::string drop;
  double delay_ms = 0.0, idle_s = 0.0, command_timeout_ms = 0.0;
  double stop_answering_s = 0.0, estop_s = 0.0;
  std::uint64_t seed = 1;
  std::vector<std::string> silence, drive_faults, glitches, boot_faults, heartbeat_stops, bus_offs;
  std::string error_passive;
  double no_ack_s = 0.0;
  bool quiet = false;
  app.add_option("--iface", iface, "CAN interface")->capture_default_str()->check(llrr::cli::non_empty());
  app.add_option("--board", board, "board file, e.g. boards/vcan-bench/board.yaml")
      ->required()
      ->check(llrr::cli::non_empty());
  app.add_option("--world", world,
                 "world file to simulate instead of the board's backend.plant.world (relative to the current directory)")
      ->check(llrr::cli::non_empty());
  CLI::Option* start_q_opt = app.add_option(
      "--start-q-deg", start_q, "H,K,A: start the limb here (model degrees), whatever the board or the world say");
  app.add_option("--drop-feedback", drop, "PCT[@T]: drop PCT % of feedback frames (from emulated time T)")
      ->check(llrr::cli::non_empty());
  app.add_option("--delay-feedback-ms", delay_ms, "send every feedback frame MS ms later (wall clock)")
      ->check(llrr::cli::finite_in(0.0, 10000.0));
  app.add_option("--silence", silence, "JOINT[@T]: that drive sends nothing from T on (repeatable)");
  app.add_option("--drive-fault", drive_faults, "JOINT@T: that drive latches an internal fault (repeatable)");
  app.add_option("--encoder-glitch", glitches,
                 "JOINT@T[:COUNTS]: the encoder count jumps by COUNTS (default 10 deg of joint angle)");
  app.add_option("--bus-off", bus_offs, "JOINT@T: that drive's CAN controller goes bus-off at T: it sends nothing more");
  CLI::Option* no_ack_opt =
      app.add_option("--no-ack", no_ack_s, "T: the drives' logic loses power at T: nothing answers, every command unacknowledged")
          ->check(llrr::cli::finite_in(0.0, 1e9));
  app.add_option("--error-passive", error_passive, "T[:N]: at T, N (10) error-passive reports, then error-active again")
      ->check(llrr::cli::non_empty());
  app.add_option("--stop-heartbeat", heartbeat_stops,
                 "JOINT@T: that drive stops sending heartbeats from T on, and keeps answering (repeatable)");
  app.add_option("--boot-fault", boot_faults,
                 "JOINT[:FAULT]: that drive powers up with a latched hardware fault (default internal; repeatable)");
  CLI::Option* stop_answering =
      app.add_option("--stop-answering", stop_answering_s, "T: from T on no drive sends anything (also --stop-answering@T)")
          ->check(llrr::cli::finite_in(0.0, 1e9));
  CLI::Option* estop = app.add_option("--estop", estop_s, "T: the e-stop is pressed at T (also --estop@T)")
                           ->check(llrr::cli::finite_in(0.0, 1e9));
  CLI::Option* seed_opt = app.add_option("--seed", seed, "seed of the feedback drops (with --drop-feedback)")
                              ->capture_default_str();
  CLI::Option* command_timeout = app.add_option("--command-timeout-ms", command_timeout_ms,
                                                "override can.yaml command_timeout_ms (wall clock); 0 disables it")
                                     ->check(llrr::cli::finite_in(0.0, 100000.0));
  app.add_option("--exit-after-idle", idle_s, "exit once no frame arrived for S s after the first command")
      ->check(llrr::cli::finite_in(0.0, 1e6));
  app.add_flag("--quiet", quiet, "no start line, no summary on exit");
  EmulatorConfig config;
  try {
    app.parse(static_cast<int>(argv2.size()), argv2.data());
    PlantOverrides overrides;
    overrides.world = world;
    if (*start_q_opt) overrides.start_q_deg = llrr::firmware::parse_start_q_deg(start_q);
    try {
      config = emulator_config_from_board(board, overrides);
    } catch (const llrr::firmware::BackendError& e) {
      // The only plant error is the world's: name the option when it came from there.
      if (world.empty()) throw;
      throw std::invalid_argument("--world: " + std::string(e.what()));
    }
    FaultPlan& p = config.faults;
    // The spec parsers name the spec; the message names the option too.
    auto for_option = [](const char* option, auto&& parse) {
      try {
        parse();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(option) + " " + e.what());
      }
    };
    if (!drop.empty()) for_option("--drop-feedback", [&] { parse_drop(drop, p); });
    p.seed = seed;
    p.delay_feedback_ms = delay_ms;
    for_option("--silence", [&] {
      for (const auto& s : silence) p.silence.push_back(parse_joint_at(s, false, false));
    });
    for_option("--drive-fault", [&] {
      for (const auto& s : drive_faults) p.drive_faults.push_back(parse_joint_at(s, true, false));
    });
    for_option("--encoder-glitch", [&] {
      for (const auto& s : glitches) p.encoder_glitches.push_back(parse_joint_at(s, true, true));
    });
    for_option("--bus-off", [&] {
      for (const auto& s : bus_offs) p.bus_offs.push_back(parse_joint_at(s, true, false));
    });
    if (*no_ack_opt) p.no_ack_s = no_ack_s;
    if (!error_passive.empty()) for_option("--error-passive", [&] { parse_error_passive(error_passive, p); });
    for_option("--stop-heartbeat", [&] {
      for (const auto& s : heartbeat_stops) p.heartbeat_stops.push_back(parse_joint_at(s, true, false));
    });
    for_option("--boot-fault", [&] {
      for (const auto& s : boot_faults) p.boot_faults.push_back(parse_boot_fault(s));
    });
    if (*stop_answering) p.stop_answering_s = stop_answering_s;
    if (*estop) p.estop_s = estop_s;
    if (*command_timeout) config.command_timeout_ns = static_cast<llrr::hal::TimeNs>(command_timeout_ms * 1e6);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, kExitBadArguments);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "llrr-drive-emu: %s\n", e.what());
    return kExitBadArguments;
  }
  if (*seed_opt && drop.empty()) {
    std::fputs("llrr-drive-emu: warning: --seed has no effect without --drop-feedback\n", stderr);
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  for (const std::string& m : board_plant_mismatches(board, config)) {
    std::fprintf(stderr, "llrr-drive-emu: warning: %s\n", m.c_str());
  }
  EmulatedDrives drives(config);
  if (!quiet) print_start_line(board, iface, config, drives);
  RunnerOptions ro;
  ro.iface = iface;
  ro.exit_after_idle_s = idle_s;
  ro.stop = &g_stop;
  const RunnerResult r = run_emulator(drives, ro);
  if (!r.ok) {
    std::fprintf(stderr, "llrr-drive-emu: %s\n", r.error.c_str());
    return kExitCanError;
  }
  if (!quiet) {
    const EmulatorStats& s = drives.stats();
    std::fprintf(stderr,
                 "llrr-drive-emu: world %s: %llu commands, %llu cycles (%.3f s emulated), feedback sent %llu dropped %llu "
                 "silenced %llu, joint sensor sent %llu unencodable %llu, heartbeats %llu, EMCY %llu, malformed in %llu, "
                 "send failures %llu\n",
                 config.plant.world ? config.plant.world->path.c_str() : "none",
                 static_cast<unsigned long long>(s.commands), static_cast<unsigned long long>(s.cycles),
                 drives.emulated_time_s(), static_cast<unsigned long long>(s.feedback_sent),
                 static_cast<unsigned long long>(s.feedback_dropped), static_cast<unsigned long long>(s.feedback_silenced),
                 static_cast<unsigned long long>(s.joint_sensor_sent),
                 static_cast<unsigned long long>(s.joint_sensor_unencodable),
                 static_cast<unsigned long long>(s.heartbeats), static_cast<unsigned long long>(s.emcys),
                 static_cast<unsigned long long>(s.malformed_in), static_cast<unsigned long long>(r.send_failures));
    for (const InjectionRecord& i : drives.injections()) {
      std::fprintf(stderr, "llrr-drive-emu: injected %s at cycle %llu (t = %.3f s)\n", i.what.c_str(),
                   static_cast<unsigned long long>(i.cycle), i.t_s);
    }
  }
  return kExitStopped;
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-drive-emu", run, argc, argv, kExitCanError); }
