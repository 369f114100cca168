// One test per supervised fault: detection latency in cycles, the verdict (output blocked,
// drives disabled or a controlled stop), the record (code, joint, time, value), latching
// with the condition gone, and reset refused while the condition persists.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "firmware/safety/command_gate.h"
#include "firmware/safety/supervisor.h"
#include "tests/safety/plant_rig.h"
#include "tests/safety/synthetic_world.h"

namespace llrr::firmware {
namespace {

using test::kCountsPerRad;
using test::kPeriod_ns;
using test::SyntheticWorld;

// Immediate disable (stop category 0): this very verdict blocks the output and drops the
// enable bits of every joint (scope all), or of the faulty joint only while the others stay
// powered on their way to a hold (scope joint).
void expect_immediate_disable(const SupervisorVerdict& v, FaultCode code) {
  EXPECT_TRUE(v.new_fault);
  EXPECT_EQ(v.fault, code) << fault_name(v.fault);
  EXPECT_EQ(stop_category(code), StopCategory::k0) << fault_name(code);
  if (fault_scope(code) == FaultScope::kAllJoints || v.fault_joint < 0) {
    EXPECT_FALSE(v.output_allowed);
    EXPECT_FALSE(v.drives_enabled);
    EXPECT_FALSE(v.begin_controlled_stop);
    EXPECT_EQ(v.state, SafetyState::kFault);
    return;
  }
  const auto faulty = static_cast<std::size_t>(v.fault_joint);
  ControlOutput out;
  out.voltage_V << 6.0, -6.0, 6.0;
  const hal::Command cmd = make_command(v, out, 24.0);
  for (std::size_t j = 0; j < 3; ++j) {
    if (j == faulty) {
      EXPECT_FALSE(v.joint_enabled[j]) << j;
      EXPECT_FALSE(cmd.joints[j].enable) << j;
      EXPECT_EQ(cmd.joints[j].duty, 0.0f) << j;
    } else {
      EXPECT_TRUE(cmd.joints[j].enable) << j << ": the other joints stay powered";
    }
  }
  EXPECT_TRUE(v.state == SafetyState::kStopping || v.state == SafetyState::kFault) << safety_state_name(v.state);
}

void expect_controlled_stop(const SupervisorVerdict& v, FaultCode code) {
  EXPECT_TRUE(v.new_fault);
  EXPECT_EQ(v.fault, code) << fault_name(v.fault);
  EXPECT_TRUE(v.begin_controlled_stop);
  EXPECT_TRUE(v.drives_enabled);
  EXPECT_TRUE(v.output_allowed);  // the soft-stop reference must reach the drives
  EXPECT_EQ(v.state, SafetyState::kStopping);
}

// The fault stays latched for `cycles` (after a controlled stop in progress is over) with no
// new fault: the drives off, or, in a FAULT that holds, exactly the joints not cut powered.
void expect_latched(SyntheticWorld& w, int cycles) {
  const int stop_cycles = static_cast<int>(std::lround(w.limits.stop_time_s / test::kPeriod_s)) + 1;
  for (int i = 0; i <= stop_cycles && w.sup.state() == SafetyState::kStopping; ++i) {
    ASSERT_FALSE(w.step().new_fault) << "stop cycle " << i;
  }
  for (int i = 0; i < cycles; ++i) {
    const SupervisorVerdict v = w.step();
    ASSERT_EQ(v.state, SafetyState::kFault) << "cycle " << i;
    ASSERT_FALSE(v.new_fault) << "cycle " << i;
    if (w.sup.holding()) {
      ASSERT_TRUE(v.output_allowed);
      for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(v.joint_enabled[j], (w.sup.cut_joints() & (1u << j)) == 0) << j;
    } else {
      ASSERT_FALSE(v.drives_enabled);
      ASSERT_FALSE(v.output_allowed);
    }
  }
  EXPECT_TRUE(w.sup.latched());
  EXPECT_FALSE(w.sup.request_enable());
  EXPECT_FALSE(w.sup.request_run());
}

TEST(SupervisorFault, EncoderJumpDisablesAtOnceAndLatches) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.qd_rad_s << 0.0, 0.5, 0.0;
  w.steps(10);
  ASSERT_FALSE(w.sup.latched());
  const double jump_rad = 0.08;  // above the 0.05 rad per-sample plausibility limit
  w.count_offset[1] = static_cast<std::int32_t>(std::lround(jump_rad * kCountsPerRad));
  const SupervisorVerdict v = w.step();
  expect_immediate_disable(v, FaultCode::kEncoderJump);
  const FaultRecord r = w.sup.first_fault();
  EXPECT_EQ(r.code, FaultCode::kEncoderJump);
  EXPECT_EQ(r.joint, 1);
  EXPECT_EQ(r.t_ns, w.now_ns);
  // The recorded step is the glitch plus one cycle of real motion.
  EXPECT_NEAR(r.value, jump_rad + 0.5e-3, 2.0 / kCountsPerRad);

