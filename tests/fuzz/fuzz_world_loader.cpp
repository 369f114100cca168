// libFuzzer target: arbitrary bytes as a world file, through the world loader (and the robot
// description it names: robot.yaml, copied next to the input).
#include <cstddef>
#include <cstdint>

#include "sim/world/world_yaml.h"
#include "sim/yaml/config_reader.h"
#include "tests/fuzz/fuzz_config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::fuzz::ConfigScratch scratch({{"boards/sim/robot.yaml", "robot.yaml"}});
  const std::string path = scratch.write("world.yaml", data, size);
  try {
    (void)llrr::sim::load_world(path);
  } catch (const llrr::sim::yaml::ConfigError&) {
  }
  return 0;
}
