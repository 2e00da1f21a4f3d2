// What the text writers share: numbers printed with enough digits to round-trip (%.9g for float32), so the
// same inputs always give the same bytes, and C++ string literals.
#pragma once
#include <charconv>
#include <cstdio>
#include <string>

#include "colorimetry.h"

namespace nk {

// Appends v as printf's `format` ("%.9g", "%.17g", "%g", "%.3f": the outputs' bytes were defined by it) would
// print it, through std::to_chars, which is specified to give printf's characters in the C locale (and is several
// times faster than snprintf, the text writers' main cost). Any other format goes to snprintf.
inline void append_num(std::string& out, const char* format, double v) {
  char buf[64];
  const char* f = format;
  int precision = 6;  // printf's default
  if (f[0] == '%' && f[1] == '.') {
    precision = 0;
    for (f += 2; *f >= '0' && *f <= '9'; ++f) precision = 10 * precision + (*f - '0');
  } else if (f[0] == '%') {
    ++f;
  }
  if ((f[0] == 'g' || f[0] == 'f') && f[1] == 0) {
    const auto fmt = f[0] == 'g' ? std::chars_format::general : std::chars_format::fixed;
    const auto r = std::to_chars(buf, buf + sizeof buf, v, fmt, precision);
    if (r.ec == std::errc()) {
      out.append(buf, r.ptr);
      return;
    }
  }
  std::snprintf(buf, sizeof buf, format, v);
  out += buf;
}

// One number in printf's `format`.
inline std::string num(const char* format, double v) {
  std::string s;
  append_num(s, format, v);
  return s;
}

// Appends the three components as float32, %.9g, separated by `sep`.
inline void append_floats(std::string& out, const Vec3& v, const char* sep = ", ") {
  for (int c = 0; c < 3; ++c) {
    if (c > 0) out += sep;
    append_num(out, "%.9g", static_cast<float>(v[c]));
  }
}

// The three components as float32, %.9g, separated by `sep`.
inline std::string floats(const Vec3& v, const std::string& sep = ", ") {
  std::string s;
  append_floats(s, v, sep.c_str());
  return s;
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
