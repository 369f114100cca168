// Records are never silently lost: a ring too small for its writer says so in summary.json,
// on the console and with exit 5; the seconds around a fault are kept whatever the ring
// dropped; virtual time waits for the writer instead of dropping; an output that cannot be
// written is exit 3 naming the path and the reason, with nothing partial under its name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/support/board_text.h"
#include "tests/support/sim_board_files.h"
#include "firmware/app/session.h"
#include "firmware/app/session_report.h"
#include "tests/support/run_command.h"
#include "tests/support/real_clock_board.h"

namespace llrr::firmware {
namespace {

namespace fs = std::filesystem;
const std::string kBin = std::string(LLRR_BIN_DIR) + "/llrr-firmware";
const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("llrr_records_" + name);
  fs::remove_all(d);
  return d;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::size_t data_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n == 0 ? 0 : n - 1;
}

// Nothing of a temporary ("NAME.tmp.PID.N") may survive a session, failed or not.
void expect_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// The shipped sim board with another ring size, next to a copy of its robot description.
std::string board_with_ring(const fs::path& dir, std::size_t ring) {
  llrr::test::copy_sim_board_files(dir);
  // On the real clock a loaded (or instrumented, slower) build overruns; the records are the
  // question here, the overrun rules have their own tests, so neither may end the session.
  const std::string text = llrr::test::without_overrun_faults(llrr::test::edited(
      llrr::test::read_all(kBoard), "ring_capacity: 8192", "ring_capacity: " + std::to_string(ring)));
  std::ofstream(dir / "board.yaml") << text;
  return (dir / "board.yaml").string();
}

SessionOptions stalled_ring_of_two(const std::string& exercise) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = exercise;
  o.plots = false;
  o.edit_board = [](BoardConfig& b) {
    b.telemetry_ring_capacity = 2;
    // Real-clock runs: a loaded machine's overruns are not the question (see board_with_ring).
    llrr::test::relax_for_real_clock(b);
  };
  o.stall_telemetry_consumer = true;
  return o;
}

TEST(Records, ALossIsReportedInTheSummaryOnTheConsoleAndWithExit5) {
  SessionOptions o = stalled_ring_of_two("cpm-knee");
  o.duration_s = 1.0;
  o.out_dir = fresh_dir("loss").string();
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kTelemetryLost) << r.reason;
  EXPECT_EQ(r.exit_code(), 5);
  EXPECT_EQ(r.telemetry_written, 2u);
  EXPECT_EQ(r.telemetry_dropped, r.cycles - 2);
  ASSERT_EQ(r.telemetry_dropped_intervals.size(), 1u);
  EXPECT_DOUBLE_EQ(r.telemetry_dropped_intervals[0].t_first_s, 0.002);  // the third record on
  EXPECT_DOUBLE_EQ(r.telemetry_dropped_intervals[0].t_last_s, r.duration_s);
  EXPECT_NE(r.reason.find(std::to_string(r.cycles - 2) + " of " + std::to_string(r.cycles) + " telemetry records lost"),
            std::string::npos)
      << r.reason;

  const nlohmann::json j = read_json(fs::path(o.out_dir) / "summary.json");
  EXPECT_EQ(j["end"], "telemetry-lost");
  EXPECT_EQ(j["exit_code"], 5);
  EXPECT_EQ(j["telemetry"]["written"], 2);
  EXPECT_EQ(j["telemetry"]["dropped"], r.cycles - 2);
  ASSERT_EQ(j["telemetry"]["dropped_intervals"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["telemetry"]["dropped_intervals"][0][0].get<double>(), 0.002);
  EXPECT_EQ(j["telemetry"]["dropped_intervals"][0][2], r.cycles - 2);
  EXPECT_EQ(data_rows(fs::path(o.out_dir) / "telemetry.csv"), 2u);
  EXPECT_NE(format_session_report(r).find("TELEMETRY LOST: "), std::string::npos) << format_session_report(r);
}

