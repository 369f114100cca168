#include "host_tools/llrr_sim/arguments.h"

#include <charconv>
#include <cmath>
#include <exception>
#include <vector>

#include "sim/params/robot_params_yaml.h"

namespace llrr::tools {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// Parses without the option prefix so list errors can say which element failed.
std::optional<double> to_double(const std::string& raw) {
  const std::string s = trim(raw);
  if (s.empty()) return std::nullopt;
  // from_chars rejects a leading '+'; accept it as people write "+5".
  const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
  const char* end = s.data() + s.size();
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

}  // namespace

double parse_number(const std::string& text, const std::string& option) {
  const auto v = to_double(text);
  if (!v) throw UsageError(option + ": '" + text + "' is not a number");
  if (!std::isfinite(*v)) throw UsageError(option + ": '" + text + "' is not finite");
  return *v;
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
    const auto v = to_double(parts[j]);
    const std::string where = option + ": element " + std::to_string(j + 1) + " (" + kJointNames[j] + ") '" +
                              parts[j] + "' of '" + text + "'";
    if (!v) throw UsageError(where + " is not a number");
    if (!std::isfinite(*v)) throw UsageError(where + " is not finite");
    out[j] = *v;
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
