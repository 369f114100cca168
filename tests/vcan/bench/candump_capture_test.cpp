// A session captured with can-utils `candump -L` (llrr-drive-emu as a child process, the
// firmware session in-process) and decoded back by `llrr-candecode --json`: every frame in
// the log accounted for, none undecodable, each command answered by three feedbacks and, on
// the can.yaml schedule, by the joint-sensor frame of joint sequence % period_cycles.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "firmware/app/session.h"
#include "tests/support/run_command.h"
#include "tests/support/timeout_scale.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) v.push_back(l);
  }
  return v;
}

constexpr int kPeriod = 5;  // boards/vcan-bench/can.yaml joint_sensor.period_cycles

bool log_reaches(const std::string& path, const std::string& needle, std::chrono::seconds bound) {
  const auto until = std::chrono::steady_clock::now() + bound;
  do {
    std::ifstream in(path);
    for (std::string l; std::getline(in, l);) {
      if (l.find(needle) != std::string::npos) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (std::chrono::steady_clock::now() < until);
  return false;
}

TEST(CandumpCapture, EverySessionFrameDecodesBack) {
  ASSERT_EQ(hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml").joint_sensor_period_cycles, kPeriod);
  const std::string dir = LLRR_BIN_DIR "/../tests/vcan/candump-capture";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const std::string log = dir + "/session.log", json = dir + "/decoded.jsonl";
  // A previous run's log must not pass for this one's readiness (the child truncates it only
  // when it gets to run).
  std::filesystem::remove(log);
  // Line-buffered, so the log shows how far candump has got (see the end of the session).
  const pid_t dump = test::spawn_process({"stdbuf", "-oL", "candump", "-L", bench::vcan_iface()}, log);
  ASSERT_GT(dump, 0);
  const pid_t emu = test::spawn_process({LLRR_BIN_DIR "/llrr-drive-emu", "--iface", bench::vcan_iface(), "--board",
                                        bench::kBenchBoard, "--exit-after-idle", "1", "--command-timeout-ms", "2000"});
  ASSERT_GT(emu, 0);
  // Both ready: candump has logged a heartbeat of the emulator (one every 100 ms per drive).
  ASSERT_TRUE(log_reaches(log, " 701#", test::scaled(std::chrono::seconds(30)))) << "candump logged no heartbeat of llrr-drive-emu";

  firmware::SessionOptions o;
  o.board_path = bench::kBenchBoard;
  o.exercise = "cpm-knee";
  o.duration_s = 1.0;
  o.plots = false;
  o.keep_telemetry = false;
  const firmware::SessionResult r = firmware::run_session(o);
  EXPECT_EQ(r.end, firmware::SessionEnd::kCompleted) << r.reason;
  EXPECT_EQ(test::wait_exit(emu), 0) << "llrr-drive-emu ends by itself once the bus is idle";
  // candump may still be working through its socket's backlog (under TCG it lags the bus by
  // hundreds of cycles): stop it only once it has logged the session's last frame, NMT stop.
  EXPECT_TRUE(log_reaches(log, "000#0200", test::scaled(std::chrono::seconds(60)))) << "candump never logged the NMT stop";
  ::kill(dump, SIGINT);
  test::wait_exit(dump);

  const std::vector<std::string> logged = lines_of(log);
  ASSERT_GT(logged.size(), 3 * r.cycles) << "the log holds every command and its answers";
  const std::string cmd = std::string(LLRR_BIN_DIR "/llrr-candecode --json --board ") + bench::kBenchBoard + " " + log +
                          " > " + json + " 2> " + dir + "/summary.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::vector<std::string> decoded = lines_of(json);
  ASSERT_EQ(decoded.size(), logged.size()) << "one JSON object per logged frame";

  std::map<std::string, std::uint64_t> by_frame;
  std::uint64_t undecodable = 0;
  // Feedbacks are matched to commands by sequence, not by position: after a VM scheduling
  // hiccup longer than feedback_wait the controller moves on, and the late answer lands
  // after the next command (the backend ignores it as stale). The 8-bit sequence wraps every
  // 256 commands, far more than ever outstanding, so "the latest command with this sequence"
  // is unambiguous.
  std::vector<int> answers;                  // per command, in log order
  std::vector<int> sensor_answers;           // joint-sensor frames per command, in log order
  std::vector<int> sequences;                // per command
  std::map<int, std::size_t> command_of_seq;  // sequence -> index of its latest command
  std::uint64_t late = 0, orphans = 0;
  auto sequence_of = [](const nlohmann::json& j) {
    int seq = -1;
    for (auto it = j["signals"].begin(); it != j["signals"].end(); ++it) {
      if (it.key().find("SEQ") != std::string::npos || it.key().find("seq") != std::string::npos) seq = it.value();
    }
    return seq;
  };
  for (const std::string& l : decoded) {
    const auto j = nlohmann::json::parse(l);
    if (j["frame"].is_null()) {
      ++undecodable;
      continue;
    }
    const std::string name = j["frame"];
    ++by_frame[name];
    if (name == "COMMAND") {
      const int seq = sequence_of(j);
      ASSERT_GE(seq, 0) << "no sequence signal in " << l;
      command_of_seq[seq] = answers.size();
      answers.push_back(0);
      sensor_answers.push_back(0);
      sequences.push_back(seq);
    } else if (name.rfind("FEEDBACK_", 0) == 0) {
      const int seq = sequence_of(j);
      ASSERT_GE(seq, 0) << "no sequence signal in " << l;
      const auto it = command_of_seq.find(seq);
      if (it == command_of_seq.end()) {
        ++orphans;
        continue;
      }
      ++answers[it->second];
      if (it->second + 1 != answers.size()) ++late;
    } else if (name.rfind("JOINT_SENSOR_", 0) == 0) {
      const int seq = sequence_of(j);
      const auto it = command_of_seq.find(seq);
      if (it == command_of_seq.end()) {
        ++orphans;
        continue;
      }
      const std::string joint = name.substr(std::strlen("JOINT_SENSOR_"));
      const int index = joint == "HIP" ? 0 : joint == "KNEE" ? 1 : joint == "ANKLE" ? 2 : -1;
      EXPECT_EQ(index, seq % kPeriod) << "joint-sensor frame off its schedule: " << l;
      ++sensor_answers[it->second];
    }
  }
  const std::uint64_t commands = answers.size();
  std::uint64_t unanswered = 0, sensor_missing = 0, sensor_expected = 0, sensor_frames = 0;
  for (int a : answers) unanswered += a != 3 ? 1 : 0;
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    const int due = sequences[i] % kPeriod < 3 ? 1 : 0;
    sensor_expected += static_cast<std::uint64_t>(due);
    sensor_frames += static_cast<std::uint64_t>(sensor_answers[i]);
    sensor_missing += sensor_answers[i] != due ? 1 : 0;
  }
  EXPECT_EQ(undecodable, 0u);
  std::uint64_t total = undecodable;
  for (const auto& [name, n] : by_frame) total += n;
  EXPECT_EQ(total, logged.size());
  EXPECT_GE(commands, r.cycles);
  EXPECT_EQ(unanswered, 0u) << "every command answered by exactly three feedbacks with its sequence";
  EXPECT_EQ(orphans, 0u) << "no feedback carrying a sequence that was never commanded";
  EXPECT_EQ(by_frame["FEEDBACK_HIP"], commands);
  EXPECT_EQ(sensor_missing, 0u) << "each command answered by the joint-sensor frame its sequence makes due, once";
  EXPECT_GT(sensor_frames, commands / 2) << "154 of every 256 commands";
  EXPECT_EQ(sensor_frames, sensor_expected);
  EXPECT_EQ(by_frame["JOINT_SENSOR_HIP"] + by_frame["JOINT_SENSOR_KNEE"] + by_frame["JOINT_SENSOR_ANKLE"], sensor_frames);
  EXPECT_EQ(by_frame["NMT"], 3u) << "reset communication, start and stop";
  EXPECT_EQ(by_frame["SDO_REQUEST_KNEE"], 4u) << "1018h sub 1..4";
  EXPECT_EQ(by_frame["SDO_RESPONSE_KNEE"], 4u);
  EXPECT_GE(by_frame["HEARTBEAT_KNEE"], 3u);
  std::printf("candump: %zu frames, %llu undecodable, %llu commands (%llu answers after the next command), %llu "
              "joint-sensor frames;",
              logged.size(), static_cast<unsigned long long>(undecodable), static_cast<unsigned long long>(commands),
              static_cast<unsigned long long>(late), static_cast<unsigned long long>(sensor_frames));
  for (const auto& [name, n] : by_frame) std::printf(" %s %llu", name.c_str(), static_cast<unsigned long long>(n));
  std::printf("\n");
}

}  // namespace
}  // namespace llrr
