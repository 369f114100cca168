#pragma once
// Tests that edit a copy of boards/sim/board.yaml put it in a folder of their own; the board
// names its robot description and its world relative to itself, so the copy needs them next to
// it. Copies boards/sim/robot.yaml and boards/sim/worlds/ into `dir` (created if needed).
#include <filesystem>

namespace llrr::test {

inline void copy_sim_board_files(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path sim = fs::path(LLRR_SOURCE_DIR) / "boards/sim";
  fs::create_directories(dir);
  fs::copy_file(sim / "robot.yaml", dir / "robot.yaml", fs::copy_options::overwrite_existing);
  fs::copy(sim / "worlds", dir / "worlds", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

}  // namespace llrr::test
