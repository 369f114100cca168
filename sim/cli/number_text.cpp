#include "sim/cli/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace llrr::cli {
namespace {

// from_chars reports a tiny or huge magnitude as out of range without a value: strtod
// (C locale: the tools never call setlocale) tells which one it was and rounds it.
ParsedNumber out_of_range(std::string_view text) {
  const std::string copy(text);
  const double v = std::strtod(copy.c_str(), nullptr);
  if (std::isinf(v)) return {NumberStatus::kNotFinite, 0.0};
  return {NumberStatus::kFinite, v};
}

}  // namespace

ParsedNumber parse_number_text(std::string_view text) {
  std::string_view body = text;
  if (!body.empty() && body.front() == '+') {
    body.remove_prefix(1);
    // "+-1" and "++1" are not numbers; from_chars would read the second sign.
    if (!body.empty() && (body.front() == '+' || body.front() == '-')) return {};
  }
  if (body.empty()) return {};
  double v = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec == std::errc::invalid_argument || end != body.data() + body.size()) return {};
  if (ec == std::errc::result_out_of_range) return out_of_range(body);
  if (!std::isfinite(v)) return {NumberStatus::kNotFinite, 0.0};
  return {NumberStatus::kFinite, v};
}

std::string number_problem(std::string_view text, const ParsedNumber& n) {
  if (n.status == NumberStatus::kFinite) return {};
  // Appended, not chained with operator+: GCC 12 reports a false -Wrestrict on the chain.
  std::string out = "'";
  out += text;
  out += n.status == NumberStatus::kNotFinite ? "' is not a finite number" : "' is not a number";
  return out;
}

std::string number_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace llrr::cli
