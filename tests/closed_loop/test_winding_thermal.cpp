// Thermal protection: the winding temperature estimated from the measured current stops a
// session with a sustained over-current before the winding reaches its limit, and the
// normal exercises stay far from it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

// The winding's true temperature: the plant's true current through a first-order model with
// the simulated world's default thermal constants (sim/world/world.h ThermalParams: 4 K/W,
// 600 s, 25 degC ambient and start, copper 0.39 %/K from 25 degC), integrated here on its own.
class TrueWinding final : public SessionProbe {
 public:
  std::array<double, 3> temperature_C{25.0, 25.0, 25.0};
  std::vector<std::array<double, 3>> history;
  void cycle_done(std::uint64_t, double, Supervisor&, hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr) return;
    for (std::size_t j = 0; j < 3; ++j) {
      const double i = plant->plant().state().i_A[static_cast<Eigen::Index>(j)];
      const double r = plant->config().robot.drives[j].resistance_Ohm * (1.0 + 0.0039 * (temperature_C[j] - 25.0));
      const double c = 600.0 / 4.0;
      temperature_C[j] += 1e-3 * (i * i * r - (temperature_C[j] - 25.0) / 4.0) / c;
    }
    history.push_back(temperature_C);
  }
};

// The estimate the firmware should have made, recomputed from the telemetry's measured
// currents with the board's settings (the board ships the defaults).
double estimate_trip_time_s(const SessionResult& r, const BoardConfig& board, std::size_t j) {
  const WindingThermalSettings& w = board.limits.winding;
  double t = w.ambient_C;
  const double c = w.time_constant_s / w.thermal_resistance_K_W;
  for (std::size_t k = 1; k < r.telemetry.size(); ++k) {
    const double i = r.telemetry[k].current_A[j];
    const double res = board.robot.drives[j].resistance_Ohm * (1.0 + w.copper_alpha_per_K * (t - w.resistance_ref_C));
    t += (r.telemetry[k].t_s - r.telemetry[k - 1].t_s) * (i * i * res - (t - w.ambient_C) / w.thermal_resistance_K_W) / c;
    if (t >= w.winding_limit_C - w.margin_K) return r.telemetry[k].t_s;
  }
  return -1.0;
}

TEST(WindingThermal, ASustainedOverCurrentStopsTheSessionBeforeTheWindingsLimit) {
  // The patient pushes the hanging thigh forward with 20 N m from 0.5 s on: the hip holds it with
  // ~13 A, well under its 22 A over-current limit and for as long as it is asked to.
  SessionOptions o;
  o.board_path = kBoard;
  o.duration_s = 200.0;
  o.patient_torques.push_back(parse_patient_torque("hip:20@0.5"));
  TrueWinding truth;
  o.probe = &truth;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_FALSE(r.faults.empty());
  const SessionFault& f = r.faults.front();
  EXPECT_EQ(f.code, FaultCode::kWindingTemperature) << r.reason;
  EXPECT_EQ(f.joint, 0);
  const BoardConfig board = load_board_config(kBoard);
  EXPECT_GE(f.value, board.limits.winding.winding_limit_C - board.limits.winding.margin_K);
  EXPECT_GT(r.peak_current_A[0], 10.0);
  EXPECT_LT(r.peak_current_A[0], board.limits.joints[0].current_max_A);
  // When the estimate says it should, within a cycle.
  const double expected = estimate_trip_time_s(r, board, 0);
  ASSERT_GT(expected, 0.0);
  EXPECT_NEAR(f.t_s, expected, 0.0015);
  // Before the winding itself got there, and it never did afterwards either.
  double peak_true = 0.0;
  for (const auto& t : truth.history) peak_true = std::max(peak_true, t[0]);
  std::printf("winding trip at %.1f s: estimate %.1f degC, true winding %.1f degC at most (limit %.0f)\n", f.t_s,
              f.value, peak_true, board.limits.winding.winding_limit_C);
  EXPECT_LT(peak_true, board.limits.winding.winding_limit_C);
  // A controlled stop: the limb is brought to rest with power before the drives go off.
  EXPECT_EQ(fault_reaction(FaultCode::kWindingTemperature), FaultReaction::kControlledStop);
}

TEST(WindingThermal, TheNormalExercisesStayFarFromIt) {
  for (const char* e : {"cpm-knee", "gait", "cpm-hip", "cpm-ankle"}) {
    SessionOptions o;
    o.board_path = kBoard;
    o.exercise = e;
    o.keep_telemetry = false;
    const SessionResult r = run_session(o);
    ASSERT_EQ(r.end, SessionEnd::kCompleted) << e << ": " << r.reason;
    const BoardConfig board = load_board_config(kBoard);
    for (std::size_t j = 0; j < 3; ++j) {
      std::printf("%s: peak winding estimate %s %.2f degC\n", e, hal::kJointNames[j], r.peak_winding_estimate_C[j]);
      EXPECT_LT(r.peak_winding_estimate_C[j], board.limits.winding.ambient_C + 10.0) << e << " " << j;
    }
  }
}

}  // namespace
}  // namespace llrr::firmware
