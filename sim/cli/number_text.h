#pragma once
// One syntax for every number typed on a command line of the project (option values and
// the numbers inside specs such as --inject estop@2.5):
//   [+|-] (digits [. [digits]] | . digits) [(e|E) [+|-] digits]
// (std::from_chars' general format, plus a leading '+'): "2.5", "-1e-3", "+5", ".5", "5.".
// The whole text must be the number: no spaces, no units, no hexadecimal, no separators.
// "nan", "inf", "infinity" and magnitudes beyond the largest double (1.8e308) are numbers
// but not finite; tiny magnitudes (1e-320) round to the nearest double (subnormal or 0).
// Not real-time (the callers parse before a session starts).
#include <string>
#include <string_view>

namespace llrr::cli {

enum class NumberStatus : unsigned char { kFinite, kNotFinite, kMalformed };

struct ParsedNumber {
  NumberStatus status = NumberStatus::kMalformed;
  double value = 0.0;  // meaningful when kFinite
};

ParsedNumber parse_number_text(std::string_view text);

// "'abc' is not a number" / "'nan' is not a finite number"; empty when finite.
std::string number_problem(std::string_view text, const ParsedNumber& n);

// A number as messages print it (%g: "0.001", "86400", "1e+07").
std::string number_g(double v);

}  // namespace llrr::cli
