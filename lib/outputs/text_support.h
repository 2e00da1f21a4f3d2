// What the text writers share: numbers printed with enough digits to round-trip (%.9g for float32), so the
// same inputs always give the same bytes, and C++ string literals.
#pragma once
#include <charconv>
#include <cmath>
#include <cstdint>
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

// Appends a float32 as "%.9g" prints it, by integer arithmetic, for 1e-4 <= |v| < 1e6 (the tables' values);
// returns false, appending nothing, for any other value. Exact: |v| = m 2^-sh with m < 2^24, so its 9 leading
// digits N and the rest are an integer division of m 10^k (< 2^68) by 2^sh, rounded half to even as printf
// rounds; %g then prints N × 10^(X − 8) in fixed notation (−4 <= X < 9) without trailing zeros.
inline bool append_float9(std::string& out, float v) {
  const float a = std::fabs(v);
  if (!(a >= 1e-4f && a < 1e6f)) return false;
  int e;
  const float fr = std::frexp(a, &e);  // a = fr 2^e, fr in [0.5, 1)
  const auto m = static_cast<unsigned __int128>(std::ldexp(fr, 24));
  const int sh = 24 - e;  // in [4, 38] over the range
  static constexpr uint64_t kPow10[] = {
      1ull,           10ull,           100ull,           1000ull,           10000ull,
      100000ull,      1000000ull,      10000000ull,      100000000ull,      1000000000ull,
      10000000000ull, 100000000000ull, 1000000000000ull, 10000000000000ull, 100000000000000ull};
  int x = static_cast<int>(std::floor((e - 1) * 0.30102999566398120));  // log10 of 2^(e−1) <= a, within one
  unsigned __int128 n = 0, rem = 0;
  for (int tries = 0; tries < 3; ++tries) {
    const int k = 8 - x;  // in [3, 13] over the range
    if (k < 0 || k > 14) return false;
    const unsigned __int128 scaled = m * kPow10[k];
    n = scaled >> sh, rem = scaled & ((static_cast<unsigned __int128>(1) << sh) - 1);
    if (n >= kPow10[9])
      ++x;
    else if (n < kPow10[8])
      --x;
    else
      break;
  }
  if (n < kPow10[8] || n >= kPow10[9]) return false;
  const unsigned __int128 half = static_cast<unsigned __int128>(1) << (sh - 1);
  if (rem > half || (rem == half && (n & 1))) ++n;
  if (n == kPow10[9]) n = kPow10[8], ++x;
  if (x < -4 || x >= 9) return false;
  char digits[9];
  uint64_t d = static_cast<uint64_t>(n);
  for (int i = 8; i >= 0; --i) digits[i] = static_cast<char>('0' + d % 10), d /= 10;
  int last = 8;  // the last digit printed: trailing zeros after the point are dropped
  while (last > x && last > 0 && digits[last] == '0') --last;
  if (v < 0) out += '-';
  if (x >= 0) {
    out.append(digits, static_cast<size_t>(x + 1));
    if (last > x) out += '.', out.append(digits + x + 1, static_cast<size_t>(last - x));
  } else {
    out += "0.", out.append(static_cast<size_t>(-x - 1), '0'), out.append(digits, static_cast<size_t>(last + 1));
  }
  return true;
}

// Appends the three components as float32, %.9g, separated by `sep`.
inline void append_floats(std::string& out, const Vec3& v, const char* sep = ", ") {
  for (int c = 0; c < 3; ++c) {
    if (c > 0) out += sep;
    const float f = static_cast<float>(v[c]);
    if (!append_float9(out, f)) append_num(out, "%.9g", f);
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
