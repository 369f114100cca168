#pragma once
// The number syntax of every configuration file (documented in firmware/README.md,
// "Configuration files"). YAML 1.1 would read `010` as octal 8 and `0x10` as 16 anywhere;
// here a number is decimal, hexadecimal only where an accessor asks for it (CAN ids), and a
// leading zero is refused rather than guessed at.
#include <cstdint>
#include <string_view>

namespace llrr::sim::yaml {

// Each returns nullptr and sets `out`, or returns why `text` is refused (and leaves `out`).
// Integer: [+-]?(0|[1-9][0-9]*).
const char* parse_decimal_integer(std::string_view text, std::int64_t& out) noexcept;
// An integer as above, or 0x / 0X followed by 1..16 hex digits (no sign).
const char* parse_integer_or_hex(std::string_view text, std::int64_t& out) noexcept;
// Real: [+-]? mantissa [eE[+-]?digits], mantissa one of 0, [1-9][0-9]*, either followed by
// '.' and optional digits, or '.' digits; no leading zero before other digits (`007.5`).
// .inf / .nan (YAML's spellings) and overflow are refused.
const char* parse_decimal_real(std::string_view text, double& out) noexcept;

}  // namespace llrr::sim::yaml
