// The start of a session: enabling waits, for a bounded time, for every drive to show a
// healthy fresh sample. A drive whose first answers are late delays the start; one that
// never answers refuses it, and no drive is ever enabled meanwhile. Every refusal at the
// start names its cause; a drive fault or an over-current reading at power-up is also a
// recorded fault (summary.json's faults), never cleared unseen by the enable.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "firmware/app/session.h"
#include "tests/closed_loop/session_files.h"
#include "firmware/config/board_config.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

// Silences the knee drive's feedback from before the first cycle until cycle `restore_at`.
class SilentKneeAtStart final : public SessionProbe {
 public:
  explicit SilentKneeAtStart(std::uint64_t restore_at) : restore_at_(restore_at) {}
  void before_first_cycle(hal::PlantHardware* plant) noexcept override {
    if (plant != nullptr) plant->drop_feedback(1, true);
  }
  void cycle_done(std::uint64_t index, double, Supervisor&, hal::PlantHardware* plant) noexcept override {
    if (plant != nullptr && index + 1 == restore_at_) plant->drop_feedback(1, false);
  }

 private:
  std::uint64_t restore_at_;
};

SessionResult run(SessionProbe& probe, const std::string& out_dir = "") {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.probe = &probe;
  o.out_dir = out_dir;
  o.plots = false;
  return run_session(o);
}

// Sets a condition on the plant just before the first cycle (the drives are still disabled).
class AtPowerUp final : public SessionProbe {
 public:
  explicit AtPowerUp(std::function<void(hal::PlantHardware&)> set) : set_(std::move(set)) {}
  void before_first_cycle(hal::PlantHardware* plant) noexcept override {
    if (plant != nullptr) set_(*plant);
  }
  void cycle_done(std::uint64_t, double, Supervisor&, hal::PlantHardware*) noexcept override {}

 private:
  std::function<void(hal::PlantHardware&)> set_;
};

std::string out_dir(const std::string& name) { return test::fresh_out_dir("llrr_session_start_", name); }
using test::summary_of;

// Cycles until the first one in which any drive reports its bridge enabled (or all of them).
std::size_t first_enabled_cycle(const SessionResult& r) {
  for (std::size_t k = 0; k < r.telemetry.size(); ++k) {
    for (std::size_t j = 0; j < 3; ++j) {
      if ((r.telemetry[k].drive_status[j] & hal::status::kEnabled) != 0) return k;
    }
  }
  return r.telemetry.size();
}

TEST(SessionStart, LateFirstAnswersDelayTheEnableButDoNotRefuseIt) {
  SilentKneeAtStart probe(20);  // the knee drive's first 20 answers never arrive
  const SessionResult r = run(probe);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  EXPECT_TRUE(r.faults.empty());
  const std::size_t k = first_enabled_cycle(r);
  EXPECT_GE(k, 20u) << "a drive was enabled while the knee's feedback was missing";
  EXPECT_LT(k, 100u);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(r.telemetry[i].duty[j], 0.0f) << "cycle " << i;
  }
}

TEST(SessionStart, ADriveThatNeverAnswersRefusesTheStartAndNothingMoves) {
  SilentKneeAtStart probe(std::numeric_limits<std::uint64_t>::max());
  const SessionResult r = run(probe);
  EXPECT_EQ(r.end, SessionEnd::kRefused) << r.reason;
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.reason, "drive enable refused: no feedback from the knee drive");
  // A silent drive at rest is not a fault: nothing was powered, nothing to record.
  EXPECT_TRUE(r.faults.empty());
  // Not before the start timeout (0.1 s at 1 kHz): a late answer alone must not refuse.
  EXPECT_GE(r.cycles, 100u) << r.reason;
  EXPECT_LE(r.cycles, 102u) << "refused at the start timeout, not later";
  EXPECT_EQ(first_enabled_cycle(r), r.telemetry.size()) << "a drive was enabled";
  for (const TelemetryRecord& t : r.telemetry) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(t.duty[j], 0.0f) << "t = " << t.t_s;
  }
}

// Refused at once, before any drive was enabled or any duty sent.
void expect_refused_at_once(const SessionResult& r) {
  EXPECT_EQ(r.end, SessionEnd::kRefused) << r.reason;
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.final_state, SafetyState::kFault) << "the fault stays latched";
  EXPECT_EQ(r.cycles, 1u) << "the first cycle saw it";
  EXPECT_EQ(first_enabled_cycle(r), r.telemetry.size()) << "a drive was enabled";
  for (const TelemetryRecord& t : r.telemetry) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(t.duty[j], 0.0f) << "t = " << t.t_s;
  }
}

