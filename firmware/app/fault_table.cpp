#include "firmware/app/fault_table.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "firmware/safety/fault_codes.h"
#include "firmware/safety/supervisor.h"

namespace llrr::firmware {
namespace {

const char* reaction_text(FaultCode c) {
  switch (stop_category(c)) {
    case StopCategory::k0: return "immediate disable";
    case StopCategory::k1: return "controlled stop, then disable";
    case StopCategory::k2: return "controlled stop, then hold";
  }
  return "immediate disable";
}

const char* scope_text(FaultCode c) {
  return fault_scope(c) == FaultScope::kFaultyJoint ? "faulty joint" : "all joints";
}

// The category when the data name the failed position channel (boards with joint sensors);
// the same channel-independent rule for either channel, so one of them answers.
StopCategory category_channel_named(FaultCode c) { return stop_category(c, PositionChannel::kMotorEncoder); }

}  // namespace

std::string fault_table_text() {
  std::string out = "code  name                   category  scope         reaction                       reset while present\n";
  char line[192];
  for (FaultCode c : kAllFaultCodes) {
    std::snprintf(line, sizeof line, "%4d  %-22s %8d  %-12s  %-30s %s\n", static_cast<int>(c), fault_name(c),
                  static_cast<int>(stop_category(c)), scope_text(c), reaction_text(c),
                  fault_blocks_reset(c) ? "refused" : "allowed");
    out += line;
  }
  // The codes whose reaction depends on the board and on which channel the data show failed.
  std::string held;
  for (FaultCode c : kAllFaultCodes) {
    if (category_channel_named(c) == stop_category(c)) continue;
    held += (held.empty() ? "" : ", ") + std::to_string(static_cast<int>(c)) + " " + fault_name(c);
  }
  if (!held.empty()) {
    out += "\nOn a board with joint sensors, when the data name the failed position channel, these are category 2 in\n"
           "the faulty joint (a controlled stop from the measured state, then a hold on the healthy channel;\n"
           "firmware/safety/README.md, \"Holding on the healthy channel\"): " +
           held + ".\n";
  }
  return out;
}

std::string fault_table_json() {
  nlohmann::json faults = nlohmann::json::array();
  for (FaultCode c : kAllFaultCodes) {
    faults.push_back({{"code", static_cast<int>(c)},
                      {"name", fault_name(c)},
                      {"category", static_cast<int>(stop_category(c))},
                      // Boards with joint sensors, the failed position channel named by the data.
                      {"category_channel_named", static_cast<int>(category_channel_named(c))},
                      {"scope", scope_text(c)},
                      {"reaction", reaction_text(c)},
                      {"blocks_reset", fault_blocks_reset(c)}});
  }
  return nlohmann::json{{"faults", faults}}.dump(2) + "\n";
}

}  // namespace llrr::firmware
