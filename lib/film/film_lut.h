// The coated metal's LUT: the exact thin-film reflectance (thin_film.h) integrated over the visible spectrum,
// per angle and film thickness, with the same colorimetry as the bare-metal LUT (lut.h), as a 2D RGB table.
//
// Axes (FilmAxes):
// - μ = cos θ in the ambient, from 1 (column 0, normal incidence) to 0 (column mu_count − 1, grazing)
//   inclusive, uniform in sqrt(μ): μ_i = (1 − i/(mu_count − 1))², denser towards grazing, where a film's
//   colour changes fastest with angle.
// - d = film thickness in nm, uniform from d_min_nm (row 0) to d_max_nm (row d_count − 1) inclusive.
// - Row-major, d-major: value (row j = thickness, column i = angle) is table[j * mu_count + i].
//
// Each value is Σ_λ R(λ, μ, d) w(λ) → XYZ → RGB (Colorimetry::xyz_to_rgb), R the unpolarised Airy
// reflectance, w the perfect-reflector-normalised tristimulus weights: a perfect reflector has Y = 1.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "colorimetry.h"
#include "spectral_grid.h"
#include "thin_film.h"

namespace nk {

struct FilmAxes {
  int mu_count = 64;                     // angle entries, ≥ 2
  double d_min_nm = 0, d_max_nm = 1000;  // 0 ≤ d_min < d_max
  int d_count = 0;                       // thickness entries, ≥ 2: choose it with film_thickness_count
};

// Throws std::invalid_argument for axes no table can have (counts < 2, d_min < 0, d_max ≤ d_min, non-finite).
void validate(const FilmAxes&);

// μ of column i and d of row j. The formulas are exact at both ends (1 and 0, d_min and d_max), and a row
// or column of a grid is the same double in every grid that contains it (j/(n − 1) is one rounding of the
// same rational), so nested grids (count n inside 2n − 1) share their values bit for bit.
double film_axis_mu(const FilmAxes&, int i);
double film_axis_d(const FilmAxes&, int j);

// Film and substrate n, k (each resampled onto `grid`, as the bare LUT resamples its metal) and the ambient
// index, ready for the Airy sum. Throws std::invalid_argument when a table's length is not the grid's.
FilmSpectrum film_spectrum(const Resampled& substrate, const Resampled& film, const WavelengthGrid& grid,
                           double ambient_ior);

// The exact integral at one (μ, d), with an exp and a sincos per wavelength: the renderer's spectral mode and
// the tests' reference. A table's value at (film_axis_mu(i), film_axis_d(j)) is this function's value there to
// rounding (within 1e-12 of its largest channel; 4.4e-15 measured on the shipped films): the tables step the
// film's phase along the thickness axis instead (compile_film_lut).
Vec3 film_rgb(const FilmSpectrum&, const Colorimetry&, double mu, double d_nm);
Vec3 film_xyz(const FilmSpectrum&, const Colorimetry&, double mu, double d_nm);  // before xyz_to_rgb

// The 2D table (layout above). The d-independent Airy terms are computed once per (λ, μ) and shared by every
// row; along each column the phase factor exp(i φ d) is computed exactly every 32 rows and stepped by one
// complex multiply, exp(i φ (d + Δd)) = exp(i φ d) exp(i φ Δd), in between. Work items are (column, block of
// 32 rows) split over `threads` workers (0: all cores), each value one sequential sum written by index, so the
// table does not depend on the thread count. Throws std::invalid_argument for invalid axes or
// a spectrum whose length is not the colorimetry's.
std::vector<Vec3> compile_film_lut(const FilmSpectrum&, const Colorimetry&, const FilmAxes&, int threads);

// Bilinear interpolation of a table at (μ, d), both clamped to the axes' ranges as nklut::lookup clamps
// (a NaN μ goes to grazing, a NaN d to d_min).
Vec3 film_lookup_bilinear(const std::vector<Vec3>& table, const FilmAxes&, double mu, double d_nm);

// How far bilinear interpolation of a table strays from the exact integral, as CIEDE2000 in the table's own
// space (delta_e_rgb: XYZ and CIELAB relative to the space's white). Checked where linear interpolation errors
// peak, at the midpoints of every cell: in d at every grid μ, in μ at every grid d, and at the cell centres;
// and at `random_points` random (μ, d) (a fixed seed: the same points on every run and machine).
struct FilmLutError {
  double worst = 0;  // the largest ΔE00 over all the points checked
  double worst_mu = 1, worst_d_nm = 0;
  double angle_only = 0;      // the largest at μ-midpoints on grid rows: what mu_count alone costs
  double thickness_only = 0;  // the largest at d-midpoints on grid columns: what d_count alone costs
  long points = 0;            // how many points were checked
};
FilmLutError film_lut_error(const FilmSpectrum&, const Colorimetry&, const FilmAxes&, const std::vector<Vec3>& table,
                            int threads, int random_points = 2048, uint64_t seed = 0x5eed);

struct FilmSearch {
  double max_delta_e = 0.5;  // the target, ΔE00, at every check point
  int max_d_count = 4097;    // the cap on thickness entries (4096 cells)
  int max_mu_count = 0;      // above the given mu_count: the angle axis may grow too (n → 2n − 1), up to this
  int random_points = 2048;
  uint64_t seed = 0x5eed;
  // Compute ΔE00 at every check point (the reference): otherwise a point whose cheap upper bound of ΔE00 is below
  // an exact value already found in its row is left out (film_lut.cpp), which cannot change the error recorded.
  bool exhaustive = false;
};

// The thickness count: d_count = 2^k + 1 for k = 1, 2, … (each grid contains the last, so every exact value
// computed for one count is reused by the next), stopping at the first whose bilinear interpolation stays within
// max_delta_e of the exact integral at every check point (film_lut_error's points), or at the cap.
// Grid rows stay grid rows at every finer count, so an angle-only error above the target cannot be cured by
// more rows: with a fixed angle axis the search then stops (met = false, error.angle_only says why). When
// max_mu_count allows, the angle axis may be refined too (mu_count n → 2n − 1, nested the same way): at each
// step the search refines the axis whose own error (angle_only, thickness_only) is the larger, since the error
// at a point is about their sum.
struct FilmThicknessChoice {
  FilmAxes axes;            // the given axes with the chosen d_count (and mu_count, if it grew)
  FilmLutError error;       // at those axes
  bool met = false;         // error.worst ≤ max_delta_e
  std::vector<Vec3> table;  // compile_film_lut at those axes to rounding (its rows were stepped in nested grids)
};
FilmThicknessChoice film_thickness_count(const FilmSpectrum&, const Colorimetry&, FilmAxes axes, int threads,
                                         const FilmSearch& search = {});

}  // namespace nk
