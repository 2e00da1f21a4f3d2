// The reflectance-versus-angle LUT: the spectral Fresnel integral, turned into RGB, at N angles.
#pragma once
#include <string>
#include <vector>

#include "colorimetry.h"
#include "fresnel.h"
#include "recipe.h"
#include "spectral_grid.h"

namespace nk {

// cos θ of entry i of n, from normal (i = 0) to grazing (i = n − 1) inclusive.
double lut_cos_theta(AngleParam p, int i, int n);

// One medium per grid wavelength, relative to the ambient index.
std::vector<FresnelMedium> media_on_grid(const Resampled& nk, double ambient_ior);

// The exact integral at one angle: Σ R(λ, θ) w(λ) → XYZ → RGB.
Vec3 spectral_rgb(const std::vector<FresnelMedium>& media, const Colorimetry& c, double cos_theta);

// spectral_rgb at `count` angles at once, out[b] for cos_theta[b], bit for bit: kRgbBlock angles share each pass over
// the wavelengths (the LUT's inner loop, vectorised over the angles).
constexpr int kRgbBlock = 8;
void spectral_rgb_block(const std::vector<FresnelMedium>& media, const Colorimetry& c, const double* cos_theta,
                        int count, Vec3* out);

// The whole LUT, angles split over `threads` workers; the result does not depend on the thread count.
std::vector<Vec3> compile_lut(const std::vector<FresnelMedium>& media, const Colorimetry& c, AngleParam p, int n,
                              int threads);

}  // namespace nk
