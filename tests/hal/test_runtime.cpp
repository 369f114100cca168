#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/sim_board_files.h"
#include "firmware/app/backend_factory.h"
#include "firmware/app/injection.h"
#include "firmware/app/session.h"
#include "firmware/config/board_config.h"
#include "firmware/loop/cycle_stats.h"
#include "firmware/loop/monotonic_clock.h"
#include "firmware/loop/virtual_clock.h"
#include "firmware/telemetry/spsc_ring.h"
#include "firmware/telemetry/telemetry_csv.h"
#include "tests/support/real_clock_board.h"

namespace llrr::firmware {
namespace {

const std::string kSimBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

TEST(VirtualClock, SleepSetsTimeAndAdvanceChargesCompute) {
  VirtualClock c(5);
  EXPECT_EQ(c.now(), 5);
  c.sleep_until(1000);
  EXPECT_EQ(c.now(), 1000);
  c.sleep_until(500);  // in the past: returns at once, time never goes back
  EXPECT_EQ(c.now(), 1000);
  c.advance(1500);
  EXPECT_EQ(c.now(), 2500);
}

TEST(MonotonicClock, SleepsUntilAnAbsoluteTime) {
  MonotonicClock c;
  const hal::TimeNs t0 = c.now();
  c.sleep_until(t0 + 2'000'000);
  EXPECT_GE(c.now(), t0 + 2'000'000);
}

// Stalls chosen cycles on the monotonic clock for 2.5 periods from their wake-up, and keeps
// what the loop cannot report itself: every cycle's start and each stall's end.
class StallingHook final : public CycleHook {
 public:
  StallingHook(std::vector<std::uint64_t> stall_at, hal::TimeNs period_ns)
      : stall_at_(std::move(stall_at)), period_ns_(period_ns) {
    t_s_.reserve(10000);
  }
  void before_cycle(std::uint64_t index, double t_s) noexcept override {
    // now >= the loop's start, so times measured from t0_ns_ are never early.
    if (index == 0) t0_ns_ = clock_.now();
    wake_ns_ = t0_ns_ + static_cast<hal::TimeNs>(std::llround(t_s * 1e9));
    if (t_s_.size() < t_s_.capacity()) t_s_.push_back(t_s);
  }
  void after_cycle(std::uint64_t index) noexcept override {
    for (std::size_t i = 0; i < stall_at_.size(); ++i) {
      if (stall_at_[i] != index) continue;
      const hal::TimeNs until = wake_ns_ + period_ns_ * 5 / 2;
      clock_.sleep_until(until);
      stall_end_s_[i] = static_cast<double>(clock_.now() - t0_ns_) * 1e-9;
    }
  }
  std::vector<std::uint64_t> stall_at_;
  std::array<double, 8> stall_end_s_{};
  std::vector<double> t_s_;  // each cycle's loop time, as the loop passed it

