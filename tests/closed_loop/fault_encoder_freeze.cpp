// Closed loop: an encoder whose count stops changing while the knee is being moved.
#include "tests/closed_loop/fault_support.h"

namespace llrr::firmware::fault_test {
namespace {

// A board without joint sensors: the back-EMF heuristic (firmware/safety/README.md) is what
// catches it. Such a board knows its pose from absolute encoders (or homing): here the sim
// board's robot alone through the plant without a world, whose counts are absolute.
TEST(ClosedLoopFault, FrozenEncoderIsCaughtWithinTwentyCyclesAndLatches) {
  Scenario s;
  s.injections = {"encoder-freeze:knee@1.0"};
  s.edit_board = [](BoardConfig& b) {
    b.limits.frozen_encoder_cycles = 20;  // the acceptance figure
    b.backend.plant.world.clear();
    b.joint_sensors.reset();
    b.encoders.absolute = true;
    b.commissioning = true;
  };
  s.release = [](hal::PlantHardware& p) { p.freeze_encoder(1, false); };
  const FaultRun r = run_scenario(s);
  // The joint was meant to be moving when the count froze (else there is nothing to detect).
  bool moving = false;
  for (const TelemetryRecord& t : r.result.telemetry) {
    if (std::fabs(t.t_s - 1.0) < 1e-9) moving = std::fabs(t.qd_ref_rad_s[1]) > r.limits.frozen_min_ref_speed_rad_s;
  }
  EXPECT_TRUE(moving);
  expect_fault_handled(r, Expectation{FaultCode::kEncoderFrozen, 1, 20});
}

// The shipped board, in its world: the joint sensor sees the knee move on while the motor's
// count stands, and the cross-check (fault 24) trips once the two differ by its tolerance,
// plus at most one sensor period (5 ms) for the sample that shows it and one cycle to record.
TEST(ClosedLoopFault, FrozenEncoderIsCaughtByTheJointSensorOnTheShippedBoard) {
  Scenario s;
  s.injections = {"encoder-freeze:knee@2.0"};  // mid-sweep
  s.release = [](hal::PlantHardware& p) { p.freeze_encoder(1, false); };
  double tolerance_rad = 0.0;
  s.edit_board = [&tolerance_rad](BoardConfig& b) {
    ASSERT_TRUE(b.joint_sensors.has_value());
    tolerance_rad = b.joint_sensors->tolerance_rad;
  };
  const FaultRun r = run_scenario(s);
  double qd_ref = 0.0;
  for (const TelemetryRecord& t : r.result.telemetry) {
    if (std::fabs(t.t_s - 2.0) < 1e-9) qd_ref = std::fabs(t.qd_ref_rad_s[1]);
  }
  ASSERT_GT(qd_ref, 0.1) << "the knee must be moving when its count freezes";
  const int cycles = static_cast<int>(std::ceil(tolerance_rad / qd_ref / r.period_s)) + 5 + 1;
  std::printf("[figures] frozen knee encoder at %.3f rad/s: bound %d cycles\n", qd_ref, cycles);
  // The motor counts stood while the joint sensor moved on: the motor encoder's failure, so
  // the knee is held with power on its joint sensor (category 2).
  Expectation e{FaultCode::kJointSensorMismatch, 1, cycles};
  e.controlled_stop = true;
  e.category = StopCategory::k2;
  e.diagnosis = ChannelDiagnosis::kMotorEncoderFrozen;
  expect_fault_handled(r, e);
}

}  // namespace
}  // namespace llrr::firmware::fault_test
