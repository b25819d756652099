#pragma once
// Checks of numeric options. Numbers are decimal, read as CSV cells are
// (io::parse_number): CLI11 alone takes "0x10" as 16 and "0x0.8" as 0.5.
// NaN is refused too: CLI11's PositiveNumber and NonNegativeNumber are
// ranges, and NaN compares false with both ends, so `--duration nan` passed
// them and was then silently ignored.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <optional>
#include <string>

#include "resotherm/io/blanks.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::app {

// The option's value if it is a finite decimal number; the text is left
// trimmed of blanks for CLI11's conversion after the checks ("2 " passed a
// check, then failed to convert).
inline std::optional<double> decimal_value(std::string& text) {
  const io::ParsedNumber p = io::parse_number(text);
  if (p.problem != io::NumberProblem::none) return std::nullopt;
  text = std::string(io::trim_blanks(text));
  return p.value;
}

// Every floating-point option (cli.cpp adds it, as a transform: a check
// would be given a copy of the text to trim).
inline const CLI::Validator decimal_number(
    [](std::string& text) -> std::string {
      return decimal_value(text) ? std::string() : fmt::format("must be a finite decimal number, not '{}'", text);
    },
    "");

// Every integer option (cli.cpp adds it, a transform): decimal digits, an
// optional sign ('-' only where negative values exist), within 64 bits;
// written back without blanks or leading zeros (CLI11 alone takes "010" as
// 8, "0x10" as 16, and clamps 2^64 to 2^64 − 1).
inline CLI::Validator integer_number(bool allow_negative) {
  return CLI::Validator(
      [allow_negative](std::string& text) -> std::string {
        std::string t(io::trim_blanks(text));
        const bool negative = !t.empty() && t.front() == '-';
        if (!t.empty() && (t.front() == '+' || negative)) t.erase(0, 1);
        if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || (negative && !allow_negative))
          return fmt::format("must be a{} decimal integer, not '{}'", allow_negative ? "n" : " non-negative", text);
        t.erase(0, std::min(t.find_first_not_of('0'), t.size() - 1));
        if (t.size() > 19 && !(t.size() == 20 && !negative && t <= "18446744073709551615"))
          return fmt::format("must be a decimal integer of at most 18446744073709551615, not '{}'", text);
        text = (negative ? "-" : "") + t;
        return {};
      },
      "");
}

inline CLI::Validator finite_number(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        const std::optional<double> v = decimal_value(text);
        if (!v || *v < 0 || (!allow_zero && *v == 0))
          return fmt::format("must be a finite number {}, not '{}'", allow_zero ? ">= 0" : "> 0", text);
        return {};
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}

inline const CLI::Validator finite_positive = finite_number(false);
inline const CLI::Validator finite_non_negative = finite_number(true);

// A probability such as a confidence level: 0 < p < 1.
inline const CLI::Validator open_unit_interval(
    [](std::string& text) -> std::string {
      const std::optional<double> v = decimal_value(text);
      if (v && *v > 0 && *v < 1) return {};
      return fmt::format("must be in (0, 1), not '{}'", text);
    },
    "(0, 1)");

}  // namespace resotherm::app
