// The rough-metal tables of a compiled metal: GGX single-scatter albedo with its own Fresnel, the
// hemispherical average Fresnel and Kulla & Conty's multiple-scattering colour, from the exact spectra.
#pragma once
#include <vector>

#include "colorimetry.h"
#include "fresnel.h"
#include "ggx_albedo.h"
#include "recipe.h"

namespace nk {

// E(μ, r) and E_avg(r) for F = 1, on the recipe's rough grid: one table for every metal.
struct AlbedoTables {
  int mu_count = 0, r_count = 0;
  std::vector<double> e, e_avg;
};

// The rough-metal tables of one metal (lib/microfacet; axes as in nklut::GgxAlbedo).
struct RoughTables {
  std::vector<Vec3> e_f;   // r_count × mu_count: single-scatter albedo with the metal's Fresnel
  Vec3 f_avg;              // 2 ∫ F μ dμ
  std::vector<Vec3> f_ms;  // per r: Kulla-Conty colour computed per wavelength, then integrated (exact for the model)
  std::vector<Vec3> f_ms_rgb;   // per r: the same from the RGB F_avg, as engines compute it
  std::vector<double> f_ms_de;  // per r: CIEDE2000 between the two
};

// The LUT at cos θ by linear interpolation in double (the index maths of nklut::lookup).
Vec3 lut_at(const std::vector<Vec3>& lut, AngleParam p, double cos_theta);

// E and E_avg on the recipe's grid, from the exact quadrature; the second from a grid already built (its
// weight sums), E_avg's cells on `threads` workers. Both give the same values, bit for bit.
AlbedoTables albedo_tables(const Recipe& r);
AlbedoTables albedo_tables(const AlbedoGrid& grid, int threads);

// One metal's tables. E_F sums the LUT over the quadrature nodes (the geometry does not depend on the
// wavelength, so this is the per-wavelength integral up to the LUT's interpolation, < 1e-4); F_avg and
// F_ms come from the per-wavelength reflectances `media`.
RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const AlbedoGrid& grid, const AlbedoTables& albedo);

}  // namespace nk
