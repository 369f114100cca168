// Closed loop: a patient pushing the knee into hyperextension as the exercise brings it back to
// full extension takes it past its soft limit: a controlled stop, then FAULT holding every
// joint (stop category 2); the firmware
// never drives it past the hard limit. The push (15 N m from 5.0 s, the knee ~14 deg flexed
// and extending) must beat the patient's own passive resistance near extension and the
// computed torque's stiffness with the leg in its model (12 N m deflects the knee 1.98 deg, short
// of the 2 deg soft limit) without tripping the 5 deg tracking-error limit on the way; the
// scenario releases it 30 ms after the latch (a push that goes on moving a held joint is cut
// by the standstill monitor: tests/closed_loop/fault_reactions.cpp).
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

TEST(ClosedLoopFault, SoftLimitBreachStopsWithinTwoCyclesNeverPassesTheHardLimitAndLatches) {
  Scenario s;
  s.patient_torques = {"knee:15@5.0"};
  // The push has to deflect the knee: computed torque's outer integral would take up a
  // constant push within a second and hold the knee on its reference.
  s.edit_board = [](BoardConfig& b) { b.controller.computed_torque.ki_1_s3 = {0.0, 0.0, 0.0}; };
  s.release = [](hal::PlantHardware& p) { p.set_external_torque(1, 0.0); };
  const FaultRun r = run_scenario(s);

  // The cause: the first cycle at which the true knee angle is beyond the soft limit.
  const JointSafetyLimits& l = r.limits.joints[1];
  std::optional<double> t_cause;
  for (const CycleTruth& c : r.truth) {
    const double q = c.q_true_rad[1];
    if (!t_cause && (q > l.soft_max_rad || q < l.soft_min_rad)) t_cause = c.t_s;
  }
  ASSERT_TRUE(t_cause.has_value()) << "the patient never pushed the knee past its soft limit; the session: "
                                   << session_end_name(r.result.end) << " " << r.result.reason;
  Expectation e{FaultCode::kSoftLimit, 1, 2};
  e.controlled_stop = true;
  expect_fault_handled(r, e, t_cause);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
