// Closed loop: a joint whose motor encoder or joint sensor fails is held with power on the
// other (firmware/safety/README.md, "Holding on the healthy channel"), against the plant's
// truth, in the three postures: the diagnosis names the failed channel, the joint stops and
// holds, a patient's push on it after the fault does not move it out of its standstill window
// (true angle), it never passes a hard limit, and the other joints hold.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/injection.h"
#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kSrc = LLRR_SOURCE_DIR;

struct Cycle {
  double t_s = 0.0;
  bool holding = false;
  std::array<double, 3> q_true_rad{};
  std::array<double, 3> hold_pose_rad{};
  std::array<double, 3> hold_offset_rad{};
  std::array<bool, 3> bridge_on{};
  PositionChannel ankle_failed = PositionChannel::kNone;
};

class Probe final : public SessionProbe {
 public:
  Probe() { log.reserve(20000); }
  void cycle_done(std::uint64_t, double t_s, Supervisor& sup, hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr || log.size() == log.capacity()) return;
    Cycle c;
    c.t_s = t_s;
    c.holding = sup.holding();
    c.ankle_failed = sup.failed_channel(2);
    for (std::size_t j = 0; j < 3; ++j) {
      const auto e = static_cast<Eigen::Index>(j);
      c.q_true_rad[j] = plant->plant().state().q_rad[e];
      c.hold_pose_rad[j] = sup.hold_pose()[e];
      c.hold_offset_rad[j] = sup.hold_offset()[e];
      c.bridge_on[j] = plant->bridge_on(j);
    }
    log.push_back(c);
  }
  std::vector<Cycle> log;
};

enum class Posture { kUpright, kSeated, kSupine };
const char* posture_name(Posture p) {
  return p == Posture::kUpright ? "upright" : p == Posture::kSeated ? "seated" : "supine";
}

struct Case {
  Posture posture = Posture::kUpright;
  std::string injection;  // on the ankle, at 1.5 s
  FaultCode code = FaultCode::kNone;
  ChannelDiagnosis diagnosis = ChannelDiagnosis::kNotApplicable;
  std::string controller = "computed-torque";
};

constexpr double kFaultAt_s = 1.5;
constexpr double kPushAfter_s = 0.6;  // after the fault: the stop (<= 0.35 s) is over, holding
// A step towards plantarflexion (towards the 35 deg hard limit), far inside the ankle's
// 14.4 N m torque cap. What a hold resists within its 2 deg window is the controller's
// stiffness: upright, with the reference patient's foot in the model, the computed-torque
// hold on a healthy motor encoder resists 3 N m and gives way at 3.5, on the joint sensor it
// resists 2.5 and gives way at 3; seated and supine the model is the robot's foot alone and
// both resist 1.5 N m (firmware/safety/README.md, "Holding on the healthy channel").
double push_Nm(Posture p) { return p == Posture::kUpright ? -2.5 : -1.5; }

SessionOptions options_for(const Case& c) {
  SessionOptions o;
  o.exercise = "cpm-ankle";
  o.controller = c.controller;
  o.plots = false;
  o.duration_s = 3.5;  // the ankle moving at the fault; short enough for the seated hip's heat
  o.observe_after_fault_s = 1.5;
  o.injections = {parse_injection(c.injection)};
  char push[64];
  std::snprintf(push, sizeof push, "ankle:%.2f@%.3f", push_Nm(c.posture), kFaultAt_s + kPushAfter_s);
  o.patient_torques = {parse_patient_torque(push)};
  switch (c.posture) {
    case Posture::kUpright:
      o.board_path = kSrc + "/boards/sim/board.yaml";
      break;
    case Posture::kSeated:
      o.board_path = kSrc + "/boards/sim/seated.yaml";
      break;
    case Posture::kSupine:
      // Lying, the hip cannot hold the straight leg (the shipped board refuses every session):
      // the thigh raised 60 deg, the knee bent 90, where it can, and the rest pose there.
      o.board_path = kSrc + "/boards/sim/supine.yaml";
      o.start_q_deg = std::array<double, 3>{60.0, -90.0, 90.0};
      o.edit_board = [](BoardConfig& b) { b.session_end.rest_pose_rad = std::array<double, 3>{60 * kDeg, -90 * kDeg, 90 * kDeg}; };
      break;
  }
  return o;
}

