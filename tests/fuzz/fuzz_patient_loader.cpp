// libFuzzer target: arbitrary bytes as a patient profile, through the profile loader.
#include <cstddef>
#include <cstdint>

#include "firmware/config/patient_profile.h"
#include "sim/yaml/config_reader.h"
#include "tests/fuzz/fuzz_config_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const llrr::fuzz::ConfigScratch scratch;
  const std::string path = scratch.write("patient.yaml", data, size);
  try {
    (void)llrr::firmware::load_patient_profile(path);
  } catch (const llrr::sim::yaml::ConfigError&) {
  }
  return 0;
}
