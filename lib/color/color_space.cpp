#include "color_space.h"

#include <stdexcept>

namespace nk {

Vec3 mul(const Mat3& m, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i) r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  return r;
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

Mat3 inverse(const Mat3& m) {
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
      r[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;  // cofactor transpose
    }
  return r;
}

namespace {
const std::vector<ColorSpace>& spaces() {
  const Chromaticity d65{0.3127, 0.3290};
  static const std::vector<ColorSpace> all{
      {"srgb", {0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}, d65},                          // IEC 61966-2-1 / BT.709
      {"rec2020", {0.708, 0.292}, {0.170, 0.797}, {0.131, 0.046}, d65},                 // ITU-R BT.2020
      {"acescg", {0.713, 0.293}, {0.165, 0.830}, {0.128, 0.044}, {0.32168, 0.33767}}};  // SMPTE ST 2065-1 AP1
  return all;
}
}  // namespace

const std::vector<std::string>& color_space_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& cs : spaces()) v.push_back(cs.name);
    return v;
  }();
  return names;
}

ColorSpace color_space(const std::string& name) {
  for (const auto& cs : spaces())
    if (cs.name == name) return cs;
  const auto& n = color_space_names();
  std::string expected;
  for (size_t i = 0; i < n.size(); ++i) expected += (i ? i + 1 == n.size() ? " or " : ", " : "") + n[i];
  throw std::invalid_argument("unknown colour space '" + name + "': expected " + expected);
}

Vec3 xyz_from_chromaticity(Chromaticity c) { return {c.x / c.y, 1.0, (1 - c.x - c.y) / c.y}; }

Chromaticity chromaticity(const Vec3& v) {
  const double s = v[0] + v[1] + v[2];
  return {v[0] / s, v[1] / s};
}

Mat3 rgb_to_xyz(const ColorSpace& cs) {
  const Vec3 r = xyz_from_chromaticity(cs.red), g = xyz_from_chromaticity(cs.green), b = xyz_from_chromaticity(cs.blue);
  const Mat3 p{{{r[0], g[0], b[0]}, {r[1], g[1], b[1]}, {r[2], g[2], b[2]}}};
  const Vec3 s = mul(inverse(p), xyz_from_chromaticity(cs.white));  // scale each primary so R=G=B=1 is the white
  Mat3 m = p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] *= s[j];
  return m;
}

Mat3 bradford(const Vec3& src, const Vec3& dst) {
  const Mat3 b{{{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}}};
  const Vec3 s = mul(b, src), d = mul(b, dst);
  Mat3 scale{{{d[0] / s[0], 0, 0}, {0, d[1] / s[1], 0}, {0, 0, d[2] / s[2]}}};
  return mul(inverse(b), mul(scale, b));
}

Mat3 display_matrix(const ColorSpace& cs) {
  const ColorSpace srgb = color_space("srgb");
  if (cs.name == srgb.name) return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  return mul(inverse(rgb_to_xyz(srgb)),
             mul(bradford(xyz_from_chromaticity(cs.white), xyz_from_chromaticity(srgb.white)), rgb_to_xyz(cs)));
}

}  // namespace nk
