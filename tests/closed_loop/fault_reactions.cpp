// Closed loop: stop categories and scope against the plant's ground truth. A joint-scope
// category-0 fault (an encoder jump on the ankle) cuts that joint only while hip and knee are
// held with power (they move < 1 deg, true angles); a category-2 hold (after a tracking-error
// stop) is cut, joint by joint, when a patient pushes a held joint out of its standstill
// window, and not when the push stays inside it. The observation after the fault
// (SessionOptions::observe_after_fault_s) is long enough to watch the hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/injection.h"
#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"
#include "tests/closed_loop/session_files.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

struct Cycle {
  double t_s = 0.0;
  SafetyState state = SafetyState::kDisabled;
  bool holding = false;
  std::array<double, 3> hold_pose_rad{};
  std::array<double, 3> hold_offset_rad{};
  std::array<double, 3> q_true_rad{};
  std::array<bool, 3> bridge_on{};
};

// Logs truth every cycle; `act` may act on the plant (a patient's push) between cycles.
class Probe final : public SessionProbe {
 public:
  Probe() { log.reserve(20000); }
  void cycle_done(std::uint64_t, double t_s, Supervisor& sup, hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr) return;
    if (act) act(t_s, sup, *plant);
    if (log.size() == log.capacity()) return;
    Cycle c;
    c.t_s = t_s;
    c.state = sup.state();
    c.holding = sup.holding();
    for (std::size_t j = 0; j < 3; ++j) {
      c.q_true_rad[j] = plant->plant().state().q_rad[static_cast<Eigen::Index>(j)];
      c.hold_pose_rad[j] = sup.hold_pose()[static_cast<Eigen::Index>(j)];
      c.hold_offset_rad[j] = sup.hold_offset()[static_cast<Eigen::Index>(j)];
      c.bridge_on[j] = plant->bridge_on(j);
    }
    log.push_back(c);
  }
  std::function<void(double, Supervisor&, hal::PlantHardware&)> act;
  std::vector<Cycle> log;
};

// Largest minus smallest true angle of `joint` over [t0, t1].
double range_rad(const std::vector<Cycle>& log, std::size_t joint, double t0, double t1) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Cycle& c : log) {
    if (c.t_s + 1e-9 < t0 || c.t_s > t1 + 1e-9) continue;
    lo = std::min(lo, c.q_true_rad[joint]);
    hi = std::max(hi, c.q_true_rad[joint]);
  }
  return hi - lo;
}

std::optional<double> first_holding_s(const std::vector<Cycle>& log) {
  for (const Cycle& c : log) {
    if (c.holding) return c.t_s;
  }
  return std::nullopt;
}

