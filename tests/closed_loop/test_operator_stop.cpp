// An operator's stop (llrr-firmware: SIGINT / SIGTERM): the first ends the session with a
// controlled stop and then the drives off (stop category 1), end "stopped", exit 4; a second
// powers the drives off at once (category 0). In the nominal world, true angles from the plant.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"
#include "tests/support/board_text.h"
#include "tests/support/run_command.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

// Raises the signal count at given loop times (as the handler would between cycles) and
// records, every cycle, the supervisor's state, the bridges and the plant's true motion.
class Operator final : public SessionProbe {
 public:
  std::vector<double> signal_at_s;
  std::atomic<int> signals{0};
  struct Row {
    double t_s;
    SafetyState state;
    bool any_bridge_on;
    std::array<double, 3> q_rad, qd_rad_s;
  };
  std::vector<Row> rows;
  Operator() { rows.reserve(20000); }
  void cycle_done(std::uint64_t, double t_s, Supervisor& sup, hal::PlantHardware* plant) noexcept override {
    int n = 0;
    for (double t : signal_at_s) n += t_s + 1e-9 >= t ? 1 : 0;
    signals.store(n);
    if (plant == nullptr || rows.size() == rows.capacity()) return;
    Row r{t_s, sup.state(), false, {}, {}};
    for (std::size_t j = 0; j < 3; ++j) {
      r.any_bridge_on = r.any_bridge_on || plant->bridge_on(j);
      r.q_rad[j] = plant->plant().state().q_rad[static_cast<Eigen::Index>(j)];
      r.qd_rad_s[j] = plant->plant().state().qd_rad_s[static_cast<Eigen::Index>(j)];
    }
    rows.push_back(r);
  }
};

SessionResult run_with(Operator& op) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.probe = &op;
  o.stop_signals = &op.signals;
  return run_session(o);
}

TEST(OperatorStop, ASignalEndsTheSessionWithAControlledStopThenTheDrivesOff) {
  Operator op;
  op.signal_at_s = {2.0};  // the knee mid-sweep
  const SessionResult r = run_with(op);
  ASSERT_EQ(r.end, SessionEnd::kStopped) << r.reason;
  EXPECT_EQ(r.exit_code(), 4);
  EXPECT_EQ(std::string(session_end_name(r.end)), "stopped");
  EXPECT_NE(r.reason.find("stop category 1"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.faults.empty());
  EXPECT_EQ(r.final_state, SafetyState::kDisabled);
  // It went through STOPPING with power on, and the bridges went off only after it.
  double t_stopping = -1.0, t_off = -1.0;
  for (const auto& row : op.rows) {
    if (t_stopping < 0.0 && row.state == SafetyState::kStopping) t_stopping = row.t_s;
    if (t_stopping >= 0.0 && t_off < 0.0 && !row.any_bridge_on) t_off = row.t_s;
  }
  ASSERT_GE(t_stopping, 2.0);
  EXPECT_LE(t_stopping, 2.0 + 0.0025) << "the stop began within two cycles of the signal";
  ASSERT_GT(t_off, t_stopping);
  // When the bridges went off the leg was at rest (the controlled stop brought it there).
  for (const auto& row : op.rows) {
    if (std::fabs(row.t_s - t_off) > 1e-9) continue;
    for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(std::fabs(row.qd_rad_s[j]), 0.05) << "joint " << j;
  }
  // The rest of the exercise never ran: the knee did not reach its 60 deg.
  EXPECT_LT(r.max_abs_angle_deg[1], 55.0);
}

TEST(OperatorStop, ASecondSignalPowersTheDrivesOffAtOnce) {
  Operator op;
  op.signal_at_s = {2.0, 2.05};  // the second while the controlled stop is still braking
  const SessionResult r = run_with(op);
  ASSERT_EQ(r.end, SessionEnd::kStopped) << r.reason;
  EXPECT_EQ(r.exit_code(), 4);
  EXPECT_NE(r.reason.find("stop category 0"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.faults.empty());
  // Bridges off within two cycles of the second signal (the cycle that reads it, the next
  // that commands it), and never on again.
  bool on_after = false;
  for (const auto& row : op.rows) {
    if (row.t_s > 2.05 + 0.0025) on_after = on_after || row.any_bridge_on;
  }
  EXPECT_FALSE(on_after);
}

TEST(OperatorStop, BeforeTheDrivesAreOnNothingIsEnabled) {
  Operator op;
  op.signal_at_s = {0.0};
  const SessionResult r = run_with(op);
  EXPECT_EQ(r.end, SessionEnd::kStopped) << r.reason;
  for (const auto& row : op.rows) EXPECT_FALSE(row.any_bridge_on) << "t = " << row.t_s;
}

// The binary: a real SIGINT to a real-time session (coreutils `timeout` sends it after 1 s and
// passes the exit status on; --foreground: to the child only, not again to its process group).
// The session then ends as every session does, with the ~6 s rest move and lowering on the real
// clock: on a copy of the board whose overrun rules a loaded machine cannot trip (the overruns
// are not the question here).
TEST(OperatorStop, SigintToLlrrFirmwareExits4AndTheSummarySaysStopped) {
  const auto out = std::filesystem::path(::testing::TempDir()) / "llrr_operator_sigint";
  std::filesystem::remove_all(out);
  const std::string text = llrr::test::without_overrun_faults(llrr::test::sim_board_text());
  const auto board = std::filesystem::path(::testing::TempDir()) / "llrr_operator_sigint_board.yaml";
  std::ofstream(board) << text;
  const auto r = llrr::test::run_command("timeout --foreground --preserve-status -s INT 1 " + std::string(LLRR_BIN_DIR) +
                                         "/llrr-firmware --board " + board.string() +
                                         " --exercise cpm-knee --realtime --no-plots --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("session stopped: stopped by a signal"), std::string::npos) << r.err;
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["end"], "stopped");
  EXPECT_EQ(j["exit_code"], 4);
}

}  // namespace
}  // namespace llrr::firmware
