// The two-bounce scene of issue #23's tests: two smooth gold mirrors at 45° in a uniform white environment; the
// camera sees the first, which shows the second, which shows the sky. Its closed forms: RGB transport gives
// LUT(45°)², spectral transport the compiler's own per-wavelength product Σ_λ w(λ) R(λ, 45°)².
#pragma once
#include <array>
#include <cmath>

#include "metal_library.h"
#include "recipe.h"
#include "spectral_fresnel.h"
#include "test_support.h"

namespace nk::test {

inline constexpr const char* kPeriscope = R"({"camera": {"position": [0, 0, 10], "look_at": [0, 0, 0], "fov": 2},
  "environment": [1, 1, 1],
  "objects": [
    {"type": "quad", "corner": [-0.7071, -1, -0.7071], "u": [1.4142, 0, 1.4142], "v": [0, 2, 0], "material": {"metal": "gold"}},
    {"type": "quad", "corner": [-5.7071, -1, 0.7071], "u": [1.4142, 0, -1.4142], "v": [0, 2, 0], "material": {"metal": "gold"}}]})";

struct PeriscopeClosedForm {
  nk::Vec3 lut2, spectral2;  // LUT(45°)² and Σ_λ w(λ) R(λ, 45°)², in the library's RGB space
};

inline PeriscopeClosedForm periscope_closed_form(const nkr::MetalLibrary& lib, int gold) {
  const nk::SpectralFresnel exact =
      nk::spectral_fresnel(nk::recipe_of(lib.luts[gold].meta, lib.catalog, lib.cie_catalog), lib.luts[gold].meta.source,
                           nk::data_search_path(data_root()));
  const float c45[2] = {std::sqrt(0.5f), std::sqrt(0.5f)};
  const std::array<double, 3> two = exact.walk_rgb(c45, 2);
  const nkr::Color lut = lib.fresnel(gold, c45[0]);
  return {{lut.r * lut.r, lut.g * lut.g, lut.b * lut.b}, {two[0], two[1], two[2]}};
}

}  // namespace nk::test
