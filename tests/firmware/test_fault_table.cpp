// llrr-firmware --list-faults: the table is the supervisor's own (reaction, reset rule), and
// the fault table in firmware/safety/README.md says the same for every code.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/app/fault_table.h"
#include "firmware/safety/fault_codes.h"
#include "firmware/safety/supervisor.h"
#include "tests/support/run_command.h"

namespace llrr::firmware {
namespace {

// The README table's cells of each code's row, split on '|' (an escaped "\|" stays in the cell).
std::map<int, std::vector<std::string>> readme_rows() {
  std::ifstream in(std::string(LLRR_SOURCE_DIR) + "/firmware/safety/README.md");
  std::map<int, std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
        cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (cells.size() < 7 || cells[0].empty() || cells[0].find_first_not_of("0123456789") != std::string::npos) continue;
    rows[std::stoi(cells[0])] = cells;
  }
  return rows;
}

TEST(FaultTable, JsonIsTheSupervisorsOwnRules) {
  const nlohmann::json j = nlohmann::json::parse(fault_table_json());
  ASSERT_EQ(j["faults"].size(), std::size(kAllFaultCodes));
  std::size_t k = 0;
  for (FaultCode c : kAllFaultCodes) {
    const nlohmann::json& f = j["faults"][k++];
    EXPECT_EQ(f["code"], static_cast<int>(c));
    EXPECT_EQ(f["name"], fault_name(c));
    EXPECT_EQ(f["category"], static_cast<int>(stop_category(c))) << fault_name(c);
    EXPECT_EQ(f["blocks_reset"], fault_blocks_reset(c)) << fault_name(c);
    EXPECT_EQ(f["scope"], fault_scope(c) == FaultScope::kFaultyJoint ? "faulty joint" : "all joints") << fault_name(c);
  }
}

TEST(FaultTable, TheSafetyReadmeSaysWhatTheCodeDoes) {
  const auto rows = readme_rows();
  for (FaultCode c : kAllFaultCodes) {
    const auto it = rows.find(static_cast<int>(c));
    ASSERT_NE(it, rows.end()) << "no README row for " << fault_name(c);
    const std::vector<std::string>& r = it->second;
    EXPECT_EQ(r[1], fault_name(c));
    ASSERT_GE(r.size(), 9u) << fault_name(c) << ": the row needs category and scope columns";
    const std::string& category = r[r.size() - 4];
    const std::string& scope = r[r.size() - 3];
    const std::string& reaction = r[r.size() - 2];
    const std::string& reset = r[r.size() - 1];
    EXPECT_EQ(category, std::to_string(static_cast<int>(stop_category(c)))) << fault_name(c);
    EXPECT_EQ(scope.rfind(fault_scope(c) == FaultScope::kFaultyJoint ? "faulty joint" : "all joints", 0), 0u)
        << fault_name(c) << ": " << scope;
    switch (stop_category(c)) {
      case StopCategory::k0:
        EXPECT_EQ(reaction.rfind("immediate disable", 0), 0u) << fault_name(c) << ": " << reaction;
        break;
      case StopCategory::k1:
        EXPECT_EQ(reaction.rfind("controlled stop, then disable", 0), 0u) << fault_name(c) << ": " << reaction;
        break;
      case StopCategory::k2:
        EXPECT_EQ(reaction.rfind("controlled stop, then hold", 0), 0u) << fault_name(c) << ": " << reaction;
        break;
    }
    EXPECT_EQ(reset.rfind(fault_blocks_reset(c) ? "yes" : "no", 0), 0u) << fault_name(c) << ": " << reset;
  }
}

TEST(FaultTable, TheCommandPrintsItAndTakesNoSessionOptions) {
  const std::string bin = std::string(LLRR_BIN_DIR) + "/llrr-firmware";
  const auto text = llrr::test::run_command(bin + " --list-faults");
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out, fault_table_text());
  const auto json = llrr::test::run_command(bin + " --list-faults --json");
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(json.out, fault_table_json());
  const auto mixed = llrr::test::run_command(bin + " --list-faults --board boards/sim/board.yaml");
  EXPECT_EQ(mixed.exit_code, 1);
}

}  // namespace
}  // namespace llrr::firmware
