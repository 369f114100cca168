// libFuzzer target: arbitrary bytes as a robot description, through the robot loader.
#include <cstddef>
#include <cstdint>

#include "sim/params/robot_params_yaml.h"
#include "sim/yaml/config_reader.h"
#include "tests/fuzz/fuzz_config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::fuzz::ConfigScratch scratch;
  const std::string path = scratch.write("robot.yaml", data, size);
  try {
    (void)llrr::sim::load_robot_params(path);
  } catch (const llrr::sim::yaml::ConfigError&) {
  }
  return 0;
}