  w.qd_rad_s.setZero();
  expect_latched(w, 100);
  EXPECT_TRUE(w.sup.reset());  // a jump is an event: nothing persists
  EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
  EXPECT_FALSE(w.sup.latched());
}

TEST(SupervisorFault, EncoderStepBelowTheLimitAndCountWrapAreNotJumps) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.count_offset[0] = static_cast<std::int32_t>(std::lround(0.045 * kCountsPerRad));
  w.step();
  EXPECT_FALSE(w.sup.latched());
  // Counts that wrap past INT32_MAX while the joint moves are a small step, not a jump.
  SyntheticWorld w2;
  w2.count_offset[2] = std::numeric_limits<std::int32_t>::max() - 200;
  ASSERT_TRUE(w2.run());
  w2.qd_rad_s << 0.0, 0.0, 1.0;  // ~194 counts per cycle: wraps within 2 cycles
  for (int i = 0; i < 20; ++i) ASSERT_FALSE(w2.step().new_fault) << i;
  EXPECT_LT(w2.fb.joints[2].encoder_counts, 0);  // it did wrap
}

// The frozen-encoder cases run against the plant (plant_rig.h): the back-EMF cross-check is
// only worth something against a motor it does not model exactly.

TEST(SupervisorFault, FrozenEncoderDetectedWithin20CyclesWhileTheJointMoves) {
  test::PlantRig rig;
  ASSERT_TRUE(rig.run());
  rig.move[1] = true;
  rig.qd_target_rad_s << 0.0, -0.5, 0.0;  // |qd_ref| = 0.5 > 0.05 rad/s
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(rig.step().new_fault) << k;
  rig.plant().freeze_encoder(1, true);  // the knee goes on moving, its counts do not
  rig.mark_window(1);
  const double q0 = rig.truth().q_rad[1];
  std::vector<double> travel;
  const int n = rig.cycles_until_fault(100, [&](int) { travel.push_back(rig.truth().q_rad[1] - q0); });
  ASSERT_GT(n, 0);
  // The first frozen sample starts the window; the 20th unchanged one after it decides, and
  // by then the knee has truly moved well beyond the 5 mrad the back-EMF must show.
  EXPECT_EQ(n, rig.limits.frozen_encoder_cycles);
  ASSERT_GT(std::fabs(travel[static_cast<std::size_t>(n - 1)]),
            rig.limits.frozen_min_motion_rad + rig.frozen_travel_bound_rad(1, n));
  const FaultRecord f = rig.sup.first_fault();
  EXPECT_EQ(f.code, FaultCode::kEncoderFrozen);
  EXPECT_EQ(f.joint, 1);
  // The recorded value is the travel the back-EMF saw: the plant's own, within the bound.
  EXPECT_NEAR(f.value, travel[static_cast<std::size_t>(n - 1)], rig.frozen_travel_bound_rad(1, n));
  expect_immediate_disable(rig.verdict, FaultCode::kEncoderFrozen);
}

TEST(SupervisorFault, SlowlyMovingFrozenJointIsFlaggedOnceItHasTravelledTheThreshold) {
  test::PlantRig rig;
  ASSERT_TRUE(rig.run());
  rig.move[1] = true;
  rig.qd_target_rad_s << 0.0, -0.1, 0.0;
  for (int k = 0; k < 300; ++k) ASSERT_FALSE(rig.step().new_fault) << k;
  rig.plant().freeze_encoder(1, true);
  rig.mark_window(1);
  const double q0 = rig.truth().q_rad[1];
  std::vector<double> travel;
  const int n = rig.cycles_until_fault(1000, [&](int) { travel.push_back(rig.truth().q_rad[1] - q0); });
  ASSERT_GT(n, 0);
  // Expected from the truth: the first cycle whose travel is beyond 5 mrad (allowing the
  // estimate's bound either way), not before the 20th unchanged sample.
  const double thr = rig.limits.frozen_min_motion_rad;
  const double bound = rig.frozen_travel_bound_rad(1, n);
  int earliest = -1, latest = -1;
  for (std::size_t k = 0; k < travel.size(); ++k) {
    if (earliest < 0 && std::fabs(travel[k]) > thr - bound) earliest = static_cast<int>(k) + 1;
    if (latest < 0 && std::fabs(travel[k]) > thr + bound) latest = static_cast<int>(k) + 1;
  }
  ASSERT_GT(earliest, rig.limits.frozen_encoder_cycles) << "the joint should be slow enough for the motion to decide";
  EXPECT_GE(n, earliest);
  if (latest > 0) {
    EXPECT_LE(n, latest);
  }
  EXPECT_EQ(rig.sup.first_fault().code, FaultCode::kEncoderFrozen);
  EXPECT_EQ(rig.sup.first_fault().joint, 1);
}

TEST(SupervisorFault, FrozenEncoderNotFlaggedWhenTheJointShouldRestMovesSlowlyOrIsHeld) {
  {
    // Reference slower than frozen_min_ref_speed: unchanged counts are expected.
    test::PlantRig rig;
    ASSERT_TRUE(rig.run());
    rig.move[1] = true;
    rig.qd_target_rad_s << 0.0, -0.04, 0.0;
    rig.plant().freeze_encoder(1, true);
    for (int i = 0; i < 500; ++i) ASSERT_FALSE(rig.step().new_fault) << i;
  }
  {
    // Slow true motion just above the threshold changes the counts less than once a cycle
    // (0.06 rad/s is ~0.74 counts/ms); that is not a frozen encoder.
    test::PlantRig rig;
    ASSERT_TRUE(rig.run());
    rig.move[1] = true;
    rig.qd_target_rad_s << 0.0, -0.06, 0.0;
    const double q0 = rig.truth().q_rad[1];
    for (int i = 0; i < 2000; ++i) ASSERT_FALSE(rig.step().new_fault) << i;
    EXPECT_LT(rig.truth().q_rad[1] - q0, -0.05) << "it did move";
  }
  {
    // The knee held still (static friction and the patient's torque against the motor's)
    // against a reference that moves: its counts stand because it stands.
    test::PlantRig rig;
    ASSERT_TRUE(rig.run());
    const MotorModel m = rig.motor(1);
    const double torque_per_A = rig.board().robot.drives[1].torque_constant_Nm_A * m.gear_ratio;
    rig.qd_target_rad_s << 0.0, 0.4, 0.0;
    const std::int32_t counts = rig.fb.joints[1].encoder_counts;
    double i_prev = 0.0;
    for (int k = 1; k <= 500; ++k) {
      const double i = std::fmin(8.0, 0.1 * k);
      rig.voltage_V[1] = m.resistance_Ohm * 0.5 * (i + i_prev) + m.inductance_H * (i - i_prev) / 1e-3;
      rig.plant().set_external_torque(1, -torque_per_A * 0.5 * (i + i_prev));
      ASSERT_FALSE(rig.step().new_fault) << k;
      i_prev = i;
    }
    EXPECT_EQ(rig.fb.joints[1].encoder_counts, counts) << "the counts stood the whole time";
  }
}