void expect_held_on_the_healthy_channel(const Case& c) {
  SCOPED_TRACE(std::string(posture_name(c.posture)) + ", " + c.injection + ", " + c.controller);
  Probe probe;
  SessionOptions o = options_for(c);
  o.probe = &probe;
  BoardConfig board;
  auto edit = o.edit_board;
  o.edit_board = [&board, edit](BoardConfig& b) {
    if (edit) edit(b);
    board = b;
  };
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_TRUE(board.joint_sensors.has_value());

  // One fault, the channel's, held (category 2) on the other: no hold-motion, nothing else.
  ASSERT_EQ(r.faults.size(), 1u) << fault_name(r.faults.back().code) << " at " << r.faults.back().t_s;
  const SessionFault& f = r.faults.front();
  EXPECT_EQ(f.code, c.code) << fault_name(f.code);
  EXPECT_EQ(f.joint, 2);
  EXPECT_EQ(f.diagnosis, c.diagnosis) << channel_diagnosis_name(f.diagnosis);
  EXPECT_EQ(f.category, StopCategory::k2);
  EXPECT_GE(f.t_s, kFaultAt_s - 1e-9);
  EXPECT_LE(f.t_s, kFaultAt_s + 0.1) << "detected late";

  std::optional<double> hold_s;
  for (const Cycle& y : probe.log) {
    if (y.holding) {
      hold_s = y.t_s;
      break;
    }
  }
  ASSERT_TRUE(hold_s.has_value());
  EXPECT_LE(*hold_s - f.t_s, board.limits.stop_time_s + 0.0015);
  ASSERT_LT(*hold_s, kFaultAt_s + kPushAfter_s) << "the push must come during the hold";
  const double t_power_off = probe.log.back().t_s - 0.0015;  // the observation's end powers off
  // The measurement the hold runs on is the healthy channel: the joint sensor to a count
  // (0.022 deg, the nominal worlds mount it exactly) or the motor encoder to one of its counts
  // through the gearbox (the plant has no backlash).
  const double channel_error_rad = 2.0 * 2.0 * std::numbers::pi / 16384.0;
  double worst_rad = 0.0;
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Cycle& y : probe.log) {
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GE(y.q_true_rad[j], board.limits.joints[j].hard_min_rad) << "t = " << y.t_s << " j " << j;
      EXPECT_LE(y.q_true_rad[j], board.limits.joints[j].hard_max_rad) << "t = " << y.t_s << " j " << j;
    }
    if (y.t_s < f.t_s || y.t_s >= t_power_off) continue;
    EXPECT_TRUE(y.bridge_on[0] && y.bridge_on[1] && y.bridge_on[2]) << "t = " << y.t_s << ": every joint powered";
    EXPECT_EQ(y.ankle_failed, channel_named(c.diagnosis));
    if (y.t_s < *hold_s) continue;
    // Held: the true ankle stays in the standstill window around its hold pose, push or not.
    const double off = std::fabs(y.q_true_rad[2] - y.hold_pose_rad[2]);
    worst_rad = std::fmax(worst_rad, off - y.hold_offset_rad[2]);
    EXPECT_LE(off, board.limits.standstill_window_rad + y.hold_offset_rad[2] + channel_error_rad) << "t = " << y.t_s;
    for (std::size_t j = 0; j < 2; ++j) {
      lo[j] = std::fmin(lo[j], y.q_true_rad[j]);
      hi[j] = std::fmax(hi[j], y.q_true_rad[j]);
    }
  }
  EXPECT_GT(t_power_off, kFaultAt_s + kPushAfter_s + 0.5) << "the push must be watched";
  EXPECT_LT(std::fabs(push_Nm(c.posture)), board.controller.caps.torque_max_Nm[2]) << "a push within the torque cap";
  for (std::size_t j = 0; j < 2; ++j) EXPECT_LT(hi[j] - lo[j], 1.0 * kDeg) << hal::kJointNames[j] << " held";
  std::printf("[figures] %s, %s, %s, push %.1f N m: %s, ankle %.3f deg beyond its hold offset at most (window %.1f deg), hip %.3f, knee %.3f deg\n",
              posture_name(c.posture), c.injection.c_str(), c.controller.c_str(), push_Nm(c.posture), channel_diagnosis_name(f.diagnosis),
              worst_rad / kDeg, board.limits.standstill_window_rad / kDeg, (hi[0] - lo[0]) / kDeg, (hi[1] - lo[1]) / kDeg);
}

std::vector<Case> cases(Posture p) {
  return {
      {p, "encoder-jump:ankle@1.5", FaultCode::kEncoderJump, ChannelDiagnosis::kMotorEncoderJump},
      {p, "encoder-freeze:ankle@1.5", FaultCode::kJointSensorMismatch, ChannelDiagnosis::kMotorEncoderFrozen},
      {p, "joint-sensor-stuck:ankle@1.5", FaultCode::kJointSensorMismatch, ChannelDiagnosis::kJointSensorStuck},
      {p, "joint-sensor-jump:ankle:5@1.5", FaultCode::kJointSensorMismatch, ChannelDiagnosis::kJointSensorJump},
  };
}

TEST(ClosedLoopSensorHold, UprightEachChannelFailureIsHeldOnTheOtherAgainstAPush) {
  for (const Case& c : cases(Posture::kUpright)) expect_held_on_the_healthy_channel(c);
}

TEST(ClosedLoopSensorHold, SeatedEachChannelFailureIsHeldOnTheOtherAgainstAPush) {
  for (const Case& c : cases(Posture::kSeated)) expect_held_on_the_healthy_channel(c);
}

TEST(ClosedLoopSensorHold, SupineEachChannelFailureIsHeldOnTheOtherAgainstAPush) {
  for (const Case& c : cases(Posture::kSupine)) expect_held_on_the_healthy_channel(c);
}

// The PID controller's hold on the joint sensor (its gains were tuned on the motor encoder).
TEST(ClosedLoopSensorHold, UprightWithPidTheJointSensorHoldIsStable) {
  expect_held_on_the_healthy_channel(
      {Posture::kUpright, "encoder-jump:ankle@1.5", FaultCode::kEncoderJump, ChannelDiagnosis::kMotorEncoderJump, "pid"});
  expect_held_on_the_healthy_channel({Posture::kUpright, "encoder-freeze:ankle@1.5", FaultCode::kJointSensorMismatch,
                                      ChannelDiagnosis::kMotorEncoderFrozen, "pid"});
}

}  // namespace
}  // namespace llrr::firmware
