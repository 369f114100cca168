#include "firmware/app/fault_table.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "firmware/safety/fault_codes.h"
#include "firmware/safety/supervisor.h"

namespace llrr::firmware {
namespace {

// IEC 60204-1 stop categories: 0 = power off at once (here the disabled bridges short the
// windings and brake), 1 = a controlled stop with power, then power off.
int stop_category(FaultCode c) { return fault_reaction(c) == FaultReaction::kImmediateDisable ? 0 : 1; }

const char* reaction_text(FaultCode c) {
  return fault_reaction(c) == FaultReaction::kImmediateDisable ? "immediate disable"
                                                               : "controlled stop, then disable";
}

// Every reaction acts on all three drives today (firmware/safety/README.md, "Known limitations").
constexpr const char* kScope = "all joints";

}  // namespace

std::string fault_table_text() {
  std::string out = "code  name                   category  scope       reaction                       reset while present\n";
  char line[192];
  for (FaultCode c : kAllFaultCodes) {
    std::snprintf(line, sizeof line, "%4d  %-22s %8d  %-10s  %-30s %s\n", static_cast<int>(c), fault_name(c),
                  stop_category(c), kScope, reaction_text(c), fault_blocks_reset(c) ? "refused" : "allowed");
    out += line;
  }
  return out;
}

std::string fault_table_json() {
  nlohmann::json faults = nlohmann::json::array();
  for (FaultCode c : kAllFaultCodes) {
    faults.push_back({{"code", static_cast<int>(c)},
                      {"name", fault_name(c)},
                      {"category", stop_category(c)},
                      {"scope", kScope},
                      {"reaction", reaction_text(c)},
                      {"blocks_reset", fault_blocks_reset(c)}});
  }
  return nlohmann::json{{"faults", faults}}.dump(2) + "\n";
}

}  // namespace llrr::firmware
