// The rough-metal tables of a compiled metal: GGX single-scatter albedo with its own Fresnel, the
// hemispherical average Fresnel and Kulla & Conty's multiple-scattering colour, from the exact spectra.
#pragma once
#include <cstdint>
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

// Where every quadrature node of a grid falls in a LUT of `entries` entries spaced by `param`: lut_at's entry
// index and fraction, which do not depend on the metal, so they are found once per compile and every metal's
// E_F is then a weighted sum of lerps (the same doubles as lut_at's). Memory: 12 bytes a node, 12 MB for 32 × 32.
struct LutNodes {
  const AlbedoGrid* grid = nullptr;  // the weights; must outlive this
  size_t entries = 0;
  AngleParam param = AngleParam::cos_theta;
  std::vector<uint32_t> index;  // per node, cell-major as grid->cells
  std::vector<double> frac;
  std::vector<size_t> offset;  // per cell, where its nodes start
};
LutNodes lut_nodes(const AlbedoGrid& grid, AngleParam param, size_t entries);

// One metal's tables. E_F sums the LUT over the quadrature nodes (the geometry does not depend on the
// wavelength, so this is the per-wavelength integral up to the LUT's interpolation, < 1e-4); F_avg and
// F_ms come from the per-wavelength reflectances `media`.
RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const AlbedoGrid& grid, const AlbedoTables& albedo);
// The same from nodes already placed in the LUT (lut.size() must be nodes.entries, r.param nodes.param).
RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const LutNodes& nodes, const AlbedoTables& albedo);

}  // namespace nk
