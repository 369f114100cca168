#pragma once
// Tests that refuse or relax a shipped board edit its text: read a file whole, replace one
// snippet (a test failure when the snippet is not there, so an edit can never silently
// miss), and point the board's relative robot/world paths at the source tree so the edited
// copy loads from anywhere.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

namespace llrr::test {

inline std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the board: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// boards/sim/NAME with its robot description and worlds named by absolute path.
inline std::string sim_board_text(const std::string& name = "board.yaml") {
  const std::string sim = std::string(LLRR_SOURCE_DIR) + "/boards/sim/";
  std::string t = edited(read_all(sim + name), "robot: robot.yaml", "robot: " + sim + "robot.yaml");
  if (t.find("world: worlds/") != std::string::npos) t = edited(t, "world: worlds/", "world: " + sim + "worlds/");
  return t;
}

// A shipped sim board relaxed so that no loaded (or instrumented, slower) machine can end a
// real-clock session on timing alone: the overrun rules, and the simulated drives' 5 ms
// command watchdog (a stall of the loop past it trips drive-fault 30 on every joint, as the
// real drives would). For real-clock tests whose question is not the timing policy; the
// policy and the watchdog have their own virtual-clock tests.
inline std::string without_overrun_faults(const std::string& board_text) {
  return edited(edited(board_text, "max_consecutive_overruns: 5", "max_consecutive_overruns: 100\n  max_overruns_in_window: 1000"),
                "    dt_s: 0.0001", "    command_timeout_ms: 1000\n    dt_s: 0.0001");
}

}  // namespace llrr::test