// On a board without joint sensors (an encoder jump has no second channel to hold on; with
// them the ankle would be held on its joint sensor: test_closed_loop_fault_sensor_hold).
TEST(ClosedLoopReaction, AnAnkleEncoderJumpCutsTheAnkleOnlyWhileHipAndKneeHoldARaisedLeg) {
  Probe probe;
  SessionOptions o;
  o.board_path = kBoard;
  o.edit_board = [](BoardConfig& b) {
    b.backend.plant.world.clear();
    b.joint_sensors.reset();
    b.encoders.absolute = true;
    b.commissioning = true;
  };
  o.plots = false;
  o.duration_s = 4.0;  // hold only: the leg raised, hip 20 deg flexed, knee 30 deg flexed
  o.start_q_deg = std::array<double, 3>{-70.0, -30.0, 90.0};
  o.injections = {parse_injection("encoder-jump:ankle@1.0")};
  o.observe_after_fault_s = 2.0;
  o.probe = &probe;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_FALSE(r.faults.empty());
  const SessionFault& f = r.faults.front();
  EXPECT_EQ(f.code, FaultCode::kEncoderJump);
  EXPECT_EQ(f.joint, 2);
  EXPECT_EQ(stop_category(f.code), StopCategory::k0);
  EXPECT_EQ(fault_scope(f.code), FaultScope::kFaultyJoint);
  for (const SessionFault& g : r.faults) EXPECT_EQ(g.joint, 2) << fault_name(g.code) << ": only the ankle faulted";

  const auto hold = first_holding_s(probe.log);
  ASSERT_TRUE(hold.has_value());
  ASSERT_FALSE(probe.log.empty());
  const double t_end = probe.log.back().t_s;
  // The observation lasts as asked: from FAULT (holding) on, 2 s, then one cycle to power off.
  EXPECT_NEAR(t_end - *hold, o.observe_after_fault_s, 0.0025);
  const double t_power_off = t_end - 0.0015;  // the last cycle sends the enable bits low
  for (const Cycle& c : probe.log) {
    if (c.t_s < f.t_s + 0.5e-3) continue;
    EXPECT_FALSE(c.bridge_on[2]) << "t = " << c.t_s << ": the ankle is cut";
    if (c.t_s < t_power_off) {
      EXPECT_TRUE(c.bridge_on[0] && c.bridge_on[1]) << "t = " << c.t_s << ": hip and knee stay powered";
    }
  }
  // Held, not dropped: hip and knee (true angles) move less than 1 deg from the fault to the
  // end of the observation; the ankle, cut, sinks freely.
  const double hip = range_rad(probe.log, 0, f.t_s, t_power_off);
  const double knee = range_rad(probe.log, 1, f.t_s, t_power_off);
  EXPECT_LT(hip, 1.0 * kDeg);
  EXPECT_LT(knee, 1.0 * kDeg);
  ::testing::Test::RecordProperty("hip_range_deg", std::to_string(hip / kDeg));
  ::testing::Test::RecordProperty("knee_range_deg", std::to_string(knee / kDeg));
  std::printf("after the ankle's cut: hip moved %.3f deg, knee %.3f deg, ankle %.3f deg (true angles)\n", hip / kDeg,
              knee / kDeg, range_rad(probe.log, 2, f.t_s, t_power_off) / kDeg);
}

TEST(ClosedLoopReaction, AnAnkleEncoderJumpDuringKneeMotionStopsTheKneeThenHoldsIt) {
  Probe probe;
  SessionOptions o;
  o.board_path = kBoard;
  o.plots = false;
  o.exercise = "cpm-knee";
  o.injections = {parse_injection("encoder-jump:ankle@1.5")};
  o.observe_after_fault_s = 1.0;
  o.probe = &probe;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  const SessionFault& f = r.faults.front();
  EXPECT_EQ(f.code, FaultCode::kEncoderJump);
  EXPECT_EQ(f.joint, 2);
  const auto hold = first_holding_s(probe.log);
  ASSERT_TRUE(hold.has_value());
  // The knee was moving: its reference stops within the controlled stop's time (the board's
  // stop_time_s) and is then held still; the knee (true angle) settles onto it and stays
  // there, hip held throughout.
  EXPECT_LE(*hold - f.t_s, load_board_config(kBoard).limits.stop_time_s + 0.0015);
  const double t_power_off = probe.log.back().t_s - 0.0015;
  EXPECT_LT(range_rad(probe.log, 0, f.t_s, t_power_off), 1.0 * kDeg);
  const double t_settled = *hold + 0.5;
  const double knee_settled = range_rad(probe.log, 1, t_settled, t_power_off);
  EXPECT_LT(knee_settled, 0.2 * kDeg);
  double off_target = 0.0;
  for (const Cycle& c : probe.log) {
    if (c.t_s >= t_settled && c.t_s < t_power_off) {
      off_target = std::max(off_target, std::fabs(c.q_true_rad[1] - c.hold_pose_rad[1]));
    }
  }
  EXPECT_LT(off_target, 1.0 * kDeg);
  for (const SessionFault& g : r.faults) EXPECT_EQ(g.joint, 2) << fault_name(g.code) << ": only the ankle faulted";
  std::printf("knee: %.3f deg in its stop and settling, then %.3f deg while held, %.3f deg off its hold pose\n",
              range_rad(probe.log, 1, f.t_s, t_settled) / kDeg, knee_settled / kDeg, off_target / kDeg);
}