TEST(SupervisorFault, StaleFeedbackDetectedAfterTheTimeout) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  const hal::TimeNs last_ns = w.now_ns;
  w.dropped[2] = true;
  const int n = w.cycles_until_fault(100);
  ASSERT_GT(n, 0);
  // First cycle at which now - last sample exceeds the 3 ms timeout.
  const hal::TimeNs expected_ns = last_ns + w.limits.stale_timeout_ns + kPeriod_ns;
  EXPECT_EQ(w.now_ns, expected_ns);
  expect_immediate_disable(w.verdict, FaultCode::kStaleFeedback);
  EXPECT_EQ(w.sup.first_fault().joint, 2);
  // Reset is refused while the drive stays silent, accepted once it talks again.
  EXPECT_FALSE(w.sup.reset());
  w.dropped[2] = false;
  expect_latched(w, 5);
  EXPECT_TRUE(w.sup.reset());
}

TEST(SupervisorFault, DriveFaultBitDisablesAtOnce) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.drive_faults[1] = hal::drive_fault::kOvertemperature;
  const SupervisorVerdict v = w.step();
  expect_immediate_disable(v, FaultCode::kDriveFault);
  EXPECT_EQ(w.sup.first_fault().joint, 1);
  EXPECT_EQ(w.sup.first_fault().value, static_cast<double>(hal::drive_fault::kOvertemperature));
  expect_latched(w, 50);
  // The drive keeps its sticky bits until re-enabled, so reset must not wait for them; the
  // enable sequence is where they are checked again (here the rising enable clears them).
  ASSERT_NE(w.drive_faults[1], 0);
  EXPECT_TRUE(w.sup.reset());
  EXPECT_TRUE(w.enable());
}

TEST(SupervisorFault, DriveThatDropsItsEnableIsADriveFault) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.drive_refuses_enable[0] = true;
  w.drive_enabled[0] = false;  // e.g. the drive reset itself
  const SupervisorVerdict v = w.step();
  expect_immediate_disable(v, FaultCode::kDriveFault);
  EXPECT_EQ(w.sup.first_fault().joint, 0);
}

TEST(SupervisorFault, PersistentDriveFaultMakesTheEnableSequenceTimeOut) {
  SyntheticWorld w;
  w.drive_refuses_enable[2] = true;
  w.step();
  ASSERT_TRUE(w.sup.request_enable());
  const hal::TimeNs requested_ns = w.now_ns;
  const int n = w.cycles_until_fault(1000);
  ASSERT_GT(n, 0);
  // The sequence starts at the first update after the request and gives up once more than
  // enable_timeout has passed.
  EXPECT_EQ(w.now_ns, requested_ns + kPeriod_ns + w.limits.enable_timeout_ns + kPeriod_ns);
  expect_immediate_disable(w.verdict, FaultCode::kDriveEnableTimeout);
  EXPECT_EQ(w.sup.first_fault().joint, 2);
}

TEST(SupervisorFault, OvercurrentDisablesAtOnceAndBlocksResetWhilePresent) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.current_A[0] = 9.5f;  // near, not above the 10 A limit: an advisory only
  EXPECT_FALSE(w.step().new_fault);
  EXPECT_NE(w.sup.advisories() & advisory::kCurrentNearLimit, 0u);
  w.current_A[0] = -10.5f;
  const SupervisorVerdict v = w.step();
  expect_immediate_disable(v, FaultCode::kOvercurrent);
  EXPECT_EQ(w.sup.first_fault().joint, 0);
  EXPECT_FLOAT_EQ(static_cast<float>(w.sup.first_fault().value), -10.5f);
  w.step();
  EXPECT_FALSE(w.sup.reset());
  w.current_A[0] = 0.0f;
  expect_latched(w, 20);
  EXPECT_TRUE(w.sup.reset());
}

TEST(SupervisorFault, NanCurrentIsAnOvercurrent) {
  SyntheticWorld w;
  w.motor_physics = false;  // else the scripted voltage R * NaN would be non-finite too
  ASSERT_TRUE(w.run());
  w.current_A[2] = std::numeric_limits<float>::quiet_NaN();
  expect_immediate_disable(w.step(), FaultCode::kOvercurrent);
}

