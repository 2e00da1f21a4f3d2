// RGB colour spaces by their primaries and white point, and the XYZ → RGB matrix derived from them.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace nk {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

Vec3 mul(const Mat3& m, const Vec3& v);
Mat3 mul(const Mat3& a, const Mat3& b);
Mat3 inverse(const Mat3& m);

struct Chromaticity {
  double x, y;
};

struct ColorSpace {
  std::string name;  // srgb, rec2020, acescg
  Chromaticity red, green, blue, white;
};

// The spaces nkc supports, by name (srgb, rec2020, acescg); throws std::invalid_argument listing them for an
// unknown name.
ColorSpace color_space(const std::string& name);
const std::vector<std::string>& color_space_names();

// RGB → XYZ for the space, white mapped to Y = 1 (SMPTE RP 177-1993, §3.3).
Mat3 rgb_to_xyz(const ColorSpace& cs);

// XYZ of a chromaticity at Y = 1.
Vec3 xyz_from_chromaticity(Chromaticity c);
Chromaticity chromaticity(const Vec3& xyz);

// Bradford chromatic adaptation from white src to white dst (Lindbloom, "Chromatic Adaptation"; the
// matrix is that of Lam 1985 as used in CIECAM97s): maps src exactly onto dst.
Mat3 bradford(const Vec3& src_white, const Vec3& dst_white);

// Linear RGB in `cs` to linear sRGB, Bradford-adapted between the whites: what a PNG of a render in `cs`
// shows (the identity for sRGB itself).
Mat3 display_matrix(const ColorSpace& cs);

}  // namespace nk
