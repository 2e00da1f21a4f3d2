// What RGB light transport costs for measured metals even with exact LUTs: a LUT makes one reflection exact,
// but an RGB renderer multiplies RGB at every further bounce, and the product of integrals is not the integral
// of the product. For n bounces off the same metal at the same angle, the exact colour is the illuminant-weighted
// CIE integral of R(λ, θ)^n; the RGB renderer's is (the exact one-bounce RGB)^n, channel by channel. Both are
// taken through the LUTs' own colorimetry (lib/color: weights, Bradford to the space's white, XYZ → RGB), and
// compared by CIEDE2000 (lib/color/ciede2000.h) in each space. Also: a search for RGB primaries that make the
// product cheapest (the rendering space for metals, docs/studies/rgb-transport-cost.md).
#pragma once
#include <string>
#include <vector>

#include "colorimetry.h"

namespace nk {

// Σ_λ w(λ) R(λ)^n: the XYZ of n reflections off a reflector of spectrum r (a perfect reflector has Y = 1).
Vec3 bounce_xyz(const std::vector<double>& r, const TristimulusWeights& w, int n);

// One metal at one angle: the exact XYZ of 1 to N bounces (xyz[n − 1]); nothing here depends on the RGB space.
struct BounceCase {
  std::string metal;
  double angle_deg = 0;
  std::vector<Vec3> xyz;
};

// The cases of a reflectance spectrum per angle (spectra[a] at angles_deg[a]), bounces 1 to max_bounces.
std::vector<BounceCase> bounce_cases(const std::string& metal, const std::vector<double>& angles_deg,
                                     const std::vector<std::vector<double>>& spectra, const TristimulusWeights& w,
                                     int max_bounces);

// n bounces in one space: the exact RGB (xyz_to_rgb · XYZ_n, what a spectral renderer converts to), the RGB
// product (xyz_to_rgb · XYZ_1)^n, and their CIEDE2000 through the space's own RGB → XYZ and white.
struct ProductCost {
  Vec3 exact, product;
  double de00 = 0;
};
ProductCost product_cost(const BounceCase& c, int n, const Colorimetry& space);

// ΔE00 statistics over every case, per bounce count (index n − 1).
struct CostSummary {
  std::string space;
  std::vector<double> mean, max;           // per n
  std::vector<std::string> worst;          // "metal at θ°", per n
  double mean_2_to_4 = 0, max_2_to_4 = 0;  // over n = 2..min(4, N): the optimiser's norms
};
CostSummary summarise_cost(const std::vector<BounceCase>& cases, const Colorimetry& space);

// The search for a rendering space for metals: the three primaries' xy chromaticities (white fixed) that
// minimise the ΔE00 of the product over n = 2..4 and every case, by its mean or its maximum, by Nelder-Mead
// (Nelder & Mead 1965; coefficients 1, 2, 1/2, 1/2) from the primaries of sRGB, Rec.2020 and ACEScg in turn,
// each restarted from its best point until a restart no longer improves. One-bounce values stay exact in any
// space (a LUT is integrated in it); spaces whose white lies outside the primaries' triangle are rejected.
enum class PrimaryNorm { mean, max };
struct PrimaryFit {
  ColorSpace space;          // named "nk-metals"
  double mean = 0, max = 0;  // ΔE00 over n = 2..4 at the optimum
  int evaluations = 0;
  std::vector<double> from_start;  // the norm each start reached (sRGB's, Rec.2020's, ACEScg's primaries)
};
PrimaryFit optimise_primaries(const std::vector<BounceCase>& cases, const Observer& obs, const Illuminant& ill,
                              const Chromaticity& white, PrimaryNorm norm, int max_evaluations);

}  // namespace nk