// A tracking-error stop (the hip pushed with more than its drive can hold; released 30 ms
// after the latch), then, 0.3 s into the hold, a push rising to `push_Nm` on the hip (its drive
// stalls at ~29 N m at 24 V, its current limit is above its stall current: a push beyond what
// the hold can carry moves it instead of tripping over-current).
struct PushRun {
  SessionResult result;
  std::vector<Cycle> log;
  std::optional<double> hold_s, push_s, cut_seen_s, overpowered_s;
  double window_rad = 0.0;
};

PushRun push_a_held_hip(double push_Nm) {
  PushRun out;
  Probe probe;
  std::optional<double> latched_s;
  bool hip_released = false, push_released = false;
  probe.act = [&](double t_s, Supervisor& sup, hal::PlantHardware& plant) {
    if (sup.latched() && !latched_s) latched_s = t_s;
    if (latched_s && !hip_released && t_s - *latched_s >= 0.03) {
      plant.set_external_torque(0, 0.0);
      hip_released = true;
    }
    if (sup.holding() && !out.hold_s) out.hold_s = t_s;
    if (out.hold_s && !out.push_s && t_s - *out.hold_s >= 0.3) out.push_s = t_s;
    // The push builds up at 50 N m/s (a patient leaning in, not a blow that would swing the
    // rest of the leg against its holds) and stays at push_Nm.
    if (out.push_s && !push_released) plant.set_external_torque(0, std::min(push_Nm, 50.0 * (t_s - *out.push_s)));
    // The patient lets go 30 ms after the hip has given way (cut) or the hold was recorded as
    // overpowered.
    if (out.push_s && !out.overpowered_s && (sup.fault_bits() & fault_bit(FaultCode::kHoldOverpowered)) != 0) {
      out.overpowered_s = t_s;
    }
    if (out.push_s && !push_released && (sup.cut_joints() & 0b001u) != 0 && !out.cut_seen_s) out.cut_seen_s = t_s;
    const std::optional<double> gave_way = out.cut_seen_s ? out.cut_seen_s : out.overpowered_s;
    if (gave_way && !push_released && t_s - *gave_way >= 0.03) {
      plant.set_external_torque(0, 0.0);
      push_released = true;
    }
  };
  SessionOptions o;
  o.board_path = kBoard;
  o.plots = false;
  o.exercise = "cpm-knee";
  o.patient_torques = {parse_patient_torque("hip:30@1.0")};
  o.observe_after_fault_s = 2.0;
  o.probe = &probe;
  o.edit_board = [&](BoardConfig& b) { out.window_rad = b.limits.standstill_window_rad; };
  out.result = run_session(o);
  out.log = std::move(probe.log);
  return out;
}

TEST(ClosedLoopReaction, AHoldThePatientOverpowersIsNotHandedToThemButHeldAndRecorded) {
  const PushRun r = push_a_held_hip(40.0);  // into flexion, beyond the drive's stall torque
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  EXPECT_EQ(r.result.faults.front().code, FaultCode::kTrackingError);
  ASSERT_TRUE(r.hold_s.has_value());
  ASSERT_TRUE(r.push_s.has_value());
  ASSERT_TRUE(r.overpowered_s.has_value()) << "the push never took the hip out of its window";
  // The push takes the hip out of its window against its drive (and, as it yields, the shank
  // swings the knee out of its own, which may come first): hold-overpowered on the hip, and
  // nothing is cut (the drive is the only resistance each has).
  std::optional<SessionFault> hip;
  for (const SessionFault& f : r.result.faults) {
    if (f.t_s <= *r.push_s) continue;
    EXPECT_EQ(f.code, FaultCode::kHoldOverpowered) << fault_name(f.code) << " on joint " << f.joint;
    EXPECT_GT(std::fabs(f.value), r.window_rad);
    if (f.joint == 0 && !hip) hip = f;
  }
  ASSERT_TRUE(hip.has_value()) << "the hip's hold was never recorded as overpowered";
  const double t_power_off = r.log.back().t_s - 0.0015;
  double q_target = NAN;
  for (const Cycle& c : r.log) {
    if (std::fabs(c.t_s - *r.push_s) < 0.5e-3) q_target = c.hold_pose_rad[0];
    if (c.t_s < *r.hold_s || c.t_s >= t_power_off) continue;
    EXPECT_TRUE(c.bridge_on[0] && c.bridge_on[1] && c.bridge_on[2]) << "t = " << c.t_s;
  }
  ASSERT_TRUE(std::isfinite(q_target));
  // The patient lets go 30 ms after the hold was overpowered: the hold brings the hip back
  // into its window within a second, true angles.
  double back_in_s = NAN;
  for (const Cycle& c : r.log) {
    if (c.t_s > *r.overpowered_s + 0.03 && std::fabs(c.q_true_rad[0] - q_target) < r.window_rad) {
      back_in_s = c.t_s - (*r.overpowered_s + 0.03);
      break;
    }
  }
  ASSERT_TRUE(std::isfinite(back_in_s)) << "the hip never came back into its window";
  EXPECT_LT(back_in_s, 1.0);
  std::printf("hold-overpowered on the hip %.3f s after the push began; back in its window %.3f s after the release\n",
              hip->t_s - *r.push_s, back_in_s);
}

