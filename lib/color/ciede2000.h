// CIELAB and the CIEDE2000 colour difference (CIE 142-2001; as implemented and tested by Sharma, Wu &
// Dalal, "The CIEDE2000 color-difference formula", Color Res. Appl. 30(1), 2005).
#pragma once
#include "color_space.h"

namespace nk {

struct Lab {
  double l, a, b;
};

// CIE 1976 L*a*b* of XYZ relative to a white of Y = 1 (CIE 15:2004 §8.2.1).
Lab xyz_to_lab(const Vec3& xyz, const Vec3& white);

// ΔE00 with kL = kC = kH = 1.
double ciede2000(const Lab& a, const Lab& b);

// An upper bound on ciede2000(a, b) from the CIELAB difference alone, for skipping exact ΔE00 that cannot matter:
// ΔE00² ≤ ΔL² + 2 (2.25 Δa² + Δb²) (ciede2000.cpp derives it), with a slack for rounding.
double ciede2000_bound(const Lab& a, const Lab& b);

// ΔE00 between two linear RGB colours of a space, through XYZ and CIELAB with the space's white.
double delta_e_rgb(const Vec3& rgb1, const Vec3& rgb2, const ColorSpace& space);

}  // namespace nk
