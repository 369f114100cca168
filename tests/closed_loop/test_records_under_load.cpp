// The telemetry writer keeps up on this 2-core machine under load: a real-time session of the
// shipped sim board, longer than its ring holds (so a writer that fell behind would have to
// drop), while two busy processes load both cores, loses no record.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/run_command.h"
#include "tests/support/board_text.h"
#include "tests/support/sim_board_files.h"

namespace {

namespace fs = std::filesystem;

// Busy processes for the test's duration; killed (by their pid) when it ends.
class CpuLoad {
 public:
  explicit CpuLoad(int processes) {
    for (int i = 0; i < processes; ++i) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        volatile unsigned long spin = 0;
        for (;;) spin = spin + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~CpuLoad() {
    for (pid_t pid : pids_) ::kill(pid, SIGKILL);
    for (pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
  }
  std::size_t size() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

TEST(RecordsUnderLoad, ARealTimeSessionOfTheShippedBoardDropsNothingWithBothCoresBusy) {
  const fs::path dir = fs::path(::testing::TempDir()) / "llrr_records_under_load";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A slow knee flexion, 0 -> 20 -> 0 deg at 4 deg/s: 11 s at 1 kHz, more records than the
  // board's ring of 8192. Slow, because this machine can stall even a SCHED_FIFO loop for
  // ~0.1 s under load; at 30 deg/s that is a jump the supervisor rightly calls a fault.
  const fs::path exercise = dir / "cpm-knee-slow.yaml";
  std::ofstream(exercise) << "name: cpm-knee-slow\ntype: cpm\njoint: knee\nfrom_deg: 0\nto_deg: 20\n"
                             "speed_deg_s: 4\nrepetitions: 1\nhold_s: 0.5\n";
  // The shipped board, but with overrun rules that a loaded (or instrumented, slower) build
  // cannot trip: the timing policy has its own tests; here the record is the question.
  llrr::test::copy_sim_board_files(dir / "board");
  std::ofstream(dir / "board" / "board.yaml")
      << llrr::test::without_overrun_faults(llrr::test::read_all(std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml"));
  const std::string board = (dir / "board" / "board.yaml").string();
  llrr::test::CommandResult r;
  {
    CpuLoad load(2);
    ASSERT_EQ(load.size(), 2u);
    r = llrr::test::run_command(std::string(LLRR_BIN_DIR) + "/llrr-firmware --board " + board + " --exercise " +
                                exercise.string() + " --realtime --no-plots --out " + (dir / "out").string());
  }
  // What this test is about is the record, not the session's end. A loop stall of ~0.1 s on
  // this VM can still end the session in a limit fault (exit 2; the timing policy's concern,
  // firmware/safety/README.md); its telemetry must be just as complete. A loss would be exit 5.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 2) << r.out << r.err;
  std::ifstream in(dir / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  // Inconclusive unless the session outran the ring: a writer that fell behind would then drop.
  ASSERT_GT(j["cycles"].get<int>(), j["telemetry"]["ring_capacity"].get<int>()) << r.out << r.err;
  EXPECT_EQ(j["telemetry"]["dropped"], 0);
  EXPECT_EQ(j["telemetry"]["written"], j["cycles"]);
  std::ifstream csv(dir / "out" / "telemetry.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, j["cycles"].get<std::size_t>() + 1);
}

}  // namespace
