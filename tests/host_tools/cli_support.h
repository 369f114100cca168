#pragma once
// Running the built llrr-sim binary and reading what it wrote.
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace llrr::test {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// `args` is appended to the binary path verbatim (shell words; keep them free of spaces).
CliResult run_llrr_sim(const std::string& args);

// A fresh, empty directory per test case (removed first if a previous run left it).
std::filesystem::path fresh_dir(const std::string& name);

struct Csv {
  std::string header_line;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const;  // throws if absent
};
Csv read_csv(const std::filesystem::path& path);

std::string read_file(const std::filesystem::path& path);

// Concatenation by appending: GCC 12 reports a false -Wrestrict on "literal" + std::string.
std::string cat(std::initializer_list<std::string_view> parts);
// "qd2_rad_s" from ("qd", 1, "_rad_s"): joint index j is 0-based.
std::string joint_column(std::string_view prefix, int j, std::string_view suffix);

}  // namespace llrr::test
