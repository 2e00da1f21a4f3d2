// The reflectance-versus-angle LUT: the spectral Fresnel integral, turned into RGB, at N angles.
#pragma once
#include <string>
#include <vector>

#include "cie.h"
#include "color_space.h"
#include "fresnel.h"
#include "recipe.h"
#include "spectral_grid.h"

namespace nk {

// cos θ of entry i of n, from normal (i = 0) to grazing (i = n − 1) inclusive.
double lut_cos_theta(AngleParam p, int i, int n);

// Everything between a spectrum and an RGB triple: observer, illuminant, weights and the matrix.
struct Colorimetry {
  Observer observer;
  Illuminant illuminant;
  ColorSpace space;
  TristimulusWeights weights;
  Vec3 white_xyz;   // the perfect reflector under the illuminant, integrated from the tables
  Mat3 xyz_to_rgb;  // Bradford from white_xyz to the space's white, then the space's XYZ → RGB
  std::vector<std::string> files;  // the tables it was read from (for build-system dependency files)
};
Colorimetry make_colorimetry(Observer obs, Illuminant ill, const ColorSpace& space);

// One medium per grid wavelength, relative to the ambient index.
std::vector<FresnelMedium> media_on_grid(const Resampled& nk, double ambient_ior);

// The exact integral at one angle: Σ R(λ, θ) w(λ) → XYZ → RGB.
Vec3 spectral_rgb(const std::vector<FresnelMedium>& media, const Colorimetry& c, double cos_theta);

// The whole LUT, angles split over `threads` workers; the result does not depend on the thread count.
std::vector<Vec3> compile_lut(const std::vector<FresnelMedium>& media, const Colorimetry& c, AngleParam p, int n, int threads);

}  // namespace nk
