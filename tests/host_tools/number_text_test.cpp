// The shared number syntax (cli/number_text.h): what is a number, what is a finite one.
#include "sim/cli/number_text.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <string>

namespace llrr::cli {
namespace {

// Appended, not chained with operator+: GCC 12 reports a false -Wrestrict on the chain.
std::string quoted(const char* text, const char* tail) {
  std::string s = "'";
  s += text;
  s += tail;
  return s;
}

TEST(NumberText, FiniteNumbers) {
  const std::pair<const char*, double> cases[] = {
      {"0", 0.0}, {"2.5", 2.5}, {"-1e-3", -1e-3}, {"+5", 5.0}, {".5", 0.5}, {"5.", 5.0}, {"1E3", 1000.0},
      {"86400", 86400.0},
  };
  for (const auto& [text, value] : cases) {
    const ParsedNumber n = parse_number_text(text);
    EXPECT_EQ(n.status, NumberStatus::kFinite) << text;
    EXPECT_EQ(n.value, value) << text;
    EXPECT_TRUE(number_problem(text, n).empty()) << text;
  }
}

// std::stod throws out_of_range on these, though they are ordinary (subnormal) doubles.
TEST(NumberText, TinyMagnitudesRoundToTheNearestDouble) {
  const ParsedNumber sub = parse_number_text("1e-320");
  EXPECT_EQ(sub.status, NumberStatus::kFinite);
  EXPECT_GT(sub.value, 0.0);
  EXPECT_LT(sub.value, DBL_MIN) << "subnormal";
  EXPECT_EQ(std::fpclassify(sub.value), FP_SUBNORMAL);
  const ParsedNumber under = parse_number_text("-1e-400");
  EXPECT_EQ(under.status, NumberStatus::kFinite);
  EXPECT_EQ(under.value, 0.0);
}

TEST(NumberText, NotFinite) {
  for (const char* text : {"nan", "NaN", "-nan", "inf", "-inf", "+inf", "infinity", "1e400", "-1e999"}) {
    const ParsedNumber n = parse_number_text(text);
    EXPECT_EQ(n.status, NumberStatus::kNotFinite) << text;
    EXPECT_EQ(number_problem(text, n), quoted(text, "' is not a finite number"));
  }
}

TEST(NumberText, Malformed) {
  for (const char* text : {"", "abc", "1.5abc", " 1", "1 ", "0x10", "1,5", "++1", "+-1", "--1", "-+1", "1e", "e5",
                           ".", "+", "-", "2s", "1_000", "nanx"}) {
    const ParsedNumber n = parse_number_text(text);
    EXPECT_EQ(n.status, NumberStatus::kMalformed) << "'" << text << "'";
    EXPECT_EQ(number_problem(text, n), quoted(text, "' is not a number"));
  }
}

}  // namespace
}  // namespace llrr::cli
