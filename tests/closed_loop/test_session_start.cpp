// The start of a session: enabling waits, for a bounded time, for every drive to show a
// healthy fresh sample. A drive whose first answers are late delays the start; one that
// never answers refuses it, and no drive is ever enabled meanwhile.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "firmware/app/session.h"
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

SessionResult run(SessionProbe& probe) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.probe = &probe;
  return run_session(o);
}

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
  EXPECT_NE(r.end, SessionEnd::kCompleted);
  EXPECT_NE(r.exit_code(), 0);
  // Not before the start timeout (0.1 s at 1 kHz): a late answer alone must not refuse.
  EXPECT_GE(r.cycles, 100u) << r.reason;
  EXPECT_EQ(first_enabled_cycle(r), r.telemetry.size()) << "a drive was enabled";
  for (const TelemetryRecord& t : r.telemetry) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(t.duty[j], 0.0f) << "t = " << t.t_s;
  }
}

}  // namespace
}  // namespace llrr::firmware
