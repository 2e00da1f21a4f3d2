// The cheap Fresnel models engines use instead of the exact LUT, fitted to it, and their colour error
// against it: Schlick; the F82-tint model; and n, k reduced to three numbers each before Fresnel.
#pragma once
#include <string>
#include <vector>

#include "lut.h"

namespace nk {

// Schlick 1994: F(μ) = F0 + (1 − F0)(1 − μ)⁵ per channel, μ = cos θ.
Vec3 schlick(const Vec3& f0, double mu);

// Hoffman, "Fresnel Equations Considered Harmful" (EGSR 2019 talk): F(μ) = Schlick(μ) − a μ (1 − μ)⁶, with a
// chosen so that F(μ̄) matches the exact value at μ̄ = 1/7 (θ ≈ 81.8°, where metals' reflectance dips).
// tint = F(μ̄) / Schlick(μ̄) is the parameter a real-time engine exposes.
constexpr double kF82Mu = 1.0 / 7;
struct F82Tint {
  Vec3 f0, f82, tint, a;
};
F82Tint fit_f82_tint(const Vec3& f0, const Vec3& f82);
Vec3 f82_tint(const F82Tint& m, double mu);

// What an RGB renderer does without this compiler: three n and three k, then Fresnel per channel.
struct RgbIor {
  Vec3 n, k;
};
// n(λ) and k(λ) projected onto RGB like reflectance spectra (a constant spectrum c gives (c, c, c)),
// as Mitsuba's RGB variants do.
RgbIor project_ior(const Resampled& nk, const Colorimetry& c);
// n and k sampled at three wavelengths, one per channel.
constexpr double kRgbWavelengthsNm[3] = {630, 532, 465};
RgbIor sample_ior(const Resampled& nk, const WavelengthGrid& grid);
Vec3 rgb_ior_fresnel(const RgbIor& ior, double ambient_ior, double mu);

// Colour error of a model against the exact integral over θ = 0°, 0.5°, ..., 90°.
struct ModelError {
  double max_de = 0, mean_de = 0, angle_of_max_deg = 0;
  double max_de_below_60 = 0;  // the range where most of a sphere's pixels are
};

struct CheapModels {
  F82Tint f82;
  RgbIor projected, sampled;
  ModelError schlick_error, f82_error, projected_error, sampled_error;
};

CheapModels evaluate_cheap_models(const std::vector<FresnelMedium>& media, const Resampled& nk, const Colorimetry& c,
                                  const WavelengthGrid& grid, double ambient_ior);

}  // namespace nk
