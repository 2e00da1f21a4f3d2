// What the text writers share: numbers printed with enough digits to round-trip (%.9g for float32), so the
// same inputs always give the same bytes, and C++ string literals.
#pragma once
#include <cstdio>
#include <string>

#include "colorimetry.h"

namespace nk {

// One number in printf's `format` ("%.9g"): the outputs' bytes were defined by it.
inline std::string num(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The three components as float32, %.9g, separated by `sep`.
inline std::string floats(const Vec3& v, const std::string& sep = ", ") {
  return num("%.9g", static_cast<float>(v[0])) + sep + num("%.9g", static_cast<float>(v[1])) + sep +
         num("%.9g", static_cast<float>(v[2]));
}

// A C++ string literal of s (quotes and backslashes escaped, newlines as \n, other control characters as spaces).
inline std::string literal(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20)
      out += ' ';
    else
      out += c;
  }
  return out + "\"";
}

}  // namespace nk
