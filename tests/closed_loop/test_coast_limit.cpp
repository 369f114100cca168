// Closed loop: a predicted hard-limit crossing that the old constant coast time missed. The
// upright leg, cpm-knee under the computed-torque controller, the hip's tracking limit widened
// to 25 deg (as a corridor would: the patient may lead), an 80 N m push on the hip towards
// extension from 4.9 s, released in the cycle of the first fault. The hip with the leg has
// J / b ~ 0.5 s of coast with its windings shorted, five times the constant brake_time_s of
// 0.1 s, so when the gravity-aware prediction says a cut would carry the hip past its extension
// limit (hard -105 deg), q + qd brake_time_s is still 3.5 deg inside it. The supervisor stops
// the hip with power from the measured state and holds it (category 2): its true angle (the
// plant's) stays inside the hard limit until standstill, every bridge on. The prediction's
// claim is checked against the plant with the leg rigid (knee and ankle clamped, the hip's
// windings shorted): it passes the limit. (In the closed loop a cut there does less: the knee
// gives way; figures in firmware/safety/README.md, "Hard limit".)
#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "sim/plant/plant.h"
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPushStart_s = 4.9;

Scenario push_hip_towards_extension(const std::vector<std::string>& injections = {}, const char* push = "hip:-80@4.9") {
  Scenario s;
  s.patient_torques = {push};
  s.injections = injections;
  s.release_after_s = 0.0;
  s.release = [](hal::PlantHardware& p) { p.set_external_torque(0, 0.0); };
  s.edit_board = [](BoardConfig& b) {
    // The push may lead the hip 25 deg off its reference (as a corridor would) before the
    // tracking error stops it; the computed-torque controller keeps knee and ankle stiff.
    b.limits.joints[0].tracking_error_max_rad = 25.0 * kDeg;
  };
  // Long enough after the fault for the cut hip to settle (it swings back towards hanging).
  s.observe_after_fault_s = 3.0;
  s.reset_after_s = 10.0;  // no reset: the hold (or the cut) is observed to its end
  return s;
}

bool has_fault(const FaultRun& r, FaultCode c) {
  for (const SessionFault& f : r.result.faults) {
    if (f.code == c) return true;
  }
  return false;
}

double true_hip_min(const FaultRun& r, double from_s) {
  double lo = INFINITY;
  for (const CycleTruth& c : r.truth) {
    if (c.t_s >= from_s) lo = std::fmin(lo, c.q_true_rad[0]);
  }
  return lo;
}

TEST(CoastLimit, ACrossingTheConstantCoastMissedIsStoppedWithPowerInsideTheLimit) {
  const FaultRun r = run_scenario(push_hip_towards_extension());
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  const SessionFault& first = r.result.faults.front();
  ASSERT_EQ(first.code, FaultCode::kHardLimitPredicted) << fault_name(first.code);
  ASSERT_EQ(first.joint, 0);
  double q = NAN, qd = NAN;
  for (const TelemetryRecord& t : r.result.telemetry) {
    if (std::fabs(t.t_s - first.t_s) < 1e-9) {
      q = t.q_rad[0];
      qd = t.qd_rad_s[0];
    }
  }
  ASSERT_TRUE(std::isfinite(q));
  const JointSafetyLimits& l = r.limits.joints[0];
  std::printf("[figures] fault 14 on the hip at %.3f s: %.2f deg, %.3f rad/s; predicted extreme %.2f deg; "
              "q + qd brake_time_s %.2f deg (hard %.1f)\n",
              first.t_s, q / kDeg, qd, first.value / kDeg, (q + qd * l.brake_time_s) / kDeg, l.hard_min_rad / kDeg);
  EXPECT_LT(qd, 0.0);
  EXPECT_LT(first.value, l.hard_min_rad);
  // The old prediction saw no crossing here, and the hip was still inside its soft limit.
  EXPECT_GT(q + qd * l.brake_time_s, l.hard_min_rad);
  EXPECT_GT(q, l.soft_min_rad);
  // Category 2: every bridge stays on from the fault through the hold (the observation ends
  // 3 s after the stop, with every drive off).
  for (const CycleTruth& c : r.truth) {
    if (c.t_s < first.t_s || c.t_s > first.t_s + 2.5) continue;
    for (std::size_t j = 0; j < 3; ++j) ASSERT_TRUE(c.bridge_on[j]) << "t = " << c.t_s << " joint " << j;
  }
  EXPECT_FALSE(has_fault(r, FaultCode::kHardLimit));
  EXPECT_FALSE(has_fault(r, FaultCode::kHoldMotion));
  // The true hip stays inside the hard limit to standstill (the hold, observed for 3 s).
  const double lo = true_hip_min(r, kPushStart_s);
  std::printf("[figures] stopped with power: true hip minimum %.2f deg (hard %.1f)\n", lo / kDeg,
              l.hard_min_rad / kDeg);
  expect_never_past_hard_limits(r);
  ASSERT_FALSE(r.truth.empty());
  const CycleTruth& last = r.truth.back();
  const CycleTruth& before = r.truth[r.truth.size() - 200];
  EXPECT_NEAR(last.q_true_rad[0], before.q_true_rad[0], 1e-3) << "at standstill at the end";
}

