// Closed loop: over-current (fault 20), once from a forced sensor reading and once from a real
// current: the knee blocked by a clamp while cpm-knee asks it to flex.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "firmware/control/output_stage.h"
#include "tests/closed_loop/fault_support.h"
#include "tests/closed_loop/world_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, OvercurrentIsCaughtWithinTwoCyclesAndLatches) {
  Scenario s;
  s.injections = {"overcurrent:ankle@1.0"};
  s.early_reset_after_s = 0.01;  // still reading over the limit: refused
  s.release = [](hal::PlantHardware& p) { p.force_current_reading(2, std::nan("")); };
  const FaultRun r = run_scenario(s);
  Expectation e{FaultCode::kOvercurrent, 2, 2};
  e.reset_blocked_while_present = true;
  expect_fault_handled(r, e);
}

// The nominal world with the knee clamped within +-1 deg of its start (end stops at -1 and
// +1 deg, 3000 N m/rad: tests/closed_loop/test_homing.cpp's clamp): cpm-knee's reference
// flexes away from it and the controller pushes into the clamp with the joint at rest, so the
// winding current is the torque's, i = U / R at standstill, up to the stall current
// supply_V / R = 24 / 1.2 = 20 A.
std::string clamped_knee_world() {
  return world_test::derived_world(
      "nominal", "clamped_knee",
      {{"  knee:  {min_deg", "  knee:  {min_deg: -1, max_deg: 1, stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}"}});
}

constexpr std::size_t kKnee = 1;
constexpr double kKneeCurrentMax_A = 15.0;  // boards/sim/board.yaml, limits.knee.current_max_A
constexpr double kKneeTorqueCap_Nm = 21.6;  // limits.knee.torque_max_Nm
constexpr double kKgKm_Nm_A = 19 * 0.08;    // boards/sim/robot.yaml: gear_ratio x torque_constant
constexpr double kResolution_A = 0.01;      // current_sensor.resolution_A

double peak_true_current_A(const FaultRun& r, std::size_t j) {
  double peak = 0.0;
  for (const CycleTruth& c : r.truth) peak = std::max(peak, std::fabs(c.i_true_A[j]));
  return peak;
}

// With the shipped torque cap the current can never reach current_max_A: the cap's current is
// 21.6 / 1.52 = 14.21 A, below the 15 A limit (the loader refuses a cap above the torque of
// current_max_A), and the output stage bounds the next cycle's current by it. A blocked knee
// is then stopped by its tracking error (fault 13) instead, and the over-current detector is
// never reached: the caps protect first.
TEST(ClosedLoopFault, ShippedTorqueCapKeepsABlockedKneeBelowItsCurrentLimit) {
  for (const char* controller : {"computed-torque", "pid"}) {
    SCOPED_TRACE(controller);
    Scenario s;
    s.world = clamped_knee_world();
    s.controller = controller;
    const FaultRun r = run_scenario(s);
    ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
    ASSERT_FALSE(r.result.faults.empty());
    EXPECT_EQ(r.result.faults.front().code, FaultCode::kTrackingError) << fault_name(r.result.faults.front().code);
    EXPECT_EQ(r.result.faults.front().joint, 1);
    for (const SessionFault& f : r.result.faults) EXPECT_NE(f.code, FaultCode::kOvercurrent);
    ASSERT_NEAR(r.limits.joints[kKnee].current_max_A, kKneeCurrentMax_A, 1e-12);
    const double cap_A = kKneeTorqueCap_Nm / kKgKm_Nm_A;
    const double peak_A = peak_true_current_A(r, kKnee);
    std::printf("[figures] %s, shipped cap: knee peak true current %.3f A (cap's current %.3f A, limit %.1f A), "
                "first fault %s at %.3f s\n",
                controller, peak_A, cap_A, kKneeCurrentMax_A, fault_name(r.result.faults.front().code),
                r.result.faults.front().t_s);
    // The cap's window assumes a constant back-EMF over the cycle; the knee bouncing in its
    // clamp changes it, so the peak may pass the cap's current by a little, never the limit.
    EXPECT_LT(peak_A, kKneeCurrentMax_A);
    EXPECT_GT(peak_A, cap_A - 0.5) << "the controller did push into the clamp up to its cap";
  }
}