TEST(SupervisorFault, SoftLimitStartsAControlledStopThenLatchesFault) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  const double v_rad_s = 0.5;
  w.qd_rad_s << 0.0, v_rad_s, 0.0;
  const double q0 = w.q_rad[1];
  const int n = w.cycles_until_fault(5000);
  ASSERT_GT(n, 0);
  // First cycle beyond soft_max (each step moves v * 1 ms).
  const int expected = static_cast<int>(std::floor((w.limits.joints[1].soft_max_rad - q0) /
                                                   (v_rad_s * test::kPeriod_s))) + 1;
  EXPECT_NEAR(n, expected, 1);  // rounding of the accumulated position
  EXPECT_GT(w.q_rad[1], w.limits.joints[1].soft_max_rad);
  expect_controlled_stop(w.verdict, FaultCode::kSoftLimit);
  EXPECT_FALSE(w.verdict.stop_from_measured);
  EXPECT_TRUE(w.sup.latched());
  EXPECT_EQ(w.sup.first_fault().joint, 1);

  // The soft stop brings the joint to rest; the stop ends at stop_time_s, then FAULT.
  w.qd_rad_s.setZero();
  const int stop_cycles = static_cast<int>(std::lround(w.limits.stop_time_s / test::kPeriod_s));
  for (int i = 1; i < stop_cycles; ++i) {
    const SupervisorVerdict v = w.step();
    ASSERT_EQ(v.state, SafetyState::kStopping) << i;
    ASSERT_FALSE(v.begin_controlled_stop) << "begins once only";
    ASSERT_TRUE(v.drives_enabled);
    ASSERT_FALSE(v.new_fault) << "still beyond the soft limit, but recorded once";
  }
  EXPECT_FALSE(w.sup.reset()) << "reset only from FAULT";
  // Stop category 2: the stop ends in a FAULT that holds every joint with power.
  const SupervisorVerdict end = w.step();
  EXPECT_EQ(end.state, SafetyState::kFault);
  EXPECT_TRUE(end.drives_enabled);
  EXPECT_TRUE(end.output_allowed);
  EXPECT_TRUE(w.sup.holding());
  EXPECT_EQ(w.sup.cut_joints(), 0u);
  expect_latched(w, 20);
  EXPECT_TRUE(w.sup.reset());
  // Still outside the soft limit: enabling is refused until the limb is moved back.
  w.step();
  EXPECT_FALSE(w.sup.request_enable());
  w.q_rad[1] = 0.5;
  w.step();
  EXPECT_TRUE(w.sup.request_enable());
}

TEST(SupervisorFault, ControlledStopEndsEarlyWhenTheSoftStopHasFinished) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  // The estimate (not the counts, which would be a jump) says the hip is beyond soft_max.
  w.estimate_is_truth = false;
  w.estimate.q_rad << 1.01, 0.0, 0.0;
  w.reference_is_truth = false;
  w.reference.q_rad = w.estimate.q_rad;
  expect_controlled_stop(w.step(), FaultCode::kSoftLimit);
  w.stop_finished = true;
  EXPECT_EQ(w.step().state, SafetyState::kFault);
}

// A predicted hard-limit crossing (fault 14) is a stop with power from the measured state,
// then a hold (category 2): cutting is what would carry the joint past the limit.
void expect_stop_with_power_from_measured(const SupervisorVerdict& v, std::size_t joint) {
  expect_controlled_stop(v, FaultCode::kHardLimitPredicted);
  EXPECT_EQ(stop_category(FaultCode::kHardLimitPredicted), StopCategory::k2);
  EXPECT_TRUE(v.stop_from_measured);
  EXPECT_EQ(v.fault_joint, static_cast<std::int8_t>(joint));
  for (std::size_t j = 0; j < 3; ++j) EXPECT_TRUE(v.joint_enabled[j]) << j << ": nothing is cut";
}

TEST(SupervisorFault, PredictedHardLimitBreachStopsWithPowerBeforeTheLimit) {
  // No model configured (JointGeometry::coast_model absent): the linear q + qd * brake_time_s.
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  // Fast enough that where the joint would coast to, q + qd * brake_time, passes the hard
  // limit before the soft limit is even reached.
  const double v_rad_s = 2.9;  // below the 3 rad/s velocity limit
  w.qd_rad_s << v_rad_s, 0.0, 0.0;
  const JointSafetyLimits& l = w.limits.joints[0];
  const int n = w.cycles_until_fault(2000);
  ASSERT_GT(n, 0);
  expect_stop_with_power_from_measured(w.verdict, 0);
  // The first cycle where the prediction passes hard_max, not a cycle later.
  EXPECT_GT(w.q_rad[0] + v_rad_s * l.brake_time_s, l.hard_max_rad);
  EXPECT_LE(w.q_rad[0] - v_rad_s * test::kPeriod_s + v_rad_s * l.brake_time_s,
            l.hard_max_rad + 1e-9);
  EXPECT_LT(w.q_rad[0], l.soft_max_rad);
  EXPECT_NEAR(w.sup.first_fault().value, w.q_rad[0] + v_rad_s * l.brake_time_s, 1e-9);
  // The stop obeyed (the world comes to rest): it ends in a hold with every joint powered.
  w.qd_rad_s.setZero();
  w.stop_finished = true;
  EXPECT_FALSE(w.step().new_fault);
  EXPECT_TRUE(w.sup.holding());
  EXPECT_EQ(w.sup.cut_joints(), 0u);
}

