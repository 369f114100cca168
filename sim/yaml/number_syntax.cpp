#include "sim/yaml/number_syntax.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace llrr::sim::yaml {
namespace {

constexpr const char* kLeadingZero =
    "a leading zero is not allowed (YAML 1.1 would read it as octal): write the decimal number without it";
constexpr const char* kHexHere = "hexadecimal (0x...) is accepted only for CAN ids: write a decimal number";
constexpr const char* kTooLarge = "too large";

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

bool starts_hex(std::string_view s) noexcept {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s.size() >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
}

bool is_non_finite_spelling(std::string_view s) noexcept {
  std::string lower;
  for (const char c : s) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan" || lower == "inf" ||
         lower == "+inf" || lower == "-inf" || lower == "nan" || lower == "infinity" || lower == "-infinity";
}

}  // namespace

const char* parse_decimal_integer(std::string_view s, std::int64_t& out) noexcept {
  if (starts_hex(s)) return kHexHere;
  std::size_t i = 0;
  bool negative = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  const std::size_t first = i;
  while (i < s.size() && is_digit(s[i])) ++i;
  if (i == first || i != s.size()) return "expected an integer";
  if (s[first] == '0' && i - first > 1) return kLeadingZero;
  // Accumulate negatively so INT64_MIN is representable.
  std::int64_t v = 0;
  for (std::size_t k = first; k < i; ++k) {
    const int d = s[k] - '0';
    if (v < (std::numeric_limits<std::int64_t>::min() + d) / 10) return kTooLarge;
    v = v * 10 - d;
  }
  if (!negative) {
    if (v == std::numeric_limits<std::int64_t>::min()) return kTooLarge;
    v = -v;
  }
  out = v;
  return nullptr;
}

const char* parse_integer_or_hex(std::string_view s, std::int64_t& out) noexcept {
  if (!starts_hex(s)) return parse_decimal_integer(s, out);
  if (s[0] == '+' || s[0] == '-') return "a hexadecimal number takes no sign";
  const std::string_view digits = s.substr(2);
  if (digits.empty()) return "expected hexadecimal digits after 0x";
  std::uint64_t v = 0;
  for (const char c : digits) {
    int d = 0;
    if (is_digit(c)) {
      d = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      d = c - 'a' + 10;
    } else if (c >= 'A' && c <= 'F') {
      d = c - 'A' + 10;
    } else {
      return "expected hexadecimal digits after 0x";
    }
    if (v > (static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) >> 4)) return kTooLarge;
    v = (v << 4) | static_cast<std::uint64_t>(d);
  }
  out = static_cast<std::int64_t>(v);
  return nullptr;
}

const char* parse_decimal_real(std::string_view s, double& out) noexcept {
  if (is_non_finite_spelling(s)) return "must be a finite number";
  if (starts_hex(s)) return kHexHere;
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t int_first = i;
  while (i < s.size() && is_digit(s[i])) ++i;
  const std::size_t int_digits = i - int_first;
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return "expected a number";
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const std::size_t exp_first = i;
    while (i < s.size() && is_digit(s[i])) ++i;
    if (i == exp_first) return "expected a number";
  }
  if (i != s.size()) return "expected a number";
  if (int_digits > 1 && s[int_first] == '0') return kLeadingZero;
  // from_chars is locale-independent but takes no '+'.
  std::string_view body = s;
  if (body[0] == '+') body.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Underflow to zero or a subnormal: meaningless for a configuration value either way.
    return "out of the range of a double";
  }
  if (ec != std::errc() || end != body.data() + body.size()) return "expected a number";
  if (!std::isfinite(v)) return "must be a finite number";
  out = v;
  return nullptr;
}

}  // namespace llrr::sim::yaml
