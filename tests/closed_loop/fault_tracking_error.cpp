// Closed loop: the patient pushes the hip into flexion with 30 N m, more than the hip drive's
// 29 N m stall torque at 24 V: the thigh is carried up and, through the leg's coupling, the
// knee falls behind its reference: a tracking error, answered by a protective (controlled)
// stop, then FAULT holding every joint (stop category 2). (A push on the knee cannot show it with the patient's leg in the world:
// the knee's current limit, 15 A, is below its 20 A stall current, so a resisting knee trips
// over-current first, and the computed torque's integral takes up any push it can carry.)
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, TrackingErrorFromAPatientTorqueStepStopsWithinTwoCyclesAndLatches) {
  Scenario s;
  s.patient_torques = {"hip:30@1.0"};
  // The patient relaxes once the robot has stopped pushing.
  s.release = [](hal::PlantHardware& p) { p.set_external_torque(0, 0.0); };
  const FaultRun r = run_scenario(s);

  // The cause: the first cycle at which the true knee angle is further from the reference
  // than the limit (the reference and the truth are logged for the same cycles).
  const auto& tel = r.result.telemetry;
  ASSERT_EQ(tel.size(), r.truth.size());
  std::optional<double> t_cause;
  int joint = -1;
  for (std::size_t k = 0; k < tel.size() && !t_cause; ++k) {
    ASSERT_NEAR(tel[k].t_s, r.truth[k].t_s, 1e-12);
    if (tel[k].t_s < 1.0 - 1e-9) continue;  // before the step (and the exercise's own errors)
    for (std::size_t j = 0; j < 3 && !t_cause; ++j) {
      if (std::fabs(tel[k].q_ref_rad[j] - r.truth[k].q_true_rad[j]) > r.limits.joints[j].tracking_error_max_rad) {
        t_cause = tel[k].t_s;
        joint = static_cast<int>(j);
      }
    }
  }
  ASSERT_TRUE(t_cause.has_value()) << "the torque step never made the error exceed the limit";
  EXPECT_GT(*t_cause, 1.0);
  Expectation e{FaultCode::kTrackingError, joint, 2};
  e.controlled_stop = true;
  expect_fault_handled(r, e, t_cause);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
