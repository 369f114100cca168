#include "host_tools/llrr_sim/run_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "host_tools/llrr_sim/arguments.h"
#include "host_tools/llrr_sim/scenario_figure.h"
#include "host_tools/plot/plot.h"

namespace llrr::tools {
namespace {

std::string list(const std::array<double, sim::kJointCount>& v, const char* fmt) {
  std::string out = "[";
  for (std::size_t j = 0; j < v.size(); ++j) {
    char buf[32];
    std::snprintf(buf, sizeof buf, fmt, v[j]);
    out += (j == 0 ? "" : ", ");
    out += buf;
  }
  return out + "]";
}

std::string scenario_names() {
  std::string out;
  for (const auto& s : sim::scenarios()) out += (out.empty() ? "" : ", ") + std::string(s.name);
  return out;
}

}  // namespace

sim::ScenarioRequest make_run_request(const RunArguments& args) {
  const sim::ScenarioDefinition* sc = sim::find_scenario(args.scenario);
  if (sc == nullptr) {
    throw UsageError("--scenario: unknown scenario '" + args.scenario + "' (known: " + scenario_names() + ")");
  }
  sim::ScenarioRequest req = sim::default_request(*sc);
  // Checked against the run's own rules here so the message can name the option.
  if (args.duration_s) {
    req.duration_s = parse_number(*args.duration_s, "--duration");
    try {
      (void)sim::sample_count(req.duration_s);
    } catch (const sim::ScenarioError& e) {
      throw UsageError(std::string("--duration: ") + e.what());
    }
  }
  if (args.dt_s) {
    req.dt_s = parse_number(*args.dt_s, "--dt");
    try {
      (void)sim::steps_per_sample(req.dt_s);
    } catch (const sim::ScenarioError& e) {
      throw UsageError(std::string("--dt: ") + e.what());
    }
  }
  if (args.duration_s || args.dt_s) {
    try {
      (void)sim::step_count(req.duration_s, req.dt_s);
    } catch (const sim::ScenarioError& e) {
      throw UsageError(std::string(args.dt_s ? "--dt" : "--duration") + ": " + e.what());
    }
  }
  if (args.q0_rad) req.q0_rad = parse_triple(*args.q0_rad, "--q0");
  if (args.voltages_V) {
    if (!sc->options.motors) {
      throw UsageError("--voltages: scenario '" + args.scenario + "' has no motor circuits to apply them to");
    }
    req.voltages_V = parse_triple(*args.voltages_V, "--voltages");
  }
  req.params = load_params_option(args.params_file);
  return req;
}

void prepare_out_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw UsageError("--out: empty directory name");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw UsageError("--out: '" + dir + "' exists and is not a directory");
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("--out: cannot create directory '" + dir + "': " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw UsageError("--out: directory '" + dir + "' is not writable");
}

std::string summary_line(const sim::ScenarioResult& result, const std::string& csv_path,
                         const std::string& png_path) {
  char head[160];
  std::snprintf(head, sizeof head, "%s: %.3f s, %zu steps of %g ms", result.name.c_str(), result.duration_s,
                result.steps, result.dt_s * 1e3);
  std::string out = head;
  out += ", final qd = " + list(result.final_qd_rad_s, "%.4g") + " rad/s";
  if (result.energy) {
    char e[160];
    std::snprintf(e, sizeof e, ", energy drift = %.3g of peak KE (max |E-E0| = %.3g J, peak KE = %.4g J)",
                  result.energy->relative, result.energy->max_abs_drift_J, result.energy->peak_kinetic_J);
    out += e;
  } else {
    out += ", peak |i| = " + list(result.peak_abs_current_A, "%.4g") + " A";
  }
  return out + " -> " + csv_path + ", " + png_path;
}

std::string run_command(const RunArguments& args) {
  const sim::ScenarioRequest req = make_run_request(args);
  prepare_out_dir(args.out_dir);
  const sim::ScenarioResult result = sim::run_scenario(req);
  const std::filesystem::path dir(args.out_dir);
  const std::string csv = (dir / (result.name + ".csv")).string();
  const std::string png = (dir / (result.name + ".png")).string();
  sim::write_csv(csv, result.rows);
  // Absolute paths keep the .gp script usable from any working directory.
  plot::render_png(scenario_figure(req), std::filesystem::absolute(csv), std::filesystem::absolute(png));
  return summary_line(result, csv, png);
}

}  // namespace llrr::tools
