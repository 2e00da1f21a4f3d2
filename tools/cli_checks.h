// Option checks shared by the command-line tools: each names the allowed range in its message, which CLI11
// prefixes with the option ("--spp: expected an integer from 1 to 1048576, got 0") before exiting non-zero.
// Enum-valued options take their spellings and defaults from the library's nk::EnumNames table.
#pragma once
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <type_traits>

#include "enum_names.h"

namespace nk::cli {

// `kind` for the message: "an integer" or "a number".
template <typename T>
const char* kind() {
  return std::is_integral_v<T> ? "an integer" : "a number";
}

// lo ≤ value ≤ hi.
template <typename T>
CLI::Validator range(T lo, T hi) {
  return CLI::Validator(
      [lo, hi](std::string& in) {
        T v{};
        if (CLI::detail::lexical_cast(in, v) && v >= lo && v <= hi) return std::string();
        return fmt::format("expected {} from {} to {}, got {}", kind<T>(), lo, hi, in);
      },
      fmt::format("in [{}, {}]", lo, hi));
}

// value > 0 (finite).
inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& in) {
        double v = 0;
        if (CLI::detail::lexical_cast(in, v) && v > 0 && v <= std::numeric_limits<double>::max()) return std::string();
        return "expected a positive number, got " + in;
      },
      "POSITIVE");
}

// value ≥ 0 (finite).
inline CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& in) {
        double v = -1;
        if (CLI::detail::lexical_cast(in, v) && v >= 0 && v <= std::numeric_limits<double>::max()) return std::string();
        return "expected a non-negative number, got " + in;
      },
      "NON-NEGATIVE");
}

// 0 < value ≤ 1.
inline CLI::Validator fraction() {
  return CLI::Validator(
      [](std::string& in) {
        double v = 0;
        if (CLI::detail::lexical_cast(in, v) && v > 0 && v <= 1) return std::string();
        return "expected a number in (0, 1], got " + in;
      },
      "(0, 1]");
}

// Worker threads: 0 (all cores) to 4096.
inline CLI::Validator threads() { return range(0, 4096); }

// One of an enum's spellings (canonical names and aliases), listed as the library's table lists them.
template <typename E>
CLI::Validator one_of(const EnumNames<E>& names) {
  return CLI::Validator(
      [&names](std::string& in) {
        for (const auto& s : names.all_spellings())
          if (in == s) return std::string();
        return "unknown " + names.what() + " '" + in + "': expected " + names.expected();
      },
      "{" + CLI::detail::join(names.names(), ",") + "}");
}

}  // namespace nk::cli
