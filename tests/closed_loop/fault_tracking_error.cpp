// Closed loop: the patient resists the knee flexion with a 20 N m extension torque step
// (spasticity): a tracking error, answered by a protective (controlled) stop, then FAULT.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, TrackingErrorFromAPatientTorqueStepStopsWithinTwoCyclesAndLatches) {
  Scenario s;
  // A resistance the knee drive can fight within its current limit (~12 A of 15 A), but
  // not without falling behind: a larger step trips the current limit first (also a stop).
  s.patient_torques = {"knee:14@1.0"};
  // The patient relaxes once the robot has stopped pushing.
  s.release = [](hal::PlantHardware& p) { p.set_external_torque(1, 0.0); };
  const FaultRun r = run_scenario(s);

  // The cause: the first cycle at which the true knee angle is further from the reference
  // than the limit (the reference and the truth are logged for the same cycles).
  const auto& tel = r.result.telemetry;
  ASSERT_EQ(tel.size(), r.truth.size());
  const double max_e = r.limits.joints[1].tracking_error_max_rad;
  std::optional<double> t_cause;
  for (std::size_t k = 0; k < tel.size() && !t_cause; ++k) {
    ASSERT_NEAR(tel[k].t_s, r.truth[k].t_s, 1e-12);
    if (tel[k].t_s < 1.0 - 1e-9) continue;  // before the step (and the exercise's own errors)
    if (std::fabs(tel[k].q_ref_rad[1] - r.truth[k].q_true_rad[1]) > max_e) t_cause = tel[k].t_s;
  }
  ASSERT_TRUE(t_cause.has_value()) << "the torque step never made the error exceed the limit";
  EXPECT_GT(*t_cause, 1.0);
  Expectation e{FaultCode::kTrackingError, 1, 2};
  e.controlled_stop = true;
  expect_fault_handled(r, e, t_cause);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
