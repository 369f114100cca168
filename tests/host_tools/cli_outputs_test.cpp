// llrr-sim's outputs appear complete or not at all: a write that fails (full disk, a
// directory in the way) is a non-zero exit naming the path and the reason, and leaves no
// partial file under the final name.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "tests/host_tools/cli_support.h"
#include "tests/support/run_command.h"

namespace llrr::test {
namespace {

namespace fs = std::filesystem;

CommandResult run_limited(const std::string& args, std::size_t max_file_bytes) {
  return run_command_with_file_size_limit(std::string(LLRR_BIN_DIR) + "/llrr-sim " + args, max_file_bytes);
}

void expect_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// 0.2 s of paper-fig4: a 26 kB CSV and an 80 kB PNG; a 40 kB limit lets only the CSV through.
TEST(LlrrSimOutputs, AFullDiskForThePngIsAnErrorAndLeavesNoTruncatedPng) {
  const fs::path out = fresh_dir("full_png");
  const CommandResult r = run_limited("run --scenario paper-fig4 --duration 0.2 --out " + out.string(), 40 * 1024);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const fs::path png = fs::absolute(out / "paper-fig4.png");
  EXPECT_NE(r.err.find("llrr-sim: error: cannot write " + png.string() + ": " + std::strerror(EFBIG)),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(png));
  EXPECT_TRUE(fs::exists(out / "paper-fig4.csv"));  // complete: it fitted
  EXPECT_EQ(read_csv(out / "paper-fig4.csv").rows.size(), 201u);
  expect_no_temporaries(out);
}

TEST(LlrrSimOutputs, AFullDiskForTheCsvIsAnErrorAndLeavesNoPartialCsv) {
  const fs::path out = fresh_dir("full_csv");
  const CommandResult r = run_limited("run --scenario paper-fig4 --duration 0.2 --out " + out.string(), 4096);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot write " + (out / "paper-fig4.csv").string() + ": " + std::strerror(EFBIG)),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // no summary line claiming the files
  EXPECT_FALSE(fs::exists(out / "paper-fig4.csv"));
  EXPECT_FALSE(fs::exists(out / "paper-fig4.png"));
  expect_no_temporaries(out);
}

TEST(LlrrSimOutputs, ADirectoryInThePngsPlaceIsAnErrorNamingIt) {
  const fs::path out = fresh_dir("png_dir");
  fs::create_directories(out / "paper-fig4.png");
  const CliResult r = run_llrr_sim("run --scenario paper-fig4 --duration 0.2 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot write " + fs::absolute(out / "paper-fig4.png").string() + ": " + std::strerror(EISDIR)),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_directory(out / "paper-fig4.png"));
  expect_no_temporaries(out);
}

}  // namespace
}  // namespace llrr::test
