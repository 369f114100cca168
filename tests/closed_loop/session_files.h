#pragma once
// A session's output directory for a test, and its summary.json read back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace llrr::firmware::test {

// An empty directory under the test's temporary directory, named prefix + name.
inline std::string fresh_out_dir(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / (prefix + name);
  std::filesystem::remove_all(d);
  return d.string();
}

inline nlohmann::json summary_of(const std::string& dir) {
  std::ifstream in(std::filesystem::path(dir) / "summary.json");
  EXPECT_TRUE(in.good()) << dir;
  return nlohmann::json::parse(in);
}

}  // namespace llrr::firmware::test