TEST(SupervisorFault, WithAModelThePredictionIsTheCoastOfTheCutJoint) {
  // The controller's model without gravity and Coulomb friction: a cut joint coasts to
  // q + qd J / b, J its inertia (from the kinetic energy at unit speed, plus the rotor's
  // Kg^2 Im), b = Kg^2 Km Ke / R + the viscous friction (shorted windings).
  sim::RobotParams p;
  p.gravity_m_s2 = {0.0, 0.0};
  for (auto& d : p.drives) d.coulomb_friction_Nm = d.static_friction_Nm = 0.0;
  SyntheticWorld w;
  JointGeometry g = test::test_geometry();
  g.coast_model = p;
  ASSERT_TRUE(w.sup.configure(w.limits, g));
  ASSERT_TRUE(w.run());
  const double v_rad_s = 2.9;
  w.qd_rad_s << v_rad_s, 0.0, 0.0;
  const sim::RigidModel m(p);
  const sim::DriveParams& d = p.drives[0];
  const double J = 2.0 * m.kinetic_energy_J(w.q_rad, Vec3(1.0, 0.0, 0.0)) + d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
  const double b = d.gear_ratio * d.gear_ratio * d.torque_constant_Nm_A * d.back_emf_V_s / d.resistance_Ohm +
                   d.viscous_friction_Nm_s;
  const double reach = v_rad_s * J / b;
  const JointSafetyLimits& l = w.limits.joints[0];
  ASSERT_GT(reach, 2.0 * l.brake_time_s * v_rad_s) << "the linear envelope would trip later";
  ASSERT_GT(w.cycles_until_fault(2000), 0);
  expect_stop_with_power_from_measured(w.verdict, 0);
  EXPECT_GT(w.q_rad[0] + reach, l.hard_max_rad);
  EXPECT_LE(w.q_rad[0] - v_rad_s * test::kPeriod_s + reach, l.hard_max_rad + 1e-6);
  EXPECT_NEAR(w.sup.first_fault().value, w.q_rad[0] + reach, 1e-6);
}

TEST(SupervisorFault, AControlledStopThatFailsIsCutAtTheHardLimit) {
  SafetyLimits limits;
  limits.stop_time_s = 10.0;  // the stop is still going on at the hard limit
  SyntheticWorld w(limits);
  ASSERT_TRUE(w.run());
  const double v_rad_s = 0.5;
  w.qd_rad_s << 0.0, 0.0, v_rad_s;
  ASSERT_GT(w.cycles_until_fault(5000), 0);
  expect_controlled_stop(w.verdict, FaultCode::kSoftLimit);
  // The joint keeps going (the stop is not obeyed). The stop is already the reaction a
  // predicted crossing asks for (braking with power), so fault 14 is not raised on its way;
  // the hard limit cuts the joint at the first sample beyond it.
  const JointSafetyLimits& l = w.limits.joints[2];
  ASSERT_GT(w.cycles_until_fault(5000), 0);
  expect_immediate_disable(w.verdict, FaultCode::kHardLimit);
  EXPECT_GT(w.q_rad[2], l.hard_max_rad);
  EXPECT_LE(w.q_rad[2] - v_rad_s * test::kPeriod_s, l.hard_max_rad);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kSoftLimit);
  for (std::size_t i = 0; i < w.sup.fault_count(); ++i) {
    EXPECT_NE(w.sup.faults()[i].code, FaultCode::kHardLimitPredicted);
  }
}

TEST(SupervisorFault, HardLimitDisablesAtTheFirstSampleBeyond) {
  SafetyLimits limits;
  for (auto& j : limits.joints) j.brake_time_s = 0.0;  // no prediction: test the limit itself
  limits.stop_time_s = 10.0;                            // the soft stop is still going on
  SyntheticWorld w(limits);
  ASSERT_TRUE(w.run());
  const double v_rad_s = 0.8;
  w.qd_rad_s << 0.0, 0.0, -v_rad_s;
  const double q0 = w.q_rad[2];
  bool seen_hard = false;
  long hard_cycle = 0;
  for (int i = 1; i < 5000 && !seen_hard; ++i) {
    const SupervisorVerdict v = w.step();
    if (v.new_fault && v.fault == FaultCode::kHardLimit) {
      seen_hard = true;
      hard_cycle = i;
      expect_immediate_disable(v, FaultCode::kHardLimit);
    } else {
      ASSERT_GE(w.q_rad[2], w.limits.joints[2].hard_min_rad) << "breach not flagged";
    }
  }
  ASSERT_TRUE(seen_hard);
  const long expected = static_cast<long>(std::floor((q0 - w.limits.joints[2].hard_min_rad) /
                                                     (v_rad_s * test::kPeriod_s))) + 1;
  EXPECT_NEAR(static_cast<double>(hard_cycle), static_cast<double>(expected), 1.0);
  EXPECT_LT(w.sup.faults()[w.sup.fault_count() - 1].value, w.limits.joints[2].hard_min_rad);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kSoftLimit);  // it had warned first
  // Reset refused while the joint rests beyond the hard limit.
  w.qd_rad_s.setZero();
  expect_latched(w, 10);
  EXPECT_FALSE(w.sup.reset());
  w.q_rad[2] = 0.0;
  w.step();
  EXPECT_TRUE(w.sup.reset());
}

