// libFuzzer target: arbitrary bytes as a CAN bus description (can.yaml), through its loader.
#include <cstddef>
#include <cstdint>

#include "hal/can_protocol/can_config.h"
#include "sim/yaml/config_reader.h"
#include "tests/fuzz/fuzz_config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::fuzz::ConfigScratch scratch;
  const std::string path = scratch.write("can.yaml", data, size);
  try {
    const llrr::hal::CanConfig c = llrr::hal::load_can_config(path);
    // What the loader accepts must pass the id check it promises to have run.
    if (llrr::hal::check_can_ids(c) != nullptr) __builtin_trap();
  } catch (const llrr::sim::yaml::ConfigError&) {
  }
  return 0;
}
