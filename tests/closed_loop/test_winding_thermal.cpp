// Thermal protection: the winding temperature estimated from the measured current stops a
// session with a sustained over-current before the winding reaches its limit, and the
// normal exercises complete below the trip with the estimate above the world's true winding
// temperature (the board's world, boards/sim/worlds/nominal.yaml, simulates the windings on its
// own: summary truth peak_winding_temp_C).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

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
  ASSERT_TRUE(r.truth.has_value() && r.truth->peak_winding_temp_C.has_value());
  const double peak_true = (*r.truth->peak_winding_temp_C)[0];
  std::printf("winding trip at %.1f s: estimate %.1f degC, true winding %.1f degC at most (limit %.0f)\n", f.t_s,
              f.value, peak_true, board.limits.winding.winding_limit_C);
  EXPECT_LT(peak_true, board.limits.winding.winding_limit_C);
  // A controlled stop: the limb is brought to rest with power before the drives go off.
  EXPECT_EQ(fault_reaction(FaultCode::kWindingTemperature), FaultReaction::kControlledStop);
}

TEST(WindingThermal, TheNormalExercisesStayBelowTheTripAndAboveTheTruth) {
  const BoardConfig board = load_board_config(kBoard);
  const double trip_C = board.limits.winding.winding_limit_C - board.limits.winding.margin_K;
  for (const std::string& e : {std::string("cpm-knee"), std::string("cpm-ankle"),
                              std::string(LLRR_SOURCE_DIR) + "/boards/sim/exercises/gait-70.yaml"}) {
    SessionOptions o;
    o.board_path = kBoard;
    o.exercise = e;
    o.keep_telemetry = false;
    const SessionResult r = run_session(o);
    ASSERT_EQ(r.end, SessionEnd::kCompleted) << e << ": " << r.reason;
    ASSERT_TRUE(r.truth.has_value() && r.truth->peak_winding_temp_C.has_value());
    for (std::size_t j = 0; j < 3; ++j) {
      std::printf("%s: %s winding estimate %.1f degC, true %.1f degC (trip %.0f)\n", e.c_str(), hal::kJointNames[j],
                  r.peak_winding_estimate_C[j], (*r.truth->peak_winding_temp_C)[j], trip_C);
      EXPECT_LT(r.peak_winding_estimate_C[j], trip_C) << e << " " << j;
      // Conservative: never below the winding it stands for.
      EXPECT_GE(r.peak_winding_estimate_C[j], (*r.truth->peak_winding_temp_C)[j]) << e << " " << j;
    }
  }
}

}  // namespace
}  // namespace llrr::firmware
