// llrr-sim: the plant on the command line. `dynamics` prints the rigid-link terms at one
// state; `run` integrates one of the paper's scenarios into a CSV and a PNG.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "host_tools/llrr_sim/arguments.h"
#include "host_tools/llrr_sim/dynamics_command.h"
#include "host_tools/llrr_sim/run_command.h"
#include "sim/scenarios/run.h"
#include "sim/scenarios/scenario.h"

namespace {

std::string scenario_help() {
  std::string out = "\nScenarios (llrr-sim run --scenario NAME):\n";
  for (const auto& s : llrr::sim::scenarios()) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-22s %s; default %g s\n", std::string(s.name).c_str(),
                  std::string(s.description).c_str(), s.duration_s);
    out += line;
  }
  out +=
      "\nCSV: DIR/NAME.csv sampled every 1 ms (independent of --dt; --dt must divide 1 ms),\n"
      "columns t_s,q1_rad,q2_rad,q3_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,i1_A,i2_A,i3_A,u1_V,u2_V,u3_V.\n"
      "Lists are hip,knee,ankle; write a negative first element as --q0=-1.57,0,0.\n"
      "\nExit codes: 0 done; 1 run-time error (files, plotting, a non-finite result); 2 bad arguments.\n";
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace llrr::tools;
  CLI::App app{"llrr-sim: simulate the 3-DOF lower-limb rehabilitation robot (Gam et al. model)"};
  app.footer(scenario_help());
  app.require_subcommand(1);

  std::string q_text, qd_text;
  std::optional<std::string> dyn_params;
  auto* dynamics = app.add_subcommand("dynamics", "print {\"M\", \"C_qd\", \"G\"} of the rigid links at (q, qd) as JSON");
  dynamics->add_option("--q", q_text, "joint angles a,b,c (rad)")->required();
  dynamics->add_option("--qd", qd_text, "joint speeds d,e,f (rad/s)")->required();
  dynamics->add_option("--params", dyn_params, "robot description YAML (default: the paper's Table 2)");

  RunArguments run_args;
  auto* run = app.add_subcommand("run", "run a scenario into DIR/NAME.csv and DIR/NAME.png");
  run->footer(scenario_help());
  run->add_option("--scenario", run_args.scenario, "scenario name (see below)")->required();
  run->add_option("--out", run_args.out_dir, "output directory (created if missing)")->required();
  run->add_option("--duration", run_args.duration_s, "simulated time, s, whole ms (default: per scenario)");
  run->add_option("--dt", run_args.dt_s, "RK4 step, s, must divide 1 ms (default 1e-4)");
  run->add_option("--q0", run_args.q0_rad, "initial joint angles a,b,c (rad)");
  run->add_option("--voltages", run_args.voltages_V, "terminal voltages u1,u2,u3 (V)");
  run->add_option("--params", run_args.params_file, "robot description YAML (default: the paper's Table 2)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "llrr-sim: error: " << e.what() << "\nRun 'llrr-sim --help' for usage.\n";
    return 2;
  }

  try {
    if (*dynamics) {
      const auto params = load_params_option(dyn_params);
      std::cout << dynamics_json(params, parse_triple(q_text, "--q"), parse_triple(qd_text, "--qd")) << "\n";
    } else {
      std::cout << run_command(run_args) << std::endl;
    }
  } catch (const UsageError& e) {
    std::cerr << "llrr-sim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "llrr-sim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
