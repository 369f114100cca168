// llrr-report: the page says what summary.json says (every fault, the truth, escaped text),
// and the tool run on a real session folder writes the page and three complete PNGs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host_tools/report/session_report_page.h"
#include "tests/support/run_command.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using llrr::tools::report::report_html;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(ReportPage, EveryRecordedFaultIsARowAndTextIsEscaped) {
  const json s = {{"end", "fault"},
                  {"exit_code", 2},
                  {"reason", "fault <drive> & co"},
                  {"exercise", "cpm-knee"},
                  {"controller", "pid"},
                  {"faults",
                   {{{"t_s", 1.5}, {"code", 21}, {"name", "encoder-jump"}, {"joint", "ankle"}, {"value", 0.17}},
                    {{"t_s", 1.5}, {"code", 14}, {"name", "hard-limit-predicted"}, {"joint", "ankle"}, {"value", 3.4}}}},
                  {"rms_error_deg", {0.1, 0.2, 0.3}},
                  {"truth", {{"min_margin_to_hard_limit_deg", {1.0, -2.5, 3.0}}}}};
  const std::string h = report_html(s.dump(), {"angles.png"});
  EXPECT_EQ(count(h, "<tr class=\"fault\">"), 2u);
  EXPECT_NE(h.find("hard-limit-predicted"), std::string::npos);
  EXPECT_NE(h.find("fault &lt;drive&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(h.find("<drive>"), std::string::npos);
  EXPECT_NE(h.find("<td>-2.500</td>"), std::string::npos);  // the truth's margin, knee
  EXPECT_NE(h.find("<img src=\"angles.png\""), std::string::npos);
  EXPECT_EQ(count(h, "<img "), 1u);
}

TEST(ReportPage, ASessionWithoutFaultsSaysNoneAndABrokenSummaryIsRefused) {
  const std::string h = report_html(json{{"end", "completed"}, {"faults", json::array()}}.dump(), {});
  EXPECT_NE(h.find("<p class=\"ok\">none</p>"), std::string::npos);
  EXPECT_EQ(h.find("<img "), std::string::npos);
  EXPECT_THROW(report_html("{not json", {}), std::runtime_error);
}

bool is_complete_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return b.size() > 16 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && b.find("IEND") != std::string::npos;
}

TEST(ReportTool, ASimulatedSessionGetsItsPageAndItsPlots) {
  const fs::path dir = fs::temp_directory_path() / ("llrr_report_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string bin = LLRR_BIN_DIR;
  auto r = llrr::test::run_command(bin + "/llrr-firmware --board " + std::string(LLRR_SOURCE_DIR) +
                                   "/boards/sim/board.yaml --exercise cpm-knee --duration 1.5 --no-plots --out " +
                                   dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_FALSE(fs::exists(dir / "angles.png"));
  r = llrr::test::run_command(bin + "/llrr-report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* f : {"angles.png", "currents.png", "voltages.png"}) {
    EXPECT_TRUE(is_complete_png(dir / f)) << f;
    EXPECT_NE(r.out.find("wrote " + (dir / f).string()), std::string::npos) << r.out;
  }
  std::ifstream page(dir / "report.html");
  const std::string h((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(h.find("session completed (exit 0)"), std::string::npos);
  EXPECT_EQ(count(h, "<img "), 3u);
  fs::remove_all(dir);
}

TEST(ReportTool, AFolderWithoutASessionIsRefusedNamingWhatIsMissing) {
  const fs::path dir = fs::temp_directory_path() / ("llrr_report_empty_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string tool = std::string(LLRR_BIN_DIR) + "/llrr-report ";
  auto r = llrr::test::run_command(tool + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "summary.json").string()), std::string::npos) << r.err;
  r = llrr::test::run_command(tool + "/nonexistent/session");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/session"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