TEST(SessionStart, DriveFaultAtPowerUpIsRecordedAndRefusesTheEnableNamingIt) {
  // Before this was checked, the enable's rising edge cleared the drive's sticky fault bits
  // and the session ran as if nothing had happened.
  AtPowerUp probe([](hal::PlantHardware& p) { p.set_drive_fault(1, hal::drive_fault::kOvertemperature); });
  const std::string dir = out_dir("drive_fault");
  const SessionResult r = run(probe, dir);
  expect_refused_at_once(r);
  EXPECT_EQ(r.reason,
            "drive enable refused: fault latched: the knee drive reports a fault: overtemperature, drive fault bits "
            "0x0002 (fault drive-fault, code 30)");
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_EQ(r.faults[0].code, FaultCode::kDriveFault);
  EXPECT_EQ(r.faults[0].joint, 1);
  EXPECT_EQ(r.faults[0].value, static_cast<double>(hal::drive_fault::kOvertemperature));
  EXPECT_EQ(r.faults[0].t_s, 0.0);
  // The record on disk says the same.
  const nlohmann::json j = summary_of(dir);
  EXPECT_EQ(j["end"], "refused");
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["reason"], r.reason);
  ASSERT_EQ(j["faults"].size(), 1u);
  EXPECT_EQ(j["faults"][0]["code"], 30);
  EXPECT_EQ(j["faults"][0]["name"], "drive-fault");
  EXPECT_EQ(j["faults"][0]["joint"], "knee");
  EXPECT_EQ(j["faults"][0]["value"], hal::drive_fault::kOvertemperature);
}

TEST(SessionStart, OvercurrentReadingAtPowerUpIsRecordedAndRefusesTheEnableNamingIt) {
  const double limit_A = load_board_config(kBoard).limits.joints[0].current_max_A;
  const double reading_A = 1.5 * limit_A;
  AtPowerUp probe([reading_A](hal::PlantHardware& p) { p.force_current_reading(0, reading_A); });
  const std::string dir = out_dir("overcurrent");
  const SessionResult r = run(probe, dir);
  expect_refused_at_once(r);
  char expected[200];
  std::snprintf(expected, sizeof expected,
                "drive enable refused: fault latched: over-current on the hip: %.3g A measured, limit %.3g A "
                "(fault overcurrent, code 20)",
                reading_A, limit_A);
  EXPECT_EQ(r.reason, expected);
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_EQ(r.faults[0].code, FaultCode::kOvercurrent);
  EXPECT_EQ(r.faults[0].joint, 0);
  EXPECT_NEAR(r.faults[0].value, reading_A, 0.01);  // the sensor's resolution
  const nlohmann::json j = summary_of(dir);
  ASSERT_EQ(j["faults"].size(), 1u);
  EXPECT_EQ(j["faults"][0]["code"], 20);
  EXPECT_EQ(j["faults"][0]["joint"], "hip");
}

TEST(SessionStart, EstopAtPowerUpRefusesTheEnableNamingIt) {
  AtPowerUp probe([](hal::PlantHardware& p) { p.set_estop(true); });
  const SessionResult r = run(probe);
  expect_refused_at_once(r);
  EXPECT_EQ(r.reason, "drive enable refused: fault latched: the e-stop is pressed (fault estop, code 50)");
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_EQ(r.faults[0].code, FaultCode::kEstop);
}

TEST(SessionStart, LimbOutsideItsSoftLimitsRefusesTheEnableNamingTheJoint) {
  // The standing knee rests at 0 deg; a board whose knee range ends at -11.5 deg cannot start.
  SessionOptions o;
  o.board_path = kBoard;
  o.duration_s = 0.5;  // hold only
  o.edit_board = [](BoardConfig& b) {
    b.limits.joints[1].soft_max_rad = -0.2;
    b.session_end.rest_pose_rad = std::array<double, 3>{-1.5708, -0.3, 0.733};  // inside, so the start decides
  };
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused) << r.reason;
  EXPECT_EQ(r.reason.rfind("drive enable refused: the knee is outside its soft limits: ", 0), 0u) << r.reason;
  EXPECT_NE(r.reason.find("allowed [-120.0, -11.5] deg"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.faults.empty()) << "a limb out of range while disabled is not a fault";
  EXPECT_EQ(first_enabled_cycle(r), r.telemetry.size()) << "a drive was enabled";
}

}  // namespace
}  // namespace llrr::firmware