TEST(Records, TheFaultWindowIsCompleteWhenTheRingOverflows) {
  // The same session twice in virtual time (deterministic): once with every record, once
  // with a ring of two and a stalled writer. The fault window must hold exactly the first
  // run's records from 2 s before the fault to the end.
  SessionOptions full;
  full.board_path = kBoard;
  full.exercise = "cpm-knee";
  full.plots = false;
  full.injections.push_back(parse_injection("encoder-jump:knee@2.5"));
  const SessionResult ref = run_session(full);
  ASSERT_EQ(ref.end, SessionEnd::kFault) << ref.reason;
  ASSERT_EQ(ref.telemetry_dropped, 0u);
  ASSERT_EQ(ref.telemetry.size(), ref.cycles);

  SessionOptions o = stalled_ring_of_two("cpm-knee");
  o.injections = full.injections;
  o.out_dir = fresh_dir("fault_window").string();
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;  // a fault keeps its exit code
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_EQ(r.cycles, ref.cycles);
  EXPECT_EQ(r.telemetry_dropped, r.cycles - 2);

  // The fault's first record: the first with a fault bit.
  std::size_t k_fault = 0;
  while (k_fault < ref.telemetry.size() && ref.telemetry[k_fault].fault_bits == 0) ++k_fault;
  ASSERT_LT(k_fault, ref.telemetry.size());
  EXPECT_NEAR(ref.telemetry[k_fault].t_s, ref.faults.front().t_s, 1e-9);
  const std::size_t first = k_fault + 1 - 2000;  // 2 s at 1 kHz, the fault's record included
  ASSERT_EQ(r.fault_window.size(), ref.telemetry.size() - first);
  for (std::size_t i = 0; i < r.fault_window.size(); ++i) {
    const TelemetryRecord& a = r.fault_window[i];
    const TelemetryRecord& b = ref.telemetry[first + i];
    ASSERT_EQ(a.t_s, b.t_s) << i;
    ASSERT_EQ(a.q_rad, b.q_rad) << i;
    ASSERT_EQ(a.voltage_V, b.voltage_V) << i;
    ASSERT_EQ(a.fault_bits, b.fault_bits) << i;
    ASSERT_EQ(a.state, b.state) << i;
  }
  ASSERT_EQ(r.fault_windows.size(), 1u);
  EXPECT_EQ(r.fault_windows[0].first, ref.telemetry[first].t_s);
  EXPECT_EQ(r.fault_windows[0].second, ref.telemetry.back().t_s);

  const fs::path fw = fs::path(o.out_dir) / "fault_windows.csv";
  EXPECT_EQ(data_rows(fw), r.fault_window.size());
  std::ifstream in(fw);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("window,t_s,state,", 0), 0u) << header;
  const nlohmann::json j = read_json(fs::path(o.out_dir) / "summary.json");
  EXPECT_EQ(j["telemetry"]["fault_windows"]["file"], "fault_windows.csv");
  EXPECT_EQ(j["telemetry"]["fault_windows"]["records"], r.fault_window.size());
}

TEST(Records, RealTimeDropsRatherThanWaitsAndSaysSo) {
  SessionOptions o = stalled_ring_of_two("cpm-knee");
  o.realtime = true;
  o.duration_s = 0.5;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kTelemetryLost) << r.reason;
  EXPECT_EQ(r.telemetry_written, 2u);
  EXPECT_EQ(r.telemetry_dropped, r.cycles - 2);
  EXPECT_FALSE(r.telemetry_dropped_intervals.empty());
}

