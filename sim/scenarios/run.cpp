#include "sim/scenarios/run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "sim/files/atomic_file.h"
#include "sim/plant/plant.h"

namespace llrr::sim {
namespace {

// "Divides to within rounding": decimal step sizes such as 1e-4 are not exact in binary.
constexpr double kRatioTolerance = 1e-9;

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void check_finite(const std::array<double, kJointCount>& v, const char* what) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(v[j])) {
      throw ScenarioError(std::string(what) + "[" + std::to_string(j) + "] is not finite");
    }
  }
}

Vec3 to_vec(const std::array<double, kJointCount>& a) { return Vec3(a[0], a[1], a[2]); }

double link_energy_J(const RigidModel& model, const PlantState& x) {
  return model.kinetic_energy_J(x.q_rad, x.qd_rad_s) + model.potential_energy_J(x.q_rad);
}

}  // namespace

std::size_t steps_per_sample(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0 || dt_s > kSamplePeriod_s * (1.0 + kRatioTolerance)) {
    throw ScenarioError("step " + format_g(dt_s) + " s must be in (0, 0.001] s");
  }
  const double ratio = kSamplePeriod_s / dt_s;
  const double whole = std::round(ratio);
  if (std::abs(ratio - whole) > kRatioTolerance * ratio) {
    throw ScenarioError("step " + format_g(dt_s) + " s does not divide the 1 ms CSV sample period (1 ms / dt = " +
                        format_g(ratio) + "); use e.g. 1e-4, 2e-4, 2.5e-4, 5e-4 or 1e-3");
  }
  return static_cast<std::size_t>(whole);
}

std::size_t sample_count(double duration_s) {
  if (!std::isfinite(duration_s) || duration_s <= 0.0 || duration_s > kMaxDuration_s) {
    throw ScenarioError("duration " + format_g(duration_s) + " s must be in (0, " + format_g(kMaxDuration_s) +
                        "] s");
  }
  const double ratio = duration_s / kSamplePeriod_s;
  const double whole = std::round(ratio);
  if (std::abs(ratio - whole) > kRatioTolerance * std::max(1.0, ratio)) {
    throw ScenarioError("duration " + format_g(duration_s) + " s is not a whole number of milliseconds");
  }
  return static_cast<std::size_t>(whole);
}

std::size_t step_count(double duration_s, double dt_s) {
  const std::size_t samples = sample_count(duration_s);
  const std::size_t stride = steps_per_sample(dt_s);
  // In floating point: samples * stride can overflow size_t long before it is refused.
  const double steps = static_cast<double>(samples) * static_cast<double>(stride);
  if (steps > static_cast<double>(kMaxSteps)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%.4g s at a %.4g s step is %.3g RK4 steps, more than the cap of %.3g (%g s at a %g s step); "
                  "use a larger --dt or a shorter --duration",
                  duration_s, dt_s, steps, static_cast<double>(kMaxSteps), kMaxDuration_s,
                  kMaxDuration_s / static_cast<double>(kMaxSteps));
    throw ScenarioError(buf);
  }
  return samples * stride;
}

ScenarioRequest default_request(const ScenarioDefinition& scenario) {
  ScenarioRequest r;
  r.scenario = &scenario;
  r.duration_s = scenario.duration_s;
  r.dt_s = kDefaultStep_s;
  r.q0_rad = scenario.q0_rad;
  r.voltages_V = scenario.voltages_V;
  return r;
}

ScenarioResult run_scenario(const ScenarioRequest& request) {
  if (request.scenario == nullptr) throw ScenarioError("no scenario given");
  const ScenarioDefinition& sc = *request.scenario;
  const std::size_t stride = steps_per_sample(request.dt_s);
  const std::size_t samples = sample_count(request.duration_s);
  (void)step_count(request.duration_s, request.dt_s);
  check_finite(request.q0_rad, "q0");
  check_finite(request.voltages_V, "voltages");

  PlantOptions options = sc.options;
  options.dt_s = request.dt_s;
  Plant plant(request.params, options);
  PlantState x0;
  x0.q_rad = to_vec(request.q0_rad);
  plant.reset(x0, 0.0);
  // Without motor circuits the plant ignores voltages; record what actually acts: zero.
  const std::array<double, kJointCount> applied_V =
      options.motors ? request.voltages_V : std::array<double, kJointCount>{};
  plant.set_voltage(to_vec(applied_V));

  ScenarioResult result;
  result.name = std::string(sc.name);
  result.duration_s = static_cast<double>(samples) * kSamplePeriod_s;
  result.dt_s = request.dt_s;
  result.steps = samples * stride;
  result.rows.reserve(samples + 1);

  const auto record = [&](std::size_t k) {
    const PlantState& x = plant.state();
    CsvRow row{};
    row[0] = static_cast<double>(k) * kSamplePeriod_s;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      row[1 + j] = x.q_rad[jj];
      row[4 + j] = x.qd_rad_s[jj];
      row[7 + j] = x.i_A[jj];
      row[10 + j] = applied_V[j];
    }
    result.rows.push_back(row);
  };
  const auto track_current = [&]() {
    const Vec3& i = plant.state().i_A;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      result.peak_abs_current_A[j] =
          std::max(result.peak_abs_current_A[j], std::abs(i[static_cast<Eigen::Index>(j)]));
    }
  };

  EnergyDrift drift;
  if (sc.conserves_energy) drift.initial_J = link_energy_J(plant.model(), plant.state());

  record(0);
  track_current();
  for (std::size_t k = 1; k <= samples; ++k) {
    for (std::size_t s = 0; s < stride; ++s) {
      plant.step();
      track_current();
    }
    record(k);
    if (sc.conserves_energy) {
      const PlantState& x = plant.state();
      drift.max_abs_drift_J =
          std::max(drift.max_abs_drift_J, std::abs(link_energy_J(plant.model(), x) - drift.initial_J));
      drift.peak_kinetic_J = std::max(drift.peak_kinetic_J, plant.model().kinetic_energy_J(x.q_rad, x.qd_rad_s));
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    result.final_qd_rad_s[j] = plant.state().qd_rad_s[static_cast<Eigen::Index>(j)];
  }
  if (sc.conserves_energy) {
    // Released at rest on an equilibrium nothing moves; fall back to an absolute 1 J scale.
    const double scale_J = drift.peak_kinetic_J > 1e-12 ? drift.peak_kinetic_J : 1.0;
    drift.relative = drift.max_abs_drift_J / scale_J;
    result.energy = drift;
  }
  return result;
}

void write_csv(const std::string& path, const std::vector<CsvRow>& rows) {
  try {
    files::AtomicFile f(path, 1 << 20);
    std::string line;
    for (std::size_t c = 0; c < kCsvColumnCount; ++c) {
      line += kCsvColumns[c];
      line += c + 1 < kCsvColumnCount ? ',' : '\n';
    }
    f.write(line);
    char cell[40];
    for (const CsvRow& row : rows) {
      for (std::size_t c = 0; c < kCsvColumnCount; ++c) {
        const int n = std::snprintf(cell, sizeof cell, c + 1 < kCsvColumnCount ? "%.10g," : "%.10g\n", row[c]);
        f.write(std::string_view(cell, static_cast<std::size_t>(n)));
      }
    }
    f.commit();
  } catch (const files::FileError& e) {
    throw ScenarioError(e.what());
  }
}

}  // namespace llrr::sim
