#pragma once
// Shared harness of the closed-loop fault tests (fault_*.cpp): one session of the firmware
// against the plant through run_session(), with a SessionProbe that logs the plant's ground
// truth every cycle, ends the injected condition a little after the fault, then tries reset().
// The expectations are the documented detection latencies (firmware/safety/README.md), not
// figures read off a run.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/injection.h"
#include "firmware/app/session.h"
#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware::fault_test {

inline const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

struct CycleTruth {
  double t_s = 0.0;
  SafetyState state = SafetyState::kDisabled;
  bool latched = false;
  std::array<double, 3> q_true_rad{};
  std::array<double, 3> i_true_A{};  // the winding currents, at the cycle's sampling instant
  std::array<bool, 3> bridge_on{};
};

struct Scenario {
  std::string exercise = "cpm-knee";
  std::string world;       // SessionOptions::world (empty: the board's)
  std::string controller;  // SessionOptions::controller (empty: the board's)
  std::vector<std::string> injections;
  std::vector<std::string> patient_torques;
  double duration_s = 0.0;
  std::function<void(BoardConfig&)> edit_board;
  // After the first latched fault: end the injected condition, then try reset() (twice: once
  // while the condition may still be there, once after it was ended).
  double early_reset_after_s = -1.0;  // after the latch; < 0: no early attempt
  double release_after_s = 0.03;      // after the latch
  std::function<void(hal::PlantHardware&)> release;
  double reset_after_s = 0.12;  // after FAULT is entered, within the session's 0.2 s epilogue
  double observe_after_fault_s = 0.2;  // SessionOptions::observe_after_fault_s
};

class FaultProbe final : public SessionProbe {
 public:
  explicit FaultProbe(const Scenario& s) : s_(s) { truth.reserve(40000); }

  void cycle_done(std::uint64_t /*index*/, double t_s, Supervisor& sup,
                  hal::PlantHardware* plant) noexcept override {
    if (sup.latched() && !t_latched_s) t_latched_s = t_s;
    if (sup.state() == SafetyState::kFault && !t_fault_state_s) t_fault_state_s = t_s;
    if (t_latched_s) {
      const double since = t_s - *t_latched_s;
      if (s_.early_reset_after_s >= 0.0 && !early_reset_tried && since >= s_.early_reset_after_s) {
        early_reset = sup.reset();
        early_reset_tried = true;
      }
      if (!released && since >= s_.release_after_s) {
        released = true;
        t_released_s = t_s;
        if (s_.release && plant != nullptr) s_.release(*plant);
      }
      if (!reset_t_s && t_fault_state_s && t_s - *t_fault_state_s >= s_.reset_after_s) {
        reset_accepted = sup.reset();
        reset_t_s = t_s;
      }
    }
    if (truth.size() < truth.capacity() && plant != nullptr) {
      CycleTruth c;
      c.t_s = t_s;
      c.state = sup.state();
      c.latched = sup.latched();
      for (std::size_t j = 0; j < 3; ++j) {
        c.q_true_rad[j] = plant->plant().state().q_rad[static_cast<Eigen::Index>(j)];
        c.i_true_A[j] = plant->plant().state().i_A[static_cast<Eigen::Index>(j)];
        c.bridge_on[j] = plant->bridge_on(j);
      }
      truth.push_back(c);
    } else {
      truth_overflow = true;
    }
  }

  std::vector<CycleTruth> truth;
  bool truth_overflow = false;
  std::optional<double> t_latched_s;
  std::optional<double> t_fault_state_s;
  bool early_reset_tried = false;
  bool early_reset = false;
  bool released = false;
  double t_released_s = 0.0;
  std::optional<double> reset_t_s;
  bool reset_accepted = false;

 private:
  const Scenario& s_;
};

struct FaultRun {
  SessionResult result;
  std::vector<CycleTruth> truth;
  SafetyLimits limits;
  double period_s = 0.001;
  std::optional<double> t_latched_s;
  bool early_reset_tried = false, early_reset = false;
  bool released = false;
  double t_released_s = 0.0;
  std::optional<double> reset_t_s;
  bool reset_accepted = false;
};

