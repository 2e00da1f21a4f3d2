// String formatting (libfmt: no fixed-size buffers) and joining names.
#pragma once
#include <fmt/format.h>

#include <string>
#include <vector>

namespace nk {

// "a, b, c" (or with another separator).
template <class Range>
std::string join(const Range& items, const std::string& sep = ", ") {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += sep;
    out += fmt::format("{}", s);
  }
  return out;
}

}  // namespace nk
