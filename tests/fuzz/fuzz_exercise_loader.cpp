// libFuzzer target: arbitrary bytes as an exercise file, through the exercise loader.
#include <cstddef>
#include <cstdint>

#include "firmware/exercise/exercise.h"
#include "sim/yaml/config_reader.h"
#include "tests/fuzz/fuzz_config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::fuzz::ConfigScratch scratch;
  const std::string path = scratch.write("exercise.yaml", data, size);
  try {
    (void)llrr::firmware::load_exercise(path);
  } catch (const llrr::sim::yaml::ConfigError&) {
  }
  return 0;
}
