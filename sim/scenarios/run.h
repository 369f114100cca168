#pragma once
// Running a scenario: fixed-step RK4 at dt_s, recorded every 1 ms into CSV-ready rows.
// Not real-time: allocates the whole trajectory up front. Throws ScenarioError.
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/params/robot_params.h"
#include "sim/scenarios/scenario.h"

namespace llrr::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// CSV sampling period, independent of the integration step.
inline constexpr double kSamplePeriod_s = 1e-3;
inline constexpr double kDefaultStep_s = 1e-4;
// Longest run accepted: 10 min is 600 001 rows (about 100 MB of CSV).
inline constexpr double kMaxDuration_s = 600.0;

inline constexpr std::size_t kCsvColumnCount = 13;
inline constexpr std::array<const char*, kCsvColumnCount> kCsvColumns{
    "t_s",       "q1_rad",    "q2_rad",    "q3_rad", "qd1_rad_s", "qd2_rad_s", "qd3_rad_s",
    "i1_A",      "i2_A",      "i3_A",      "u1_V",   "u2_V",      "u3_V"};
using CsvRow = std::array<double, kCsvColumnCount>;

// Integration steps per 1 ms sample. dt_s must lie in (0, 1 ms] and divide 1 ms to within
// rounding (relative 1e-9), e.g. 1e-4, 2.5e-4, 5e-4, 1e-3; 3e-4 is refused.
std::size_t steps_per_sample(double dt_s);
// Number of 1 ms intervals in duration_s, which must be finite, in (0, kMaxDuration_s] and a
// whole number of milliseconds (to within rounding).
std::size_t sample_count(double duration_s);

// Most RK4 steps one run may take: the longest run (600 s) at a 10 us step, about 1.5 min at
// the 1.5 us a step costs on the 2-core reference machine (host_tools/llrr_sim/README.md).
inline constexpr std::size_t kMaxSteps = 60'000'000;
// Steps of a run of duration_s at dt_s (both valid as above); throws ScenarioError, naming
// the count and the cap, above kMaxSteps.
std::size_t step_count(double duration_s, double dt_s);

struct ScenarioRequest {
  const ScenarioDefinition* scenario = nullptr;
  RobotParams params{};
  double duration_s = 0.0;
  double dt_s = kDefaultStep_s;
  std::array<double, kJointCount> q0_rad{};
  std::array<double, kJointCount> voltages_V{};
};

// The scenario's own defaults (duration, step, q0, voltages) with the default robot.
ScenarioRequest default_request(const ScenarioDefinition& scenario);

struct EnergyDrift {
  double initial_J = 0.0;
  double max_abs_drift_J = 0.0;     // max over samples of |E(t) - E(0)|
  double peak_kinetic_J = 0.0;      // energy actually exchanged; the drift's scale
  double relative = 0.0;            // max_abs_drift_J / peak_kinetic_J (or / 1 J if at rest)
};

struct ScenarioResult {
  std::string name;
  double duration_s = 0.0;
  double dt_s = 0.0;
  std::size_t steps = 0;
  std::vector<CsvRow> rows;  // rows.size() == duration / 1 ms + 1, t_s = k * 1 ms
  std::array<double, kJointCount> final_qd_rad_s{};
  std::array<double, kJointCount> peak_abs_current_A{};  // over every integration step
  std::optional<EnergyDrift> energy;                     // for energy-conserving scenarios
};

// Validates the request (finite q0 and voltages, step, duration) and runs it.
ScenarioResult run_scenario(const ScenarioRequest& request);

// Writes the header line and one line per row ("%.10g"), atomically (sim/files/atomic_file.h);
// throws ScenarioError "cannot write PATH: REASON".
void write_csv(const std::string& path, const std::vector<CsvRow>& rows);

}  // namespace llrr::sim
