#pragma once
// Loading an edited board from a test: the loader's error for `text` ("" when it loads),
// with the temporary file's path appended so a failing expectation says where to look.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "firmware/config/board_config.h"
#include "sim/yaml/config_reader.h"

namespace llrr::test {

// The board is written to STEM.yaml in the test temp dir; the error names that file.
inline std::string board_load_error(const std::string& text, const std::string& stem) {
  const auto p = std::filesystem::path(::testing::TempDir()) / (stem + ".yaml");
  std::ofstream(p) << text;
  try {
    (void)firmware::load_board_config(p.string());
    return "";
  } catch (const sim::yaml::ConfigError& e) {
    return std::string(e.what()) + " [file " + p.string() + "]";
  }
}

}  // namespace llrr::test
