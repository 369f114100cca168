#pragma once
// Shared harness of the closed-loop tests in the simulated worlds (boards/sim/worlds): the sim
// board switched to a world (incremental motor encoders, joint-side sensors, the reference
// patient in the controller's model), world files derived from a shipped one (other encoder
// power-up counts, a scripted effort), and a probe that pairs every cycle's reference with the
// plant's TRUE angles, so tracking figures are measured against what the limb really did,
// not against the firmware's own estimate.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/app/session.h"
#include "firmware/config/board_config.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware::world_test {

inline constexpr double kDeg = 180.0 / std::numbers::pi;
inline const std::string kSrc = LLRR_SOURCE_DIR;
inline const std::string kBoard = kSrc + "/boards/sim/board.yaml";
inline const std::string kWorlds = kSrc + "/boards/sim/worlds/";
inline const std::vector<std::string> kShippedWorlds = {"nominal",       "heavy-leg",    "light-leg",
                                                         "hot-motors",    "high-friction", "low-friction",
                                                         "spastic",       "weak-joint-sensor"};

inline std::string world_file(const std::string& name) { return kWorlds + name + ".yaml"; }

// The sim board in a world: the world's plant, the joint sensors the worlds mount (14 bits,
// reading 0 at model angle 0, counting with q: boards/sim/board.yaml's commented section),
// incremental encoders, and a patient attached (the reference profile, the default).
inline void put_in_world(BoardConfig& b, const std::string& world) {
  b.backend.plant.world = world;
  b.commissioning = false;
  b.encoders.absolute = false;
  JointSensorBoardConfig s;
  s.backlash_rad = 0.3 / kDeg;
  s.tolerance_rad = 1.0 / kDeg;
  b.joint_sensors = s;
}

// Writes through a file of this process's own, then renames it into place: ctest runs the
// cases of one executable in parallel processes that write the same derived files.
inline void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + "." + std::to_string(::getpid()) + ".tmp";
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, path);
}

// A copy of a shipped world under the test's temp dir with lines replaced (the key at the
// start of a line, e.g. "encoders:"), extra text appended, and the robot file made absolute
// so the copy resolves it wherever it lives.
inline std::string derived_world(const std::string& base, const std::string& name,
                                 const std::vector<std::pair<std::string, std::string>>& replace,
                                 const std::string& append = "") {
  std::ifstream in(world_file(base));
  std::ostringstream out;
  std::string line;
  std::size_t replaced = 0;
  while (std::getline(in, line)) {
    if (line.rfind("robot: ../robot.yaml", 0) == 0) line = "robot: " + kSrc + "/boards/sim/robot.yaml";
    for (const auto& [key, text] : replace) {
      if (line.rfind(key, 0) == 0) {
        line = text;
        ++replaced;
      }
    }
    out << line << "\n";
  }
  EXPECT_EQ(replaced, replace.size()) << "a replaced key is missing from " << base;
  out << append;
  const auto path = std::filesystem::path(::testing::TempDir()) / ("llrr_world_" + name + ".yaml");
  write_atomically(path, out.str());
  return path.string();
}

// The built-in gait (0.5 Hz, 10 strides) at a fraction of its amplitude. In the standing
// posture with the reference patient's leg the full gait is beyond the hip drive (the
// feasibility check: 29.1 V needed at 1.46 s, 22.8 V allowed; 0.8 still needs 24.7 V), so
// the sessions in a world run it at 0.7, the largest tenth that fits.
inline constexpr double kGaitAmplitudeInWorld = 0.7;
inline std::string gait_at_amplitude(double scale) {
  std::ifstream in(kSrc + "/firmware/exercise/builtin/gait.yaml");
  std::ostringstream out;
  std::string line;
  bool replaced = false;
  while (std::getline(in, line)) {
    if (line.rfind("amplitude_scale:", 0) == 0) {
      out << "amplitude_scale: " << scale << "\n";
      replaced = true;
    } else {
      out << line << "\n";
    }
  }
  EXPECT_TRUE(replaced);
  std::ostringstream name;
  name << "llrr_gait_x" << scale << ".yaml";
  const auto path = std::filesystem::path(::testing::TempDir()) / name.str();
  write_atomically(path, out.str());
  return path.string();
}

// Uniform in [lo, hi) from a 64-bit Mersenne twister's top 53 bits: the same on every platform
// (std::uniform_real_distribution is not specified bit for bit).
inline double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53;
}

