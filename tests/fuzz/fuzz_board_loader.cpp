// libFuzzer target: arbitrary bytes as a board file, through the board loader (which loads
// the robot file it names) and, for a SocketCAN board, the backend's own section loader
// with its can.yaml, as llrr-firmware does before a session.
#include <cstddef>
#include <cstdint>

#include "firmware/config/board_config.h"
#include "hal/socketcan/socketcan_config.h"
#include "sim/yaml/config_reader.h"
#include "tests/fuzz/fuzz_config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::fuzz::ConfigScratch scratch{{"boards/sim/robot.yaml", "robot.yaml"},
                                                  {"boards/vcan-bench/can.yaml", "can.yaml"}};
  const std::string path = scratch.write("board.yaml", data, size);
  try {
    llrr::firmware::BoardConfig board = llrr::firmware::load_board_config(path);
    if (board.backend.socketcan) {
      (void)llrr::hal::load_socketcan_config(*board.backend.socketcan, board.loop.rate_hz);
    }
  } catch (const llrr::sim::yaml::ConfigError&) {
  }
  return 0;
}