TEST(SupervisorFault, VelocityLimitStopsAndOverspeedDisables) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.qd_rad_s << 0.0, 3.1, 0.0;
  expect_controlled_stop(w.step(), FaultCode::kVelocityLimit);
  EXPECT_EQ(w.sup.first_fault().joint, 1);
  // The stop does not decelerate, the joint runs away: escalate to immediate disable of that
  // joint; the stop of the others goes on.
  w.qd_rad_s << 0.0, 4.6, 0.0;
  const SupervisorVerdict v = w.step();
  expect_immediate_disable(v, FaultCode::kOverspeed);
  EXPECT_EQ(v.fault_joint, 1);
  EXPECT_EQ(v.state, SafetyState::kStopping);
  EXPECT_EQ(w.sup.cut_joints(), 0b010u);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kVelocityLimit);
}

TEST(SupervisorFault, TrackingErrorFromAResistingPatientIsAProtectiveStop) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  // The reference moves on at 0.4 rad/s; the patient resists and the knee only yields at
  // 0.1 rad/s, so the error grows by 0.3 mrad per cycle.
  w.reference_is_truth = false;
  w.reference.q_rad = w.q_rad;
  w.reference.qd_rad_s << 0.0, 0.4, 0.0;
  w.qd_rad_s << 0.0, 0.1, 0.0;
  const double max_e = w.limits.joints[1].tracking_error_max_rad;
  int n = -1;
  for (int i = 1; i < 1000 && n < 0; ++i) {
    w.reference.q_rad[1] += 0.4 * test::kPeriod_s;
    if (w.step().new_fault) n = i;
  }
  ASSERT_GT(n, 0);
  // First cycle at which the error exceeds the limit (allow one cycle of rounding).
  const int expected = static_cast<int>(std::floor(max_e / (0.3 * test::kPeriod_s))) + 1;
  EXPECT_NEAR(n, expected, 1);
  expect_controlled_stop(w.verdict, FaultCode::kTrackingError);
  EXPECT_TRUE(w.verdict.stop_from_measured) << "do not push on towards the reference";
  EXPECT_EQ(w.sup.first_fault().joint, 1);
  EXPECT_GT(w.sup.first_fault().value, max_e);
  // The stop ends in a latched FAULT.
  w.qd_rad_s.setZero();
  w.steps(static_cast<int>(std::lround(w.limits.stop_time_s / test::kPeriod_s)));
  expect_latched(w, 10);
  EXPECT_TRUE(w.sup.reset());
}

// The tracking limit against guidance, from firmware/safety/README.md (fault 13), written out:
// e + (1 - g) (c - e); with e = 5 deg and c = 30 deg: 30 deg at 0 %, 23.75 at 25 %, 15 at
// 60 %, 5 at 100 %.
TEST(TrackingLimit, WidensLinearlyFromTheTrackingErrorAtFullGuidanceToTheCorridorAtNone) {
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  JointSafetyLimits l;
  l.tracking_error_max_rad = 5.0 * kDegToRad;
  l.tracking_corridor_rad = 30.0 * kDegToRad;
  EXPECT_NEAR(tracking_limit_rad(l, 0.0), 30.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(l, 0.25), 23.75 * kDegToRad, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(l, 0.6), 15.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(l, 1.0), 5.0 * kDegToRad, 1e-12);
  // Outside [0, 1] clamped; not a number: the tightest.
  EXPECT_NEAR(tracking_limit_rad(l, -0.5), 30.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(l, 1.5), 5.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(l, std::nan("")), 5.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(l, std::numeric_limits<double>::infinity()), 5.0 * kDegToRad, 1e-12);
  // No corridor (the default), or one below the tracking error: no widening.
  l.tracking_corridor_rad = 0.0;
  EXPECT_NEAR(tracking_limit_rad(l, 0.0), 5.0 * kDegToRad, 1e-12);
  l.tracking_corridor_rad = 3.0 * kDegToRad;
  EXPECT_NEAR(tracking_limit_rad(l, 0.0), 5.0 * kDegToRad, 1e-12);
}

// The same growing error (0.3 mrad per cycle on the knee) trips at the guidance's limit:
// 0.1 rad at full guidance, 0.1 + 0.4 x 0.4 = 0.26 rad at 60 %, the corridor's 0.5 rad at 0 %.
TEST(SupervisorFault, TheTrackingLimitFollowsTheGuidanceLevel) {
  SafetyLimits limits;
  for (auto& j : limits.joints) j.tracking_corridor_rad = 0.5;
  for (const auto& [g, limit_rad] : {std::pair{1.0, 0.1}, std::pair{0.6, 0.26}, std::pair{0.0, 0.5}}) {
    SCOPED_TRACE(g);
    SyntheticWorld w(limits);
    ASSERT_TRUE(w.configured);
    ASSERT_TRUE(w.run());
    w.guidance = g;
    w.reference_is_truth = false;
    w.reference.q_rad = w.q_rad;
    w.reference.qd_rad_s << 0.0, 0.4, 0.0;
    w.qd_rad_s << 0.0, 0.1, 0.0;
    int n = -1;
    bool near_seen = false;
    for (int i = 1; i < 5000 && n < 0; ++i) {
      w.reference.q_rad[1] += 0.4 * test::kPeriod_s;
      if (w.step().new_fault) n = i;
      // The advisory comes at advisory_fraction of the same limit, not of tracking_error_max.
      const double e = w.reference.q_rad[1] - w.q_rad[1];
      if (n < 0 && e < 0.75 * limit_rad) {
        EXPECT_EQ(w.sup.advisories() & advisory::kTrackingErrorNear, 0u) << i;
      }
      if (n < 0 && e > 0.85 * limit_rad) near_seen = near_seen || (w.sup.advisories() & advisory::kTrackingErrorNear) != 0;
    }
    ASSERT_GT(n, 0);
    EXPECT_TRUE(near_seen);
    const int expected = static_cast<int>(std::floor(limit_rad / (0.3 * test::kPeriod_s))) + 1;
    EXPECT_NEAR(n, expected, 1);
    expect_controlled_stop(w.verdict, FaultCode::kTrackingError);
    EXPECT_TRUE(w.verdict.stop_from_measured);
    EXPECT_EQ(w.sup.first_fault().joint, 1);
    EXPECT_GT(w.sup.first_fault().value, limit_rad);
    EXPECT_LT(w.sup.first_fault().value, limit_rad + 0.3 * test::kPeriod_s + 1e-9);
  }
}

