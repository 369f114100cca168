#include "firmware/target_check/target_check.h"

#include <gtest/gtest.h>
#include <linux/can/netlink.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace llrr::firmware {
namespace {

const std::string kRobotBoard = std::string(LLRR_SOURCE_DIR) + "/boards/llrr-controller/board.yaml";

// A target that is right in every respect for the robot board's 1 Mbit/s bus.
TargetFacts fit_target() {
  TargetFacts f;
  f.iface = "can0";
  f.iface_exists = true;
  f.iface_is_can = true;
  f.iface_up = true;
  f.bitrate_bps = 1'000'000;
  f.can_state = CAN_STATE_ERROR_ACTIVE;
  f.restart_ms = 0;
  f.berr_reporting = true;
  f.tx_queue_len = 32;
  f.fifo_granted = true;
  f.memlock_granted = true;
  f.loop_cpu = 1;
  f.governor = "performance";
  f.preempt_rt = true;
  return f;
}

const CheckLine* line_for(const TargetCheckReport& r, const std::string& item) {
  const auto it = std::find_if(r.lines.begin(), r.lines.end(), [&](const CheckLine& l) { return l.item == item; });
  return it == r.lines.end() ? nullptr : &*it;
}

CheckStatus status_of(const TargetCheckReport& r, const std::string& item) {
  const CheckLine* l = line_for(r, item);
  EXPECT_NE(l, nullptr) << "no line for " << item;
  return l ? l->status : CheckStatus::kInfo;
}

TEST(TargetCheck, RobotBoardRequirementsComeFromItsFiles) {
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  EXPECT_EQ(w.iface, "can0");
  EXPECT_EQ(w.bitrate_bps, 1'000'000);
  EXPECT_EQ(w.command_timeout_ms, 5);
  EXPECT_EQ(w.fifo_priority, 80);
  EXPECT_EQ(w.loop_cpu, 1);
}

TEST(TargetCheck, TxQueueBoundIsWhatTheBusDrainsWithinTheCommandTimeout) {
  // A worst-case stuffed 8-byte standard frame: 47 + 64 + floor(97 / 4) = 135 bits, 135 us
  // at 1 Mbit/s; 5 ms hold 37 of them. At 500 kbit/s, 270 us: 18.
  EXPECT_EQ(tx_queue_max_frames(1'000'000, 5), 37);
  EXPECT_EQ(tx_queue_max_frames(500'000, 5), 18);
  EXPECT_EQ(tx_queue_max_frames(1'000'000, 0), 0);
  // The queue the CAN bring-up file installs (txqueuelen 32) fits the robot board.
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  EXPECT_LE(w.tx_queue_min, 32);
  EXPECT_GE(w.tx_queue_max, 32);
}

TEST(TargetCheck, AFitTargetPassesEveryLine) {
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  const TargetCheckReport r = judge_target(w, fit_target());
  EXPECT_TRUE(r.ok()) << format_report(r);
  for (const char* item : {"can0 present", "can0 up", "can0 bitrate", "can0 error state", "can0 restart-ms",
                           "can0 berr-reporting", "can0 txqueuelen", "real-time priority", "memory locking",
                           "loop CPU 1", "CPU governor", "PREEMPT_RT"}) {
    EXPECT_EQ(status_of(r, item), CheckStatus::kPass) << item;
  }
}

TEST(TargetCheck, EachWrongFactFailsItsOwnLineOnly) {
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  struct Case {
    const char* item;
    void (*spoil)(TargetFacts&);
  };
  const Case cases[] = {
      {"can0 up", [](TargetFacts& f) { f.iface_up = false; }},
      {"can0 bitrate", [](TargetFacts& f) { f.bitrate_bps = 500'000; }},
      {"can0 bitrate", [](TargetFacts& f) { f.bitrate_bps.reset(); }},
      {"can0 error state", [](TargetFacts& f) { f.can_state = CAN_STATE_ERROR_PASSIVE; }},
      {"can0 error state", [](TargetFacts& f) { f.can_state = CAN_STATE_BUS_OFF; }},
      // An automatic restart faster than the drives' 5 ms watchdog could find a drive enabled.
      {"can0 restart-ms", [](TargetFacts& f) { f.restart_ms = 5; }},
      {"can0 berr-reporting", [](TargetFacts& f) { f.berr_reporting = false; }},
      {"can0 txqueuelen", [](TargetFacts& f) { f.tx_queue_len = 10; }},    // the kernel's default
      {"can0 txqueuelen", [](TargetFacts& f) { f.tx_queue_len = 1000; }},  // commands would age in it
      {"real-time priority", [](TargetFacts& f) { f.fifo_granted = false; }},
      {"memory locking", [](TargetFacts& f) { f.memlock_granted = false; }},
      {"loop CPU 1", [](TargetFacts& f) { f.loop_cpu_online = false; }},
      {"CPU governor", [](TargetFacts& f) { f.governor = "ondemand"; }},
      {"PREEMPT_RT", [](TargetFacts& f) { f.preempt_rt = false; }},
  };
  for (const Case& c : cases) {
    TargetFacts f = fit_target();
    c.spoil(f);
    const TargetCheckReport r = judge_target(w, f);
    EXPECT_EQ(r.failed(), 1) << c.item << "\n" << format_report(r);
    EXPECT_EQ(status_of(r, c.item), CheckStatus::kFail) << c.item;
  }
  // A slow automatic restart is the documented alternative to a manual one.
  TargetFacts slow = fit_target();
  slow.restart_ms = 100;
  EXPECT_TRUE(judge_target(w, slow).ok());
}

TEST(TargetCheck, MissingOrVirtualInterfaceFailsNamingIt) {
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  TargetFacts none = fit_target();
  none.iface_exists = false;
  none.iface_is_can = false;
  none.tx_queue_len.reset();
  const TargetCheckReport r = judge_target(w, none);
  ASSERT_NE(line_for(r, "can0 present"), nullptr);
  EXPECT_EQ(line_for(r, "can0 present")->status, CheckStatus::kFail);
  EXPECT_NE(line_for(r, "can0 present")->detail.find("no interface 'can0'"), std::string::npos);
  EXPECT_EQ(line_for(r, "can0 bitrate"), nullptr);  // nothing to judge on an absent interface
  EXPECT_EQ(r.failed(), 1);
  // vcan: a CAN interface without bit timing cannot stand in for the robot's bus.
  TargetFacts vcan = fit_target();
  vcan.bitrate_bps.reset();
  EXPECT_EQ(status_of(judge_target(w, vcan), "can0 bitrate"), CheckStatus::kFail);
}

TEST(TargetCheck, BenchMayRelaxOnlyTheKernelLine) {
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  TargetFacts f = fit_target();
  f.preempt_rt = false;
  TargetCheckOptions bench;
  bench.require_preempt_rt = false;
  const TargetCheckReport r = judge_target(w, f, bench);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(status_of(r, "PREEMPT_RT"), CheckStatus::kInfo);
}

TEST(TargetCheck, ReportHasALinePerItemAndATally) {
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  TargetFacts f = fit_target();
  f.governor = "powersave";
  const std::string text = format_report(judge_target(w, f));
  EXPECT_NE(text.find("PASS  can0 bitrate: 1000000 bit/s, can.yaml says 1000000\n"), std::string::npos) << text;
  EXPECT_NE(text.find("FAIL  CPU governor: powersave on CPU 1, want performance\n"), std::string::npos) << text;
  EXPECT_NE(text.find("check: 11 passed, 1 failed\n"), std::string::npos) << text;
}

// Where there is no can0 (this CI machine's kernel has no CAN at all) the real reading must
// say so and fail, never pass by default.
TEST(TargetCheck, WithoutCan0TheCheckFailsCleanly) {
  if (std::filesystem::exists("/sys/class/net/can0")) GTEST_SKIP() << "this machine has a can0";
  const TargetCheckReport r = run_target_check(load_board_config(kRobotBoard));
  EXPECT_FALSE(r.ok());
  const CheckLine* present = line_for(r, "can0 present");
  ASSERT_NE(present, nullptr);
  EXPECT_EQ(present->status, CheckStatus::kFail);
  EXPECT_NE(present->detail.find("no interface 'can0'"), std::string::npos);
  // Every real-time line is judged from a real attempt, whichever way it went.
  EXPECT_NE(line_for(r, "real-time priority"), nullptr);
  EXPECT_NE(line_for(r, "memory locking"), nullptr);
  EXPECT_NE(line_for(r, "PREEMPT_RT"), nullptr);
}

// The first `key=value` of an INI-style systemd file, or "" when absent.
std::string ini_value(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + "=", 0) == 0) return line.substr(key.size() + 1);
  }
  return "";
}

// The bring-up files the package installs must give the interface what the check demands.
TEST(TargetCheck, CanBringUpFilesPassTheCheck) {
  const std::string dir = std::string(LLRR_SOURCE_DIR) + "/boards/llrr-controller/system/";
  const TargetRequirements w = target_requirements(load_board_config(kRobotBoard));
  EXPECT_EQ(ini_value(dir + "80-llrr-can0.network", "Name"), w.iface);
  EXPECT_EQ(ini_value(dir + "80-llrr-can0.network", "BitRate"), std::to_string(w.bitrate_bps));
  EXPECT_EQ(ini_value(dir + "80-llrr-can0.network", "BusErrorReporting"), "yes");
  EXPECT_EQ(ini_value(dir + "80-llrr-can0.link", "OriginalName"), w.iface);
  TargetFacts f = fit_target();
  f.bitrate_bps = static_cast<std::uint32_t>(std::stoul(ini_value(dir + "80-llrr-can0.network", "BitRate")));
  f.restart_ms = static_cast<std::uint32_t>(std::stoul(ini_value(dir + "80-llrr-can0.network", "RestartSec")));
  f.tx_queue_len = std::stoi(ini_value(dir + "80-llrr-can0.link", "TransmitQueueLength"));
  const TargetCheckReport r = judge_target(w, f);
  EXPECT_TRUE(r.ok()) << format_report(r);
  // The service asks for the priority the board's loop uses.
  EXPECT_EQ(ini_value(dir + "llrr-controller@.service", "LimitRTPRIO"), std::to_string(w.fifo_priority));
}

TEST(TargetCheck, PlantBoardIsRefused) {
  const TargetCheckReport r = run_target_check(load_board_config(std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml"));
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_EQ(r.lines[0].status, CheckStatus::kFail);
  EXPECT_NE(r.lines[0].detail.find("backend.type is 'plant'"), std::string::npos);
}

}  // namespace
}  // namespace llrr::firmware
