#include "host_tools/llrr_sim/arguments.h"

#include <exception>
#include <vector>

#include "sim/cli/number_text.h"
#include "sim/params/robot_params_yaml.h"

namespace llrr::tools {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// Parses without the option prefix so list errors can say which element failed.
cli::ParsedNumber to_number(const std::string& raw) { return cli::parse_number_text(trim(raw)); }

}  // namespace

double parse_number(const std::string& text, const std::string& option) {
  const cli::ParsedNumber n = to_number(text);
  if (n.status != cli::NumberStatus::kFinite) throw UsageError(option + ": " + cli::number_problem(text, n));
  return n.value;
}

std::array<double, sim::kJointCount> parse_triple(const std::string& text, const std::string& option) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() != sim::kJointCount) {
    throw UsageError(option + ": expected 3 comma-separated numbers (hip,knee,ankle), got " +
                     std::to_string(parts.size()) + " in '" + text + "'");
  }
  static constexpr const char* kJointNames[] = {"hip", "knee", "ankle"};
  std::array<double, sim::kJointCount> out{};
  for (std::size_t j = 0; j < sim::kJointCount; ++j) {
    const cli::ParsedNumber n = to_number(parts[j]);
    if (n.status != cli::NumberStatus::kFinite) {
      throw UsageError(option + ": element " + std::to_string(j + 1) + " (" + kJointNames[j] + ") of '" + text +
                       "': " + cli::number_problem(parts[j], n));
    }
    out[j] = n.value;
  }
  return out;
}

sim::RobotParams load_params_option(const std::optional<std::string>& path) {
  if (!path) return sim::RobotParams{};
  try {
    return sim::load_robot_params(*path);
  } catch (const std::exception& e) {
    throw UsageError(std::string("--params: ") + e.what());
  }
}

}  // namespace llrr::tools