TEST(ClosedLoopReaction, APushTheHoldCarriesInsideItsWindowIsNotAFault) {
  const PushRun r = push_a_held_hip(3.0);
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_TRUE(r.push_s.has_value());
  for (const SessionFault& f : r.result.faults) EXPECT_NE(f.code, FaultCode::kHoldMotion);
  const double t_power_off = r.log.back().t_s - 0.0015;
  for (const Cycle& c : r.log) {
    if (c.t_s < *r.hold_s || c.t_s >= t_power_off) continue;
    EXPECT_TRUE(c.bridge_on[0] && c.bridge_on[1] && c.bridge_on[2]) << "t = " << c.t_s;
  }
  EXPECT_LT(range_rad(r.log, 0, *r.push_s, t_power_off), r.window_rad);
}

}  // namespace
}  // namespace llrr::firmware

namespace llrr::firmware {
namespace {

TEST(ClosedLoopReaction, ObservationOutsideItsRangeIsRefusedNamingTheOptionAndValue) {
  for (double s : {0.0, -1.0, 30.5, std::nan("")}) {
    SessionOptions o;
    o.board_path = kBoard;
    o.exercise = "cpm-knee";
    o.plots = false;
    o.observe_after_fault_s = s;
    const SessionResult r = run_session(o);
    EXPECT_EQ(r.end, SessionEnd::kRefused) << s;
    EXPECT_EQ(r.cycles, 0u);
    EXPECT_NE(r.reason.find("--observe-after-fault"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("(0, 30] s"), std::string::npos) << r.reason;
  }
}

TEST(ClosedLoopReaction, SummaryFaultsCarryTheirCategoryAndScope) {
  const std::string dir = test::fresh_out_dir("reactions_", "summary");
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.plots = false;
  o.out_dir = dir;
  o.injections = {parse_injection("encoder-jump:ankle@1.0"), parse_injection("estop@1.6")};
  o.observe_after_fault_s = 1.0;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  const nlohmann::json j = test::summary_of(dir);
  ASSERT_GE(j["faults"].size(), 2u);
  EXPECT_EQ(j["faults"][0]["code"], 21);
  // The shipped board has joint sensors: the ankle is held on its joint sensor, and the record
  // says so (firmware/safety/README.md, "Holding on the healthy channel").
  EXPECT_EQ(j["faults"][0]["category"], 2);
  EXPECT_EQ(j["faults"][0]["scope"], "joint");
  EXPECT_EQ(j["faults"][0]["diagnosis"], "motor-encoder-jump");
  EXPECT_EQ(j["faults"][0]["failed_channel"], "motor-encoder");
  // The e-stop, while hip and knee held (their drives, forced off by it, also report the
  // dropped enable: drive-fault, joint scope).
  bool estop = false;
  for (const nlohmann::json& f : j["faults"]) {
    if (f["code"] != 50) continue;
    estop = true;
    EXPECT_EQ(f["category"], 0);
    EXPECT_EQ(f["scope"], "all");
    EXPECT_TRUE(f["joint"].is_null());
  }
  EXPECT_TRUE(estop);
}

}  // namespace
}  // namespace llrr::firmware
