// Closed loop: a controlled stop at speed near a hard limit. A patient's push (25 N m, from
// 4.9 s, as cpm-knee extends the knee towards straight) speeds the knee towards its extension
// limit (soft 2 deg, hard 7 deg) until the tracking error (5 deg) stops the session from the
// measured state, at 2.35 rad/s of extension 11 deg short of straight; the push ends in the
// cycle of the latch. The nominal stop from there (0.25 s, travelling v T / 2 = 17 deg) ends
// 1 deg short of the 7 deg hard limit, but on its way the linear envelope q + qd brake_time_s
// (0.1 s) passes it: a knee cut there by another fault would have no room. The limit-aware stop brakes harder, ends inside the hard limit less its margin,
// and holds there with power: no cut, the TRUE knee angle (the plant's) never past the hard
// limit, the knee's bridge on until the reset. The same session with the stop planned
// nominally (BoardConfig::limit_aware_stop = false, the stop before it knew the limits) ends
// closer to the limit, its envelope past it: the check can fail.
#include "firmware/config/stop_bounds.h"
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

Scenario push_towards_extension(bool limit_aware) {
  Scenario s;
  s.patient_torques = {"knee:25@4.9"};
  s.release_after_s = 0.0;
  s.release = [](hal::PlantHardware& p) { p.set_external_torque(1, 0.0); };
  s.edit_board = [limit_aware](BoardConfig& b) { b.limit_aware_stop = limit_aware; };
  return s;
}

bool has_fault(const FaultRun& r, FaultCode c) {
  for (const SessionFault& f : r.result.faults) {
    if (f.code == c) return true;
  }
  return false;
}

double true_knee_max(const FaultRun& r) {
  double hi = -INFINITY;
  for (const CycleTruth& c : r.truth) hi = std::fmax(hi, c.q_true_rad[1]);
  return hi;
}