inline FaultRun run_scenario(const Scenario& s) {
  FaultRun out;
  FaultProbe probe(s);
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = s.exercise;
  o.world = s.world;
  o.controller = s.controller;
  o.duration_s = s.duration_s;
  o.observe_after_fault_s = s.observe_after_fault_s;
  o.plots = false;
  for (const auto& i : s.injections) o.injections.push_back(parse_injection(i));
  for (const auto& p : s.patient_torques) o.patient_torques.push_back(parse_patient_torque(p));
  o.edit_board = [&](BoardConfig& b) {
    if (s.edit_board) s.edit_board(b);
    out.limits = b.limits;
    out.period_s = 1.0 / b.loop.rate_hz;
  };
  o.probe = &probe;
  out.result = run_session(o);
  EXPECT_FALSE(probe.truth_overflow);
  out.truth = std::move(probe.truth);
  out.t_latched_s = probe.t_latched_s;
  out.early_reset_tried = probe.early_reset_tried;
  out.early_reset = probe.early_reset;
  out.released = probe.released;
  out.t_released_s = probe.t_released_s;
  out.reset_t_s = probe.reset_t_s;
  out.reset_accepted = probe.reset_accepted;
  return out;
}

// The plant's true angles stay inside the hard limits in every cycle of the session: while a
// bridge is on (the firmware could push) and after every bridge is off, when the drives brake
// dynamically (shorted windings) and the limb settles under gravity and the patient alone.
inline void expect_never_past_hard_limits(const FaultRun& r) {
  ASSERT_FALSE(r.truth.empty());
  for (std::size_t j = 0; j < 3; ++j) {
    const JointSafetyLimits& l = r.limits.joints[j];
    double lo = INFINITY, hi = -INFINITY;
    for (const CycleTruth& c : r.truth) {
      lo = std::fmin(lo, c.q_true_rad[j]);
      hi = std::fmax(hi, c.q_true_rad[j]);
    }
    EXPECT_GE(lo, l.hard_min_rad) << hal::kJointNames[j] << " went below its hard limit";
    EXPECT_LE(hi, l.hard_max_rad) << hal::kJointNames[j] << " went above its hard limit";
  }
}

struct Expectation {
  FaultCode code = FaultCode::kNone;
  int joint = -1;
  int max_latency_cycles = 2;  // from the injection's cycle to the cycle that records it
  bool controlled_stop = false;  // category 1 or 2 (checked against the code's table entry)
  bool reset_blocked_while_present = false;  // checked with Scenario::early_reset_after_s
  // The condition outlives the release (a motor encoder that jumped stays off its joint
  // sensor until the joints are referenced again): every reset is refused, FAULT stays.
  bool reset_stays_refused = false;
  // The category the supervisor must apply, when it is not the code's own (stop_category()):
  // a position-channel fault held on the healthy channel (firmware/safety/README.md).
  std::optional<StopCategory> category{};
  ChannelDiagnosis diagnosis = ChannelDiagnosis::kNotApplicable;  // checked when category is set
};