// The test board: the sim board without the knee's torque cap (a cap is optional; absent, the
// controller may ask up to the supply). That is the case the detector exists for: whatever
// limits the current upstream (a cap, a controller, a drive's own loop) has failed or is not
// there, and the current the drive measures really exceeds current_max_A. The detector reads
// the same measured current either way; only the physics upstream differs. The drive's own
// trip (backend.plant.drive_trip_current_A, 24 A) is above the 20 A stall current, so the
// firmware's detector is the only one that can act.
TEST(ClosedLoopFault, ABlockedKneeWithoutItsTorqueCapTripsOverCurrentFromTheRealCurrent) {
  Scenario s;
  s.world = clamped_knee_world();
  s.controller = "computed-torque";
  s.edit_board = [](BoardConfig& b) { b.controller.caps.torque_max_Nm[kKnee] = OutputCaps::kNone; };
  // The condition ends by itself: the knee's bridge opens and its current decays. Observe
  // long enough for the limb to come to rest with every drive off after the reset.
  s.observe_after_fault_s = 20.0;
  const FaultRun r = run_scenario(s);
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  ASSERT_NEAR(r.limits.joints[kKnee].current_max_A, kKneeCurrentMax_A, 1e-12);

  // When the true current passed the limit: the first cycle whose reading may exceed it and
  // the first whose reading must (the sensor's resolution either side). Documented latency 0:
  // the fault is recorded in a cycle between the two, at the latest in the second.
  std::optional<double> t_may_be_over, t_surely_over;
  for (const CycleTruth& c : r.truth) {
    const double i = std::fabs(c.i_true_A[kKnee]);
    if (!t_may_be_over && i > kKneeCurrentMax_A - kResolution_A) t_may_be_over = c.t_s;
    if (!t_surely_over && i > kKneeCurrentMax_A + kResolution_A) t_surely_over = c.t_s;
  }
  ASSERT_TRUE(t_surely_over.has_value()) << "the blocked knee's current never passed the limit";
  ASSERT_TRUE(t_may_be_over.has_value());
  const SessionFault& f = r.result.faults.front();
  std::printf("[figures] no knee cap: true current passed %.1f A at %.3f s (surely read over at %.3f s), fault %s "
              "at %.3f s, value %.2f A, peak true %.2f A\n",
              kKneeCurrentMax_A, *t_may_be_over, *t_surely_over, fault_name(f.code), f.t_s, f.value,
              peak_true_current_A(r, kKnee));
  EXPECT_GT(std::fabs(f.value), kKneeCurrentMax_A) << "the value recorded is the measured current";

  // Code, joint, latency (above), the reaction by the table's category (0) and scope (faulty
  // joint: the knee cut at once, hip and ankle stop and hold), latch and reset, every true
  // angle inside the hard limits over the whole session.
  Expectation e{FaultCode::kOvercurrent, 1,
                static_cast<int>(std::lround((*t_surely_over - *t_may_be_over) / r.period_s))};
  expect_fault_handled(r, e, t_may_be_over);
  EXPECT_EQ(stop_category(FaultCode::kOvercurrent), StopCategory::k0);
  EXPECT_EQ(fault_scope(FaultCode::kOvercurrent), FaultScope::kFaultyJoint);

  // The knee's current decays once its bridge opens: nothing is left over the limit.
  const CycleTruth& last = r.truth.back();
  EXPECT_LT(std::fabs(last.i_true_A[kKnee]), 0.01 * kKneeCurrentMax_A);
  // Observed until every joint stands still (the plant's standstill: every joint below
  // 0.01 rad/s for the last 0.5 s), the truth's margins to the hard limits all positive.
  ASSERT_TRUE(r.result.truth.has_value());
  EXPECT_TRUE(r.result.truth->standstill_reached) << "still moving at the end of the observation";
  ASSERT_TRUE(r.result.truth->min_margin_to_hard_limit_deg.has_value());
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_GT((*r.result.truth->min_margin_to_hard_limit_deg)[j], 0.0) << hal::kJointNames[j];
  }
  std::printf("[figures] standstill at %.3f s, hard-limit margins %.2f / %.2f / %.2f deg\n",
              r.result.truth->standstill_at_s, (*r.result.truth->min_margin_to_hard_limit_deg)[0],
              (*r.result.truth->min_margin_to_hard_limit_deg)[1], (*r.result.truth->min_margin_to_hard_limit_deg)[2]);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