// Soft limits still apply inside a wide corridor: a knee led past its soft limit at 0 %
// guidance is a soft-limit fault, not excused by the corridor.
TEST(SupervisorFault, AWideCorridorDoesNotExcuseTheSoftLimit) {
  SafetyLimits limits;
  for (auto& j : limits.joints) j.tracking_corridor_rad = 0.5;
  SyntheticWorld w(limits);
  ASSERT_TRUE(w.run());
  w.guidance = 0.0;
  w.reference_is_truth = false;
  // The patient leads the knee ahead of the reference (0.6 against 0.5 rad/s) to its soft
  // maximum (1 rad): 0.17 rad ahead there, beyond the 0.1 rad of full guidance.
  w.reference.q_rad = w.q_rad;
  w.reference.qd_rad_s << 0.0, 0.5, 0.0;
  w.qd_rad_s << 0.0, 0.6, 0.0;
  int n = -1;
  for (int i = 1; i < 5000 && n < 0; ++i) {
    w.reference.q_rad[1] += 0.5 * test::kPeriod_s;
    if (w.step().new_fault) n = i;
  }
  ASSERT_GT(n, 0);
  EXPECT_EQ(w.verdict.fault, FaultCode::kSoftLimit) << fault_name(w.verdict.fault);
  EXPECT_GT(w.sup.first_fault().value, limits.joints[1].soft_max_rad);
  EXPECT_GT(w.q_rad[1] - w.reference.q_rad[1], limits.joints[1].tracking_error_max_rad) << "beyond full guidance's limit";
  EXPECT_LT(w.q_rad[1] - w.reference.q_rad[1], 0.5) << "still inside the corridor";
}

// A corridor that is not a number, or negative, is refused like any bad limit.
TEST(SupervisorFault, ConfigureRefusesABadCorridor) {
  for (const double c : {std::nan(""), -0.1, std::numeric_limits<double>::infinity()}) {
    SafetyLimits limits;
    limits.joints[2].tracking_corridor_rad = c;
    Supervisor s;
    EXPECT_FALSE(s.configure(limits, test::test_geometry(true))) << c;
  }
}

TEST(SupervisorFault, AJointHeldStillAgainstAMovingReferenceIsATrackingErrorNotAFrozenEncoder) {
  // Stiction or a patient holding the knee: the counts do not change, but neither does the
  // back-EMF (U = R i), so the encoder is believed and the tracking error grows instead.
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.reference_is_truth = false;
  w.reference.q_rad = w.q_rad;
  w.reference.qd_rad_s << 0.0, 0.4, 0.0;
  w.current_A[1] = 6.0f;  // the controller pushes
  int n = -1;
  for (int i = 1; i < 1000 && n < 0; ++i) {
    w.reference.q_rad[1] += 0.4 * test::kPeriod_s;
    if (w.step().new_fault) n = i;
  }
  const int expected = static_cast<int>(std::floor(w.limits.joints[1].tracking_error_max_rad /
                                                   (0.4 * test::kPeriod_s))) + 1;
  EXPECT_NEAR(n, expected, 1);
  EXPECT_EQ(w.verdict.fault, FaultCode::kTrackingError);
}

TEST(SupervisorFault, WithoutAMotorModelUnchangedCountsAloneReadAsFrozen) {
  // The documented fallback: no back-EMF cross-check, so a blocked joint trips the frozen
  // check after frozen_encoder_cycles (immediate disable releases the patient: safe side).
  SyntheticWorld w(SafetyLimits{}, /*with_motor_model=*/false);
  ASSERT_TRUE(w.run());
  w.reference_is_truth = false;
  w.reference.q_rad = w.q_rad;
  w.reference.qd_rad_s << 0.0, 0.4, 0.0;
  int n = -1;
  for (int i = 1; i < 1000 && n < 0; ++i) {
    w.reference.q_rad[1] += 0.4 * test::kPeriod_s;
    if (w.step().new_fault) n = i;
  }
  EXPECT_EQ(n, w.limits.frozen_encoder_cycles);
  EXPECT_EQ(w.verdict.fault, FaultCode::kEncoderFrozen);
}

TEST(SupervisorFault, EstopDisablesInEveryStateAndBlocksReset) {
  for (int start = 0; start < 3; ++start) {
    SyntheticWorld w;
    if (start == 0) {
      w.step();
    } else if (start == 1) {
      ASSERT_TRUE(w.enable());
    } else {
      ASSERT_TRUE(w.run());
    }
    w.estop = true;
    const SupervisorVerdict v = w.step();
    expect_immediate_disable(v, FaultCode::kEstop);
    EXPECT_EQ(w.sup.first_fault().joint, -1);
    EXPECT_EQ(w.sup.first_fault().t_ns, w.now_ns);
    w.step();
    EXPECT_FALSE(w.sup.reset()) << "refused while pressed";
    w.estop = false;
    expect_latched(w, 30);
    EXPECT_TRUE(w.sup.reset());
  }
  // The loop's own e-stop input counts too.
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.estop_input = true;
  expect_immediate_disable(w.step(), FaultCode::kEstop);
}