TEST(RecordsCli, VirtualTimeWithARingOfTwoLosesNothing) {
  const fs::path d = fresh_dir("virtual_ring2");
  const std::string board = board_with_ring(d / "board", 2);
  const auto r = llrr::test::run_command(kBin + " --board " + board + " --exercise cpm-knee --duration 1 --no-plots --out " +
                                         (d / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = read_json(d / "out" / "summary.json");
  EXPECT_EQ(j["telemetry"]["ring_capacity"], 2);
  EXPECT_EQ(j["telemetry"]["dropped"], 0);
  EXPECT_EQ(j["telemetry"]["written"], j["cycles"]);
  EXPECT_EQ(data_rows(d / "out" / "telemetry.csv"), j["cycles"].get<std::size_t>());
}

TEST(RecordsCli, RealTimeWithARingOfTwoExits5AndSaysWhen) {
  const fs::path d = fresh_dir("realtime_ring2");
  const std::string board = board_with_ring(d / "board", 2);
  const auto r = llrr::test::run_command(kBin + " --board " + board +
                                         " --exercise cpm-knee --duration 1 --realtime --no-plots --out " +
                                         (d / "out").string());
  ASSERT_EQ(r.exit_code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("telemetry.ring_capacity 2 holds 2 ms"), std::string::npos) << r.err;  // said up front
  EXPECT_NE(r.err.find("session telemetry-lost: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("telemetry records lost (ring of 2 full) at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("TELEMETRY LOST: "), std::string::npos) << r.out;
  const nlohmann::json j = read_json(d / "out" / "summary.json");
  EXPECT_EQ(j["end"], "telemetry-lost");
  EXPECT_EQ(j["exit_code"], 5);
  EXPECT_GT(j["telemetry"]["dropped"].get<int>(), 0);
  EXPECT_FALSE(j["telemetry"]["dropped_intervals"].empty());
  EXPECT_EQ(j["telemetry"]["written"].get<int>() + j["telemetry"]["dropped"].get<int>(), j["cycles"].get<int>());
}

TEST(RecordsCli, RealTimeFaultWindowSurvivesARingOfTwo) {
  const fs::path d = fresh_dir("realtime_fault");
  const std::string board = board_with_ring(d / "board", 2);
  const auto r = llrr::test::run_command(kBin + " --board " + board +
                                         " --exercise cpm-knee --realtime --no-plots --inject encoder-jump:knee@2.0 --out " +
                                         (d / "out").string());
  ASSERT_EQ(r.exit_code, 2) << r.out << r.err;  // the fault keeps its code; the loss is a warning
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("telemetry records lost"), std::string::npos) << r.err;
  const nlohmann::json j = read_json(d / "out" / "summary.json");
  EXPECT_GT(j["telemetry"]["dropped"].get<int>(), 0);
  const double t_fault = j["faults"][0]["t_s"].get<double>();
  // Every cycle from 2 s before the fault to the session's end is in fault_windows.csv:
  // consecutive rows one period apart (a late cycle starts the next at once, so never more
  // than two periods unless the row says it overran).
  std::ifstream in(d / "out" / "fault_windows.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, int>> rows;  // t_s, overrun
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string window, t, state, overrun;
    std::getline(s, window, ',');
    std::getline(s, t, ',');
    std::getline(s, state, ',');
    std::getline(s, overrun, ',');
    rows.emplace_back(std::stod(t), std::stoi(overrun));
  }
  // The machine may stall the loop and trip a fault before the injection: the window is
  // then counted from that fault.
  ASSERT_GT(rows.size(), 200u);
  EXPECT_NEAR(rows.front().first, std::max(0.0, t_fault - 1.999), 0.01);
  EXPECT_NEAR(rows.back().first, j["duration_s"].get<double>(), 0.01);
  // The loop keeps an absolute 1 ms grid from its first wake (t_s = 0): a cycle that did
  // not overrun runs in its own slot, so two such rows in a row are one slot apart unless a
  // record between them was lost. (An overrun skips the slots it lost.)
  auto slot = [](double t_s) { return static_cast<long>(std::floor(t_s * 1e3 + 1e-6)); };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].second == 0 && rows[i - 1].second == 0) {
      EXPECT_EQ(slot(rows[i].first), slot(rows[i - 1].first) + 1) << "missing record after t = " << rows[i - 1].first;
    }
  }
  EXPECT_EQ(rows.size(), j["telemetry"]["fault_windows"]["records"].get<std::size_t>());
}

TEST(RecordsCli, SummaryJsonADirectoryIsAnErrorNamingIt) {
  const fs::path out = fresh_dir("summary_dir");
  fs::create_directories(out / "summary.json" / "inside");
  const auto r = llrr::test::run_command(kBin + " --board " + kBoard +
                                         " --exercise cpm-knee --duration 0.5 --no-plots --out " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  const std::string expected = "cannot write " + (out / "summary.json").string() + ": " + std::strerror(EISDIR);
  EXPECT_NE(r.err.find("llrr-firmware: error: " + expected), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("session error: " + expected), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("wrote " + (out / "summary.json").string()), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_directory(out / "summary.json" / "inside"));
  expect_no_temporaries(out);
}

// A full disk without one: RLIMIT_FSIZE makes every write past the limit fail with EFBIG.
TEST(RecordsCli, AFullDiskForTheTelemetryIsAnErrorAndLeavesNoPartialFile) {
  const fs::path out = fresh_dir("full_telemetry");
  const auto r = llrr::test::run_command_with_file_size_limit(
      kBin + " --board " + kBoard + " --exercise cpm-knee --duration 0.5 --out " + out.string(), 64 * 1024);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  const std::string expected = "cannot write " + (out / "telemetry.csv").string() + ": " + std::strerror(EFBIG);
  EXPECT_NE(r.err.find("session error: " + expected), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("wrote " + (out / "telemetry.csv").string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "telemetry.csv"));
  EXPECT_FALSE(fs::exists(out / "angles.png"));  // nothing to plot
  const nlohmann::json j = read_json(out / "summary.json");  // small enough to fit: complete
  EXPECT_EQ(j["end"], "error");
  EXPECT_EQ(j["exit_code"], 3);
  EXPECT_EQ(j["reason"], expected);
  expect_no_temporaries(out);
}

TEST(RecordsCli, AFullDiskForTheSummaryLeavesNoEmptySummary) {
  const fs::path out = fresh_dir("full_summary");
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "{\"end\": \"completed\"}\n";  // a previous session's
  const auto r = llrr::test::run_command_with_file_size_limit(
      kBin + " --board " + kBoard + " --exercise cpm-knee --duration 0.5 --no-plots --out " + out.string(), 512);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot write " + (out / "summary.json").string() + ": " + std::strerror(EFBIG)),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("wrote "), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "summary.json"));  // neither empty nor the stale one
  EXPECT_FALSE(fs::exists(out / "telemetry.csv"));
  expect_no_temporaries(out);
}

}  // namespace
}  // namespace llrr::firmware
