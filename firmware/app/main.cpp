// llrr-firmware: runs one session of the controller against the backend of a board file, the
// simulated plant included (the robot program, without it, is llrr-controller).
// Exit codes: exit_codes() in session_cli.cpp (also in --help and firmware/README.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware/app/injection.h"
#include "firmware/app/report_tool.h"
#include "firmware/app/session.h"
#include "firmware/app/session_cli.h"
#include "firmware/plant_backend/plant_backend.h"
#include "sim/cli/checks.h"

namespace {

constexpr const char* kProgram = "llrr-firmware";

int run(int argc, char** argv) {
  using namespace llrr::firmware;
  if (wants_list_faults(argc, argv)) return list_faults(kProgram, argc, argv);
  CLI::App app{"llrr-firmware: the LLRR controller, one session against the board's backend"};
  SessionOptions o;
  std::vector<std::string> injects;
  std::vector<std::string> torques;
  std::string start_q;
  bool no_plots = false;
  const SessionCli common =
      add_session_options(app, o, {"output directory: telemetry.csv, summary.json, PNG plots", false});
  app.add_option("--inject", injects,
                 "FAULT@T: encoder-jump:JOINT, encoder-freeze:JOINT, drive-fault:JOINT, overcurrent:JOINT, "
                 "estop, overruns:N, stall:MS, joint-sensor-stuck:JOINT, joint-sensor-jump:JOINT:DEG, "
                 "joint-sensor-noise:JOINT:DEG[:S] (repeatable)");
  app.add_option("--patient-torque", torques, "JOINT:NM@T: a step of external torque from T on (repeatable)");
  app.add_option("--world", o.world, "plant backend: the world file to simulate, instead of the board's backend.plant.world")
      ->check(llrr::cli::non_empty());
  CLI::Option* start_q_opt =
      app.add_option("--start-q-deg", start_q, "H,K,A: plant backend: start the limb here (model degrees), whatever the "
                                               "board or the world say");
  app.add_flag("--no-plots", no_plots, "do not run llrr-report on the session folder (PNG plots, report.html)");
  try {
    app.parse(argc, argv);
    for (const std::string& s : injects) o.injections.push_back(parse_injection(s));
    for (const std::string& s : torques) o.patient_torques.push_back(parse_patient_torque(s));
    if (*start_q_opt) o.start_q_deg = parse_start_q_deg(start_q);
    if (exercise_missing(common)) throw CLI::RequiredError("--exercise (or --home alone, to home the joints)");
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, 1);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "llrr-firmware: %s\n", e.what());
    return 1;
  }
  apply_session_options(common, o);
  o.plots = !no_plots;
  o.program = kProgram;

  o.stop_signals = install_stop_handlers();
  const SessionResult r = run_session(o);
  print_session_report(r);
  // Plots only of a telemetry.csv this session wrote (never of a stale one).
  const std::string csv = (std::filesystem::path(o.out_dir) / "telemetry.csv").string();
  if (o.plots && r.cycles > 0 && std::find(r.files.begin(), r.files.end(), csv) != r.files.end()) {
    if (const std::string w = run_report_tool(o.out_dir); !w.empty()) std::fprintf(stderr, "llrr-firmware: warning: %s\n", w.c_str());
  }
  print_session_reason(kProgram, r);
  return r.exit_code();
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main(kProgram, run, argc, argv, 3); }