// What the prediction claims, checked against the plant: at the estimated state of the fault,
// the plant (the controller's model: the robot with the reference patient's leg) with the hip's
// windings shorted and knee and ankle clamped where they are (the prediction's assumption)
// carries the hip past its hard limit. In the closed loop a cut at that instant does less:
// the knee, whose torque cap cannot hold the shank rigid against the hip's deceleration, gives
// way, and the hip stops sooner (figure only).
TEST(CoastLimit, CutAtThatInstantTheRigidLegCoastsPastTheHardLimit) {
  const FaultRun reference = run_scenario(push_hip_towards_extension());
  ASSERT_FALSE(reference.result.faults.empty());
  const SessionFault& first = reference.result.faults.front();
  ASSERT_EQ(first.code, FaultCode::kHardLimitPredicted);
  sim::PlantState x;
  for (const TelemetryRecord& t : reference.result.telemetry) {
    if (std::fabs(t.t_s - first.t_s) < 1e-9) {
      for (int j = 0; j < 3; ++j) x.q_rad[j] = t.q_rad[static_cast<std::size_t>(j)];
      x.qd_rad_s[0] = t.qd_rad_s[0];
    }
  }
  const BoardConfig board = load_board_config(kBoard);
  const PatientProfile patient = reference_patient_profile();
  const sim::RobotParams model = controller_model(board, &patient);
  sim::PlantEnvironment env;
  env.has_end_stops = true;
  for (std::size_t k = 0; k < 3; ++k) {
    sim::EndStopParams& e = env.end_stops[k];
    e.present = k != 0;
    e.min_rad = e.max_rad = x.q_rad[static_cast<Eigen::Index>(k)];
    e.stiffness_Nm_rad = 2e5;
    e.damping_Nm_s_rad = 200.0;
  }
  sim::Plant plant(model, sim::PlantOptions{}, env);
  plant.reset(x);
  double lo = x.q_rad[0];
  while (plant.time_s() < 3.0) {
    plant.set_voltage(Vec3::Zero());  // shorted windings (the board's disabled_bridge: brake)
    plant.step();
    lo = std::fmin(lo, plant.state().q_rad[0]);
  }
  const JointSafetyLimits& l = reference.limits.joints[0];
  std::printf("[figures] the rigid leg cut at the fault's state: hip minimum %.2f deg (predicted %.2f, hard %.1f)\n",
              lo / kDeg, first.value / kDeg, l.hard_min_rad / kDeg);
  EXPECT_LT(lo, l.hard_min_rad);
  EXPECT_NEAR(lo, first.value, 0.02 * std::fabs(lo - x.q_rad[0]) + 0.3 * kDeg);

  char inj[64];
  std::snprintf(inj, sizeof inj, "drive-fault:hip@%.4f", first.t_s);
  const FaultRun cut = run_scenario(push_hip_towards_extension({inj}));
  ASSERT_FALSE(cut.result.faults.empty());
  EXPECT_EQ(cut.result.faults.front().code, FaultCode::kDriveFault) << fault_name(cut.result.faults.front().code);
  std::printf("[figures] the closed loop cut at %.3f s instead: true hip minimum %.2f deg\n", first.t_s,
              true_hip_min(cut, kPushStart_s) / kDeg);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
