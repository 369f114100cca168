#pragma once
// Strict parsing of llrr-sim's option values. Every error names the option it came from.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "sim/params/robot_params.h"

namespace llrr::tools {

// A command-line mistake: printed as "llrr-sim: error: <what>", exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One finite number, the whole text (no trailing junk), e.g. "2.5", "-1e-3".
double parse_number(const std::string& text, const std::string& option);
// Exactly three finite comma-separated numbers in joint order hip,knee,ankle: "0.3,-0.2,0.1".
std::array<double, sim::kJointCount> parse_triple(const std::string& text, const std::string& option);

// The Table 2 defaults, or the YAML file (errors become UsageError naming --params).
sim::RobotParams load_params_option(const std::optional<std::string>& path);

}  // namespace llrr::tools