TEST(StopNearLimit, AFastStopTowardsTheHardLimitEndsInsideItAndHoldsWithPower) {
  const FaultRun r = run_scenario(push_towards_extension(true));
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  const SessionFault& first = r.result.faults.front();
  EXPECT_EQ(first.code, FaultCode::kTrackingError) << fault_name(first.code);
  EXPECT_EQ(first.joint, 1);
  // The stop began at speed: the estimate's speed at the fault, from the telemetry.
  double qd_at_fault = 0.0, q_at_fault = 0.0;
  for (const TelemetryRecord& t : r.result.telemetry) {
    if (std::fabs(t.t_s - first.t_s) < 1e-9) {
      qd_at_fault = t.qd_rad_s[1];
      q_at_fault = t.q_rad[1];
    }
  }
  const JointSafetyLimits& l = r.limits.joints[1];
  ::testing::Test::RecordProperty("knee_at_fault_deg", std::to_string(q_at_fault * 180 / M_PI));
  ::testing::Test::RecordProperty("knee_speed_at_fault_rad_s", std::to_string(qd_at_fault));
  std::printf("[figures] knee at the fault %.2f deg, %.3f rad/s; nominal travel %.2f deg to %.2f deg (hard %.1f)\n",
              q_at_fault * 180 / M_PI, qd_at_fault, qd_at_fault * 0.125 * 180 / M_PI,
              (q_at_fault + qd_at_fault * 0.125) * 180 / M_PI, l.hard_max_rad * 180 / M_PI);
  // Fast enough that along the nominal stop from there (the quartic over T = max(0.25 s,
  // 1.5 v / 20 rad/s^2): q = q0 + v T (s - s^3 + s^4 / 2), qd = v (1 - 3 s^2 + 2 s^3), s = t / T)
  // the supervisor's prediction q + qd brake_time_s passes the hard limit.
  const double T = std::fmax(0.25, 1.5 * std::fabs(qd_at_fault) / 20.0);
  double predicted = -INFINITY;
  for (double s = 0.0; s <= 1.0; s += 1e-4) {
    predicted = std::fmax(predicted, q_at_fault + qd_at_fault * T * (s - s * s * s + s * s * s * s / 2) +
                                         l.brake_time_s * qd_at_fault * (1 - 3 * s * s + 2 * s * s * s));
  }
  std::printf("[figures] nominal stop: predicted crossing up to %.2f deg\n", predicted * 180 / M_PI);
  ASSERT_GT(predicted, l.hard_max_rad);

  // The plan: where the stop's reference came to rest, and when.
  double ref_max = -INFINITY, t_rest = first.t_s;
  for (const TelemetryRecord& t : r.result.telemetry) {
    if (t.t_s < first.t_s) continue;
    ref_max = std::fmax(ref_max, t.q_ref_rad[1]);
    if (std::fabs(t.qd_ref_rad_s[1]) > 1e-9) t_rest = t.t_s;
  }
  std::printf("[figures] limit-aware stop: reference at rest %.3f s after the fault, at most %.2f deg\n",
              t_rest - first.t_s, ref_max * 180 / M_PI);
  EXPECT_LE(ref_max, l.hard_max_rad - kStopLimitMargin_rad);
  EXPECT_FALSE(has_fault(r, FaultCode::kHardLimitPredicted));
  EXPECT_FALSE(has_fault(r, FaultCode::kHardLimit));
  EXPECT_FALSE(has_fault(r, FaultCode::kHoldMotion));
  const double hi = true_knee_max(r);
  std::printf("[figures] true knee maximum %.3f deg, hard limit %.1f deg\n", hi * 180 / M_PI, l.hard_max_rad * 180 / M_PI);
  ::testing::Test::RecordProperty("true_knee_max_deg", std::to_string(hi * 180 / M_PI));
  expect_never_past_hard_limits(r);
  // Held with power: every bridge on from the fault to the reset (category 2, nothing cut).
  ASSERT_TRUE(r.reset_t_s.has_value());
  bool held = false;
  for (const CycleTruth& c : r.truth) {
    if (c.t_s < first.t_s || c.t_s >= *r.reset_t_s - 1e-9) continue;
    for (std::size_t j = 0; j < 3; ++j) EXPECT_TRUE(c.bridge_on[j]) << "t = " << c.t_s << " j " << j;
    held = held || c.state == SafetyState::kFault;
  }
  EXPECT_TRUE(held) << "the stop ended in a hold (FAULT, holding)";
}

// Planned nominally (the stop before it knew the limits) the same stop is not cut either: a
// predicted crossing (fault 14) is not raised in a stop, which is already the reaction it asks
// for (braking with power). What the limit-aware stop adds is the room: along the nominal path
// the envelope q + qd brake_time_s passes the hard limit (the first test), so a joint cut on the
// way by another fault would have none, and the true knee ends closer to its hard limit.
TEST(StopNearLimit, TheNominalStopFromTheSameSpeedIsNotCutButEndsCloserToTheLimit) {
  const FaultRun nominal = run_scenario(push_towards_extension(false));
  ASSERT_EQ(nominal.result.end, SessionEnd::kFault) << nominal.result.reason;
  ASSERT_FALSE(nominal.result.faults.empty());
  EXPECT_EQ(nominal.result.faults.front().code, FaultCode::kTrackingError);
  EXPECT_FALSE(has_fault(nominal, FaultCode::kHardLimitPredicted));
  EXPECT_FALSE(has_fault(nominal, FaultCode::kHardLimit));
  const FaultRun aware = run_scenario(push_towards_extension(true));
  std::printf("[figures] nominal stop: true knee maximum %.3f deg (limit-aware %.3f deg)\n",
              true_knee_max(nominal) * 180 / M_PI, true_knee_max(aware) * 180 / M_PI);
  EXPECT_GT(true_knee_max(nominal), true_knee_max(aware) + 2.0 * M_PI / 180);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
