// The rough-metal tables of a compiled metal: GGX single-scatter albedo with its own Fresnel, the
// hemispherical average Fresnel and Kulla & Conty's multiple-scattering colour, from the exact spectra.
#pragma once
#include <vector>

#include "compile_catalog.h"
#include "ggx_albedo.h"

namespace nk {

// The LUT at cos θ by linear interpolation in double (the index maths of nklut::lookup).
Vec3 lut_at(const std::vector<Vec3>& lut, AngleParam p, double cos_theta);

// E and E_avg on the recipe's grid, from the exact quadrature.
AlbedoTables albedo_tables(const Recipe& r);

// One metal's tables. E_F sums the LUT over the quadrature nodes (the geometry does not depend on the
// wavelength, so this is the per-wavelength integral up to the LUT's interpolation, < 1e-4); F_avg and
// F_ms come from the per-wavelength reflectances `media`.
RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const AlbedoGrid& grid, const AlbedoTables& albedo);

}  // namespace nk