TEST(SupervisorFault, OverrunsFaultAtTheNthConsecutive) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  const int n_max = w.limits.max_consecutive_overruns;
  for (int k = 1; k < n_max; ++k) {
    w.consecutive_overruns = k;
    ASSERT_FALSE(w.step().new_fault) << k;
    EXPECT_NE(w.sup.advisories() & advisory::kOverrun, 0u);
  }
  w.consecutive_overruns = n_max;
  expect_immediate_disable(w.step(), FaultCode::kOverruns);
  EXPECT_EQ(w.sup.first_fault().value, static_cast<double>(n_max));
  w.consecutive_overruns = n_max + 1;
  w.step();
  EXPECT_FALSE(w.sup.reset());
  w.consecutive_overruns = 0;
  expect_latched(w, 10);
  EXPECT_TRUE(w.sup.reset());
}

TEST(SupervisorFault, OverrunsThatRecoverBeforeNAreNotAFault) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  for (int rep = 0; rep < 50; ++rep) {
    for (int k = 1; k < w.limits.max_consecutive_overruns; ++k) {
      w.consecutive_overruns = k;
      ASSERT_FALSE(w.step().new_fault);
    }
    w.consecutive_overruns = 0;
    ASSERT_FALSE(w.step().new_fault);
  }
}

TEST(SupervisorFault, NonFiniteOutputIsNeverPassed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int which = 0; which < 5; ++which) {
    SyntheticWorld w;
    w.motor_physics = false;
    ASSERT_TRUE(w.run());
    w.output.voltage_V << 1.0, 2.0, 3.0;
    if (which == 0) w.output.voltage_V[1] = nan;
    if (which == 1) w.output.voltage_V[2] = -inf;
    if (which == 2) w.output.non_finite = true;  // the controller zeroed it itself
    if (which == 3) {
      w.estimate_is_truth = false;
      w.estimate.q_rad << 0.0, nan, 0.0;
    }
    if (which == 4) {
      w.reference_is_truth = false;
      w.reference.qd_rad_s << inf, 0.0, 0.0;
    }
    const SupervisorVerdict v = w.step();
    expect_immediate_disable(v, FaultCode::kNonFiniteOutput);
    if (which == 0 || which == 3) {
      EXPECT_EQ(w.sup.first_fault().joint, 1);
    }
    if (which == 2) {
      EXPECT_EQ(w.sup.first_fault().joint, -1);
    }
  }
}

TEST(SupervisorFault, BusAdvisoriesAreNeverFaultsByNumber) {
  // Error-warning/passive, protocol errors, dropped commands: counted and shown as an
  // advisory, however many; their effect (missing answers) is the feedback timeout's to judge.
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  std::uint64_t sent = 0;
  for (int i = 0; i < 2000; ++i) {
    w.link_errors = 50;
    sent += 50;
    const SupervisorVerdict v = w.step();
    ASSERT_FALSE(v.new_fault) << i;
    ASSERT_NE(w.sup.advisories() & advisory::kLinkErrors, 0u) << i;
  }
  EXPECT_EQ(w.sup.counters().link_errors, sent);
  w.link_errors = 0;
  w.step();
  EXPECT_EQ(w.sup.advisories() & advisory::kLinkErrors, 0u) << "an advisory lasts the cycle that shows it";
}

TEST(SupervisorFault, EachLinkFaultIsItsOwnFaultAtOnce) {
  const std::pair<std::uint8_t, FaultCode> cases[] = {
      {hal::link_fault::kBusOff, FaultCode::kBusOff},
      {hal::link_fault::kNoAck, FaultCode::kNoDriveOnBus},
      {hal::link_fault::kTransport, FaultCode::kBusError},
  };
  for (const auto& [bit, code] : cases) {
    SyntheticWorld w;
    ASSERT_TRUE(w.run());
    w.link_faults = bit;
    EXPECT_EQ(w.cycles_until_fault(10), 1) << fault_name(code) << ": the cycle that reports it";
    expect_immediate_disable(w.verdict, code);
    EXPECT_EQ(w.sup.first_fault().joint, -1) << "a bus fault is robot-wide";
  }
}

TEST(SupervisorFault, BusOffIsRecordedBeforeTheDriveTimeoutItCauses) {
  // A bus-off makes every drive lost in the same read: the record names the bus.
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.link_faults = hal::link_fault::kBusOff | hal::link_fault::kNoAck;
  w.drive_faults[0] = hal::drive_fault::kCommandTimeout;
  ASSERT_EQ(w.cycles_until_fault(10), 1);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kBusOff);
}

TEST(SupervisorFault, BusOffAtRestIsOnRecordAndBlocksReset) {
  SyntheticWorld w;
  w.link_faults = hal::link_fault::kBusOff;
  const SupervisorVerdict v = w.step();
  EXPECT_TRUE(v.new_fault);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kBusOff);
  EXPECT_FALSE(w.sup.reset()) << "reset refused while the interface is bus-off";
  w.link_faults = 0;
  w.step();
  EXPECT_TRUE(w.sup.reset()) << "once the interface restarted";
}

}  // namespace
}  // namespace llrr::firmware