// Detection, safe state, latch and reset, from the session's report, its telemetry and the
// probe's ground truth. `t_cause_s`: when the condition began (the injection by default).
inline void expect_fault_handled(const FaultRun& run, const Expectation& e,
                                 std::optional<double> t_cause_s = std::nullopt) {
  const SessionResult& r = run.result;
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_FALSE(r.faults.empty());
  const SessionFault& f = r.faults.front();
  EXPECT_EQ(f.code, e.code) << fault_name(f.code);
  EXPECT_EQ(f.joint, e.joint);

  // Detection latency.
  double t0 = 0.0;
  if (t_cause_s) {
    t0 = *t_cause_s;
  } else {
    ASSERT_FALSE(r.injections.empty());
    ASSERT_TRUE(r.injections.front().t_inject_s.has_value());
    t0 = *r.injections.front().t_inject_s;
  }
  const double latency_cycles = (f.t_s - t0) / run.period_s;
  EXPECT_GE(latency_cycles, -1e-6) << "a fault before its cause";
  EXPECT_LE(latency_cycles, e.max_latency_cycles + 1e-6);
  ::testing::Test::RecordProperty("detection_latency_cycles", std::to_string(latency_cycles));
  ASSERT_TRUE(run.t_latched_s.has_value());
  EXPECT_NEAR(*run.t_latched_s, f.t_s, 1e-9) << "the probe saw the latch in the fault's cycle";

  // Safe state, by the code's stop category and scope (firmware/safety/README.md): the joints
  // it cuts get no duty from the cut on (category 0: the fault's cycle; 1: once the stop is
  // over, <= stop_time_s) and their bridges are open the cycle after; the joints it leaves
  // powered (the others of a joint-scope fault, every joint for category 2) stay powered,
  // bridges on, until the reset. The state is STOPPING or FAULT meanwhile, FAULT once any
  // controlled stop is over.
  const StopCategory cat = e.category.value_or(stop_category(e.code));
  EXPECT_EQ(e.controlled_stop, cat != StopCategory::k0) << fault_name(e.code);
  EXPECT_EQ(f.category, cat) << fault_name(e.code) << ": the category on record";
  if (e.category) {
    EXPECT_EQ(f.diagnosis, e.diagnosis) << channel_diagnosis_name(f.diagnosis);
  }
  const bool joint_scope = fault_scope(e.code) == FaultScope::kFaultyJoint && f.joint >= 0;
  std::array<bool, 3> cut{};
  for (std::size_t j = 0; j < 3; ++j) {
    cut[j] = cat != StopCategory::k2 && (!joint_scope || static_cast<int>(j) == f.joint);
  }
  const bool any_held = !(cut[0] && cut[1] && cut[2]);
  bool held_seen = false;
  const double t_stop_over_s = f.t_s + (any_held || e.controlled_stop ? run.limits.stop_time_s + run.period_s : 0.0);
  const double t_off_s = f.t_s + (cat == StopCategory::k1 ? run.limits.stop_time_s + run.period_s : 0.0);
  const double t_end_s = run.reset_t_s ? *run.reset_t_s - 1e-9 : INFINITY;
  bool saw_fault_state = false;
  for (const TelemetryRecord& t : r.telemetry) {
    if (t.t_s + 1e-9 < f.t_s) continue;
    const auto s = static_cast<SafetyState>(t.state);
    if (t.t_s >= t_stop_over_s - 1e-9) {
      if (t.t_s < t_end_s) {
        EXPECT_EQ(s, SafetyState::kFault) << "t = " << t.t_s;
        saw_fault_state = true;
      }
    } else {
      EXPECT_TRUE(s == SafetyState::kStopping || s == SafetyState::kFault) << "t = " << t.t_s;
    }
    for (std::size_t j = 0; j < 3; ++j) {
      if (cut[j] && t.t_s >= t_off_s - 1e-9) {
        EXPECT_EQ(t.duty[j], 0.0f) << "t = " << t.t_s << " j " << j;
      }
    }
  }
  EXPECT_TRUE(saw_fault_state);
  for (const CycleTruth& c : run.truth) {
    if (c.t_s < f.t_s + run.period_s - 1e-9) continue;
    for (std::size_t j = 0; j < 3; ++j) {
      if (cut[j] && c.t_s >= t_off_s + run.period_s - 1e-9) {
        EXPECT_FALSE(c.bridge_on[j]) << "t = " << c.t_s << " j " << j;
      } else if (!cut[j] && c.t_s < t_end_s) {
        EXPECT_TRUE(c.bridge_on[j]) << "t = " << c.t_s << " j " << j << ": held with power";
        held_seen = true;
      }
    }
  }
  EXPECT_EQ(held_seen, any_held) << "the joints left powered were seen holding";

  // Latched with the condition gone, until the reset; the reset then succeeds.
  ASSERT_TRUE(run.released) << "the session ended before the condition was ended";
  ASSERT_TRUE(run.reset_t_s.has_value()) << "the session ended before the reset";
  if (e.reset_blocked_while_present) {
    EXPECT_TRUE(run.early_reset_tried);
    EXPECT_FALSE(run.early_reset) << "reset accepted while the condition was still present";
  }
  bool latched_after_release = false;
  for (const CycleTruth& c : run.truth) {
    if (c.t_s + 1e-9 < f.t_s) continue;
    if (c.t_s + 1e-9 < *run.reset_t_s) {
      EXPECT_TRUE(c.latched) << "t = " << c.t_s;
      if (c.t_s > run.t_released_s) latched_after_release = latched_after_release || c.latched;
    }
  }
  EXPECT_TRUE(latched_after_release);
  if (e.reset_stays_refused) {
    EXPECT_FALSE(run.reset_accepted) << "reset accepted while the condition is still there";
  } else {
    EXPECT_TRUE(run.reset_accepted) << "reset refused once the condition had gone";
  }
  for (const CycleTruth& c : run.truth) {
    if (c.t_s + 1e-9 < *run.reset_t_s) continue;
    EXPECT_EQ(c.state, e.reset_stays_refused ? SafetyState::kFault : SafetyState::kDisabled) << "t = " << c.t_s;
    // The reset comes between cycles: the next command is the first with the enable bits low.
    // A refused reset changes nothing: the joints held stay held until the observation ends.
    if (c.t_s + 1e-9 < *run.reset_t_s + run.period_s) continue;
    for (std::size_t j = 0; j < 3; ++j) {
      if (!e.reset_stays_refused || cut[j]) {
        EXPECT_FALSE(c.bridge_on[j]) << "t = " << c.t_s << " j " << j;
      }
    }
  }

  expect_never_past_hard_limits(run);
}

}  // namespace llrr::firmware::fault_test