// Every cycle's true joint angles (the probe runs after the cycle, when the plant is at the
// cycle's sampling instant: nothing integrates it between the read and the next read), and
// the peak spasticity catch count, for the tracking figures against the truth.
class TruthProbe final : public SessionProbe {
 public:
  TruthProbe() { q_true_rad.reserve(40000); }
  void cycle_done(std::uint64_t /*index*/, double /*t_s*/, Supervisor& /*sup*/, hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr) return;
    if (q_true_rad.size() == q_true_rad.capacity()) {
      overflow = true;
      return;
    }
    const auto& q = plant->plant().state().q_rad;
    q_true_rad.push_back({q[0], q[1], q[2]});
    catches = plant->plant().spasticity_catch_count();
  }
  std::vector<std::array<double, 3>> q_true_rad;
  bool overflow = false;
  std::array<std::uint32_t, 3> catches{};
};

struct TrueTracking {
  std::array<double, 3> rms_deg{}, max_deg{};
  std::array<double, 3> rms_current_A{};  // measured current, over the same cycles
  std::size_t samples = 0;
};

// Reference minus TRUE angle over the RUNNING and STOPPING cycles (the cycles the firmware's
// own statistics use), from the telemetry's references and the probe's truth.
inline TrueTracking true_tracking(const SessionResult& r, const TruthProbe& p) {
  TrueTracking t;
  EXPECT_FALSE(p.overflow);
  EXPECT_EQ(r.telemetry_dropped, 0u);
  EXPECT_EQ(r.telemetry.size(), p.q_true_rad.size()) << "one truth sample per telemetry record";
  const std::size_t n = std::min(r.telemetry.size(), p.q_true_rad.size());
  std::array<double, 3> sum{}, sum_i{};
  for (std::size_t k = 0; k < n; ++k) {
    const TelemetryRecord& rec = r.telemetry[k];
    const auto s = static_cast<SafetyState>(rec.state);
    if (s != SafetyState::kRunning && s != SafetyState::kStopping) continue;
    ++t.samples;
    for (std::size_t j = 0; j < 3; ++j) {
      const double e = (rec.q_ref_rad[j] - p.q_true_rad[k][j]) * kDeg;
      sum[j] += e * e;
      t.max_deg[j] = std::max(t.max_deg[j], std::fabs(e));
      sum_i[j] += static_cast<double>(rec.current_A[j]) * static_cast<double>(rec.current_A[j]);
    }
  }
  for (std::size_t j = 0; j < 3; ++j) {
    if (t.samples == 0) break;
    t.rms_deg[j] = std::sqrt(sum[j] / static_cast<double>(t.samples));
    t.rms_current_A[j] = std::sqrt(sum_i[j] / static_cast<double>(t.samples));
  }
  return t;
}

struct WorldRun {
  SessionResult result;
  TrueTracking truth;
  std::array<std::uint32_t, 3> catches{};
};

// A session of the sim board in `world`, no plots.
inline SessionOptions world_options(const std::string& world, const std::string& exercise, double duration_s = 0.0,
                                    const std::function<void(BoardConfig&)>& edit = {}) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = exercise;
  o.duration_s = duration_s;
  o.plots = false;
  o.edit_board = [world, edit](BoardConfig& b) {
    put_in_world(b, world);
    if (edit) edit(b);
  };
  return o;
}

inline WorldRun run_in_world(const std::string& world, const std::string& exercise, const std::string& controller,
                             double duration_s = 0.0, const std::vector<std::string>& patient_torques = {},
                             const std::function<void(BoardConfig&)>& edit = {}) {
  WorldRun w;
  TruthProbe probe;
  SessionOptions o = world_options(world, exercise, duration_s, edit);
  o.controller = controller;
  o.probe = &probe;
  for (const std::string& p : patient_torques) o.patient_torques.push_back(parse_patient_torque(p));
  w.result = run_session(o);
  w.truth = true_tracking(w.result, probe);
  w.catches = probe.catches;
  return w;
}

// One line per run for the log and the README's table.
inline void print_run(const std::string& label, const WorldRun& w) {
  const SessionResult& r = w.result;
  std::printf("%-18s %-10s %-16s %-9s true rms %.3f / %.3f / %.3f  max %.3f / %.3f / %.3f  "
              "(firmware rms %.3f / %.3f / %.3f)  rms A %.2f / %.2f / %.2f  peak A %.2f / %.2f / %.2f %s\n",
              label.c_str(), r.exercise.c_str(), r.controller.c_str(), session_end_name(r.end), w.truth.rms_deg[0],
              w.truth.rms_deg[1], w.truth.rms_deg[2], w.truth.max_deg[0], w.truth.max_deg[1], w.truth.max_deg[2],
              r.rms_error_deg[0], r.rms_error_deg[1], r.rms_error_deg[2], w.truth.rms_current_A[0],
              w.truth.rms_current_A[1], w.truth.rms_current_A[2], r.peak_current_A[0], r.peak_current_A[1],
              r.peak_current_A[2], r.reason.c_str());
  for (const SessionFault& f : r.faults) {
    std::printf("    fault %s joint %d at %.3f s value %.4g\n", fault_name(f.code), f.joint, f.t_s, f.value);
  }
}

}  // namespace llrr::firmware::world_test