 private:
  MonotonicClock clock_;
  hal::TimeNs period_ns_;
  hal::TimeNs t0_ns_ = 0;
  hal::TimeNs wake_ns_ = 0;
};

// The overrun path on the real clock: a cycle that runs 2.5 periods long is counted, the next
// cycle starts at once, and the loop skips the slots it lost (no catch-up burst): the cycle
// after that waits for the first period boundary past the stall. Only properties that hold
// on any machine slower than expected are asserted (extra overruns only add skips).
TEST(ControlLoop, OverrunOnTheMonotonicClockIsCountedAndSkipsToTheNextPeriodBoundary) {
  const BoardConfig board = load_board_config(kSimBoard);
  const double period_s = 1.0 / board.loop.rate_hz;
  const auto period_ns = static_cast<hal::TimeNs>(std::llround(1e9 * period_s));
  StallingHook hook({50, 150}, period_ns);
  SessionOptions o;
  o.board_path = kSimBoard;
  o.duration_s = 0.3;  // a hold: the stalls are all this test is about
  o.realtime = true;
  // A loaded machine may add overruns of its own; they must not end the session early.
  o.edit_board = [](BoardConfig& b) {
    llrr::test::relax_for_real_clock(b);
  };
  o.test_hook = &hook;
  const SessionResult r = run_session(o);
  ASSERT_TRUE(r.realtime);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  ASSERT_EQ(r.telemetry.size(), r.cycles);
  ASSERT_EQ(hook.t_s_.size(), r.cycles);
  ASSERT_GT(r.cycles, 152u);

  std::uint64_t flagged = 0;
  for (const TelemetryRecord& t : r.telemetry) flagged += t.overrun ? 1 : 0;
  EXPECT_EQ(flagged, r.overruns) << "the count and the records agree";
  EXPECT_GE(r.overruns, 2u);
  const double eps = 1e-9;
  for (std::size_t i = 0; i < hook.stall_at_.size(); ++i) {
    const auto k = static_cast<std::size_t>(hook.stall_at_[i]);
    const double end = hook.stall_end_s_[i];
    EXPECT_TRUE(r.telemetry[k].overrun) << "stalled cycle " << k;
    EXPECT_GE(end - hook.t_s_[k], 2.5 * period_s - eps);
    // Cycle k+1 was due before the stall ended: it starts without sleeping, after it.
    EXPECT_GE(hook.t_s_[k + 1], end - eps) << k;
    // Cycle k+2 starts on the grid again: not before the first boundary after the stall.
    const double boundary = (std::floor(end / period_s + eps) + 1.0) * period_s;
    EXPECT_GE(hook.t_s_[k + 2], boundary - eps) << "catch-up burst after cycle " << k;
  }
  // Each cycle starts no earlier than its slot on the absolute grid, and every stall lost at
  // least one slot (2.5 periods long: the next slot but one at the earliest).
  std::size_t lost = 0;
  for (std::size_t k = 0; k < hook.t_s_.size(); ++k) {
    if (k > hook.stall_at_[0]) lost = 1;
    if (k > hook.stall_at_[1]) lost = 2;
    ASSERT_GE(hook.t_s_[k], static_cast<double>(k + lost) * period_s - eps) << "cycle " << k;
  }
}

TEST(DurationHistogram, PercentilesAreBinEdgesAndMaxIsExact) {
  DurationHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i * 1'000 - 500);  // 0.5 us .. 99.5 us
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.percentile(0.5), 50'000);
  EXPECT_EQ(h.percentile(0.99), 99'000);
  EXPECT_EQ(h.max(), 99'500);
  h.add(50'000'000);  // beyond the bins: overflow, still the exact max
  EXPECT_EQ(h.percentile(1.0), 50'000'000);
}

TEST(SpscRing, FullRingDropsAndCountsWithoutBlocking) {
  SpscRing<int> r(5);  // rounds up to 8
  EXPECT_EQ(r.capacity(), 8u);
  int pushed = 0;
  for (int i = 0; i < 20; ++i) pushed += r.push(i) ? 1 : 0;
  EXPECT_EQ(pushed, 8);
  EXPECT_EQ(r.dropped(), 12u);
  int v = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);  // FIFO, the oldest kept
  }
  EXPECT_FALSE(r.pop(v));
}

TEST(TelemetryCsv, HeaderNamesCarryUnits) {
  const std::string h = telemetry_csv_header();
  EXPECT_EQ(h.rfind("t_s,state,", 0), 0u);
  for (const char* col : {"q_ref1_rad", "q3_rad", "qd2_rad_s", "i1_A", "u3_V", "duty2", "fault_bits"}) {
    EXPECT_NE(h.find(col), std::string::npos) << col;
  }
}

TEST(BoardConfig, SimBoardLoadsInSiUnits) {
  const BoardConfig b = load_board_config(kSimBoard);
  EXPECT_EQ(b.board, "sim");
  EXPECT_EQ(b.backend.type, "plant");
  EXPECT_DOUBLE_EQ(b.loop.rate_hz, 1000.0);
  EXPECT_NEAR(b.limits.joints[1].soft_min_rad, -120.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.controller.supply_V, b.supply_V);
  EXPECT_DOUBLE_EQ(b.estimator.gear_ratio[0], b.robot.drives[0].gear_ratio);
}

std::string board_with(const std::string& from, const std::string& to) {
  std::ifstream in(kSimBoard);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  // One folder per edit: ctest runs these cases in parallel processes.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("llrr_test_runtime_" + std::to_string(std::hash<std::string>{}(s)));
  llrr::test::copy_sim_board_files(dir);
  const auto path = dir / "board.yaml";
  std::ofstream(path) << s;
  return path.string();
}

void expect_refused(const std::string& path, const std::vector<std::string>& parts) {
  try {
    load_board_config(path);
    FAIL() << "accepted";
  } catch (const sim::yaml::ConfigError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(BoardConfig, ErrorsNameFileKeyValueAndRange) {
  expect_refused(board_with("rate_hz: 1000", "rate_hz: 5"), {"board.yaml", "loop.rate_hz", "5", "50"});
  expect_refused(board_with("rate_hz: 1000", "rate_hz: 1000\n  rate_Hz: 2"), {"loop.rate_Hz", "unknown key"});
  expect_refused(board_with("type: plant", "type: can"), {"backend.type", "can", "plant"});
  expect_refused(board_with("direction: [1, 1, 1]", "direction: [1, 0, 1]"), {"encoders.direction"});
  expect_refused(board_with("soft_min_deg: -120", "soft_min_deg: -130"), {"limits.knee.soft_min_deg"});
}

// The overrun policy's window (M of W) and the stale timeout against the loop's period.
TEST(BoardConfig, TimingPolicyIsCheckedAgainstItselfAndTheLoopPeriod) {
  const BoardConfig b = load_board_config(board_with("max_consecutive_overruns: 5",
                                                     "max_consecutive_overruns: 5\n  max_overruns_in_window: 20\n"
                                                     "  overrun_window_cycles: 2000"));
  EXPECT_EQ(b.limits.max_overruns_in_window, 20);
  EXPECT_EQ(b.limits.overrun_window_cycles, 2000);
  const BoardConfig d = load_board_config(kSimBoard);  // the defaults: 10 in 1000
  EXPECT_EQ(d.limits.max_overruns_in_window, 10);
  EXPECT_EQ(d.limits.overrun_window_cycles, 1000);
  expect_refused(board_with("max_consecutive_overruns: 5",
                            "max_consecutive_overruns: 5\n  max_overruns_in_window: 20\n  overrun_window_cycles: 10"),
                 {"loop.max_overruns_in_window = 20", "more than the window's overrun_window_cycles (10)"});
  expect_refused(board_with("max_consecutive_overruns: 5", "max_consecutive_overruns: 5\n  overrun_window_cycles: 5000"),
                 {"loop.overrun_window_cycles", "5000", "4096"});
  expect_refused(board_with("stale_timeout_ms: 3", "stale_timeout_ms: 1.5"),
                 {"limits.stale_timeout_ms = 1.5", "under two loop periods (2 x 1 ms at loop.rate_hz 1000)"});
  // At 500 Hz the same 3 ms is under two periods of 2 ms.
  expect_refused(board_with("rate_hz: 1000", "rate_hz: 500"), {"limits.stale_timeout_ms = 3", "2 x 2 ms"});
}

TEST(BoardConfig, SocketcanSectionIsKeptUnreadForItsBackend) {
  const std::string path =
      board_with("  type: plant\n", "  type: socketcan\n  socketcan: {iface: vcan0, can: can.yaml, bogus: 1}\n");
  // The board loader accepts it (even `bogus`: that section is the backend loader's to check).
  const BoardConfig b = load_board_config(path);
  EXPECT_EQ(b.backend.type, "socketcan");
  ASSERT_TRUE(b.backend.socketcan.has_value());
  EXPECT_TRUE(b.backend.socketcan->has("iface"));
  EXPECT_TRUE(b.backend.socketcan->has("bogus"));
  // And a socketcan board without its section is refused by name.
  expect_refused(board_with("  type: plant\n", "  type: socketcan\n"), {"backend.socketcan", "required"});
}

TEST(Injection, ParsesEveryForm) {
  const Injection a = parse_injection("encoder-jump:knee@1.5");
  EXPECT_EQ(a.kind, InjectionKind::kEncoderJump);
  EXPECT_EQ(a.joint, 1);
  EXPECT_DOUBLE_EQ(a.t_s, 1.5);
  EXPECT_EQ(parse_injection("encoder-freeze:hip@0").joint, 0);
  EXPECT_EQ(parse_injection("drive-fault:ankle@2").kind, InjectionKind::kDriveFault);
  EXPECT_EQ(parse_injection("overcurrent:hip@2").kind, InjectionKind::kOvercurrent);
  const Injection e = parse_injection("estop@3");
  EXPECT_EQ(e.kind, InjectionKind::kEstop);
  EXPECT_EQ(e.joint, -1);
  const Injection o = parse_injection("overruns:7@0.25");
  EXPECT_EQ(o.count, 7);
  const Injection sl = parse_injection("stall:100.5@2");
  EXPECT_EQ(sl.kind, InjectionKind::kStall);
  EXPECT_DOUBLE_EQ(sl.value_deg, 100.5);  // ms
  for (const char* bad : {"stall:0@1", "stall:-5@1", "stall:20000@1", "stall:abc@1", "stall@1"}) {
    EXPECT_THROW(parse_injection(bad), std::invalid_argument) << bad;
  }
  const Injection st = parse_injection("joint-sensor-stuck:ankle@0.5");
  EXPECT_EQ(st.kind, InjectionKind::kJointSensorStuck);
  EXPECT_EQ(st.joint, 2);
  EXPECT_DOUBLE_EQ(st.t_s, 0.5);
  const Injection jj = parse_injection("joint-sensor-jump:knee:-3.5@2");
  EXPECT_EQ(jj.kind, InjectionKind::kJointSensorJump);
  EXPECT_EQ(jj.joint, 1);
  EXPECT_DOUBLE_EQ(jj.value_deg, -3.5);
  EXPECT_DOUBLE_EQ(jj.t_s, 2.0);
  const Injection nb = parse_injection("joint-sensor-noise:hip:0.5@1");
  EXPECT_EQ(nb.kind, InjectionKind::kJointSensorNoise);
  EXPECT_EQ(nb.joint, 0);
  EXPECT_DOUBLE_EQ(nb.value_deg, 0.5);
  EXPECT_DOUBLE_EQ(nb.duration_s, 0.1);  // the default burst
  EXPECT_DOUBLE_EQ(parse_injection("joint-sensor-noise:hip:2:0.25@1").duration_s, 0.25);
  EXPECT_STREQ(injection_kind_name(nb.kind), "joint-sensor-noise");
  EXPECT_STREQ(injection_kind_name(jj.kind), "joint-sensor-jump");
  EXPECT_STREQ(injection_kind_name(st.kind), "joint-sensor-stuck");
  const PatientTorque p = parse_patient_torque("knee:-4.5@2");
  EXPECT_EQ(p.joint, 1);
  EXPECT_DOUBLE_EQ(p.torque_Nm, -4.5);
  EXPECT_DOUBLE_EQ(p.t_s, 2.0);
}

TEST(Injection, RefusesBadSpecsClearly) {
  for (const char* bad : {"encoder-jump:elbow@1", "encoder-jump:knee", "encoder-jump:knee@x", "estop:hip@1",
                          "overruns:0@1", "overruns:2.5@1", "melt:knee@1", "drive-fault:knee@-1"}) {
    try {
      parse_injection(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  // The joint-sensor faults: each refusal says what is wrong, with the spec.
  const std::pair<const char*, const char*> sensor_cases[] = {
      {"joint-sensor-stuck:toe@1", "joint 'toe' is not hip, knee or ankle"},
      {"joint-sensor-stuck:knee:5@1", "joint 'knee:5' is not hip, knee or ankle"},
      {"joint-sensor-stuck:knee@-2", "time '-2' is negative"},
      {"joint-sensor-jump:knee@1", "joint-sensor-jump needs DEG after the joint"},
      {"joint-sensor-jump:knee:abc@1", "angle 'abc' is not a number"},
      {"joint-sensor-jump:knee:nan@1", "angle 'nan' is not a finite number"},
      {"joint-sensor-jump:knee:0@1", "jump '0' is not a non-zero angle within +-180 deg"},
      {"joint-sensor-jump:knee:200@1", "jump '200' is not a non-zero angle within +-180 deg"},
      {"joint-sensor-jump:knee:5:1@1", "joint-sensor-jump takes JOINT:DEG only"},
      {"joint-sensor-jump:elbow:5@1", "joint 'elbow' is not hip, knee or ankle"},
      {"joint-sensor-noise:hip@1", "joint-sensor-noise needs DEG after the joint"},
      {"joint-sensor-noise:hip:-1@1", "noise '-1' is not in (0, 90] deg"},
      {"joint-sensor-noise:hip:0@1", "noise '0' is not in (0, 90] deg"},
      {"joint-sensor-noise:hip:1:0@1", "duration '0' is not in (0, 3600] s"},
      {"joint-sensor-noise:hip:1:x@1", "duration 'x' is not a number"},
  };
  for (const auto& [spec, why] : sensor_cases) {
    try {
      parse_injection(spec);
      ADD_FAILURE() << "accepted " << spec;
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(std::string("--inject '") + spec + "': " + why, 0), 0u) << m;
      EXPECT_NE(m.find("joint-sensor-jump:JOINT:DEG@T"), std::string::npos) << m;  // the forms allowed
    }
  }
  EXPECT_THROW(parse_patient_torque("knee:5"), std::invalid_argument);
  EXPECT_THROW(parse_patient_torque("toe:5@1"), std::invalid_argument);
  EXPECT_THROW(parse_patient_torque("knee:500@1"), std::invalid_argument);
}

}  // namespace
}  // namespace llrr::firmware
