#pragma once
// `llrr-sim run`: one scenario into DIR/NAME.csv and DIR/NAME.png, plus a one-line summary.
#include <array>
#include <optional>
#include <string>

#include "sim/params/robot_params.h"
#include "sim/scenarios/run.h"

namespace llrr::tools {

struct RunArguments {
  std::string scenario;
  std::string out_dir;
  std::optional<std::string> duration_s;  // raw option texts; parsed and checked together
  std::optional<std::string> dt_s;
  std::optional<std::string> q0_rad;
  std::optional<std::string> voltages_V;
  std::optional<std::string> params_file;
};

// Checks every argument (UsageError naming it) before anything is written.
sim::ScenarioRequest make_run_request(const RunArguments& args);

// Creates `dir` if needed; UsageError naming --out if that fails or it is not writable.
void prepare_out_dir(const std::string& dir);

// Runs, writes CSV + PNG (+ the .gp script) and returns the summary line.
std::string run_command(const RunArguments& args);

std::string summary_line(const sim::ScenarioResult& result, const std::string& csv_path,
                         const std::string& png_path);

}  // namespace llrr::tools
