// The coated metal's 2D LUT on measured data: its limits (the bare metal at d = 0 and under an invisible film),
// energy, exactness at the nodes, the thickness count's ΔE00 guarantee, and independence of the thread count.
#include "film_lut.h"
#include "lut.h"  // the bare LUT, to compare a zero-thickness film against

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "catalog.h"
#include "ciede2000.h"
#include "dataset.h"
#include "test_support.h"

namespace nk {
namespace {

const WavelengthGrid kGrid;

Resampled on_grid(const std::string& dataset) {
  return resample(load_dataset(test::data(dataset)), kGrid, Interpolation::wavelength, Extrapolation::error);
}

const Colorimetry& srgb_d65() {
  static const Colorimetry c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""),
                                                kGrid, "D65", color_space("srgb"));
  return c;
}

// A non-absorbing film of one real index at every wavelength.
Resampled constant_index(double n) {
  Resampled r;
  r.n.assign(static_cast<size_t>(kGrid.size()), n);
  r.k.assign(r.n.size(), 0.0);
  return r;
}

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", x);
  return buf;
}

double max_abs_diff(const Vec3& a, const Vec3& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// max |a − b| over the channels, relative to b's largest channel: the tables step the film's phase along the
// thickness axis (film_lut.cpp), so their values match the per-point film_rgb to rounding, not bit for bit.
double max_rel_diff(const Vec3& a, const Vec3& b) {
  return max_abs_diff(a, b) / std::max({std::abs(b[0]), std::abs(b[1]), std::abs(b[2])});
}

// The bare LUT's value (lut.h's own path: FresnelMedium, real arithmetic) at every column of `axes`, and the
// largest difference from any row of `table`.
double worst_against_bare(const std::vector<Vec3>& table, const FilmAxes& axes, const Resampled& substrate, double n0,
                          int rows) {
  const std::vector<FresnelMedium> media = media_on_grid(substrate, n0);
  double worst = 0;
  for (int i = 0; i < axes.mu_count; ++i) {
    const Vec3 bare = spectral_rgb(media, srgb_d65(), film_axis_mu(axes, i));
    for (int j = 0; j < rows; ++j)
      worst = std::max(worst, max_abs_diff(table[static_cast<size_t>(j) * axes.mu_count + i], bare));
  }
  return worst;
}

// Each value's difference from the bare LUT is the Airy form's rounding against pbrt's real form, ~1e-16 per
// wavelength (Film.ZeroThicknessIsBareInterface: 6.7e-16), summed against weights whose total is Y = 1 and
// multiplied by xyz_to_rgb (entries up to 3.2 for sRGB): a few 1e-15 at most. 1e-12 leaves room for other
// spaces and grids without hiding a real error, which would be 1e-4 and up.
constexpr double kBareTolerance = 1e-12;

TEST(FilmLut, ZeroThicknessRowIsBareLut) {
  REQUIRE_DATA();
  struct Case {
    const char *substrate, *film;
    double n0;
  };
  const Case cases[] = {{"nk/freesnell/ti.nk", "nk/refractiveindex/TiO2-Sarkar.yml", 1.0},
                        {"nk/freesnell/ag.nk", "nk/refractiveindex/SiO2-Malitson.yml", 1.0},
                        {"nk/freesnell/au.nk", "nk/refractiveindex/Fe2O3-Querry-o.yml", 1.33}};
  double worst = 0;
  for (const Case& k : cases) {
    const Resampled sub = on_grid(k.substrate);
    const FilmAxes axes{64, 0, 300, 3};
    const std::vector<Vec3> t = compile_film_lut(film_spectrum(sub, on_grid(k.film), kGrid, k.n0), srgb_d65(), axes, 0);
    worst = std::max(worst, worst_against_bare(t, axes, sub, k.n0, 1));
  }
  EXPECT_LT(worst, kBareTolerance);  // 1.8e-15 measured
  RecordProperty("max_abs_error", sci(worst));
}

TEST(FilmLut, FilmOfAmbientIndexIsBareAtEveryThickness) {
  // N_f = n0 makes r01 = 0 exactly (thin_film.h): the film is a phase with |e^{2iβ}| = 1 and R is the bare one.
  REQUIRE_DATA();
  double worst = 0;
  for (double n0 : {1.0, 1.33}) {
    const Resampled sub = on_grid("nk/freesnell/ti.nk");
    const FilmAxes axes{64, 0, 1000, 17};
    const std::vector<Vec3> t =
        compile_film_lut(film_spectrum(sub, constant_index(n0), kGrid, n0), srgb_d65(), axes, 0);
    worst = std::max(worst, worst_against_bare(t, axes, sub, n0, axes.d_count));
  }
  EXPECT_LT(worst, kBareTolerance);  // 1.3e-15 measured
  RecordProperty("max_abs_error", sci(worst));
}

TEST(FilmLut, LosslessFilmOnSilverHasLuminanceAtMostOne) {
  // Silica absorbs nothing and silver only absorbs, so R ≤ 1 at every wavelength and Y = Σ R w_y ≤ Σ w_y = 1.
  // RGB components may exceed 1 (saturated colours outside sRGB), so the bound is checked on Y.
  REQUIRE_DATA();
  const FilmAxes axes{64, 0, 1000, 129};
  const FilmSpectrum sp =
      film_spectrum(on_grid("nk/freesnell/ag.nk"), on_grid("nk/refractiveindex/SiO2-Malitson.yml"), kGrid, 1.0);
  const std::vector<Vec3> t = compile_film_lut(sp, srgb_d65(), axes, 0);
  const Mat3 to_xyz = inverse(srgb_d65().xyz_to_rgb);
  double max_y = 0, min_y = 1;
  for (const Vec3& rgb : t) {
    const double y = mul(to_xyz, rgb)[1];
    max_y = std::max(max_y, y), min_y = std::min(min_y, y);
  }
  EXPECT_LE(max_y, 1 + 1e-12);  // 1 + 6.7e-16 measured, at grazing (R = 1; Σ w_y = 1 within rounding)
  EXPECT_GT(max_y, 0.999);      // grazing rows reach R = 1: the bound is approached, not trivially met
  EXPECT_GT(min_y, 0.5);        // silver stays bright under silica
  RecordProperty("max_y_minus_1", sci(max_y - 1));
}

TEST(FilmLut, TableValuesAreTheExactIntegral) {
  // 70 rows: two full blocks of 32 stepped rows and a partial one (film_lut.cpp's kBlock), against the
  // independent per-point sum film_rgb (an exp and a sincos per wavelength).
  REQUIRE_DATA();
  const FilmAxes axes{16, 20, 320, 70};
  const FilmSpectrum sp =
      film_spectrum(on_grid("nk/freesnell/ti.nk"), on_grid("nk/refractiveindex/TiO2-Sarkar.yml"), kGrid, 1.0);
  const std::vector<Vec3> t = compile_film_lut(sp, srgb_d65(), axes, 0);
  EXPECT_EQ(film_axis_mu(axes, 0), 1.0);
  EXPECT_EQ(film_axis_mu(axes, axes.mu_count - 1), 0.0);
  EXPECT_EQ(film_axis_d(axes, 0), 20.0);
  EXPECT_EQ(film_axis_d(axes, axes.d_count - 1), 320.0);
  double worst = 0;
  for (int j = 0; j < axes.d_count; ++j)
    for (int i = 0; i < axes.mu_count; ++i) {
      const double mu = film_axis_mu(axes, i), d = film_axis_d(axes, j);
      const Vec3 v = t[static_cast<size_t>(j) * axes.mu_count + i];
      const double rel = max_rel_diff(v, film_rgb(sp, srgb_d65(), mu, d));
      ASSERT_LT(rel, 1e-12) << i << " " << j;
      worst = std::max(worst, rel);
      // Nodes interpolate to themselves, up to the rounding of the position (1 − sqrt(μ))(n − 1) = i ± 1 ulp.
      ASSERT_LT(max_abs_diff(v, film_lookup_bilinear(t, axes, mu, d)), 1e-14) << i << " " << j;
    }
  EXPECT_GT(worst, 0);  // stepped, so not the per-point bits: the tolerance is what is tested
  RecordProperty("max_rel_diff_film_rgb", sci(worst));
}

TEST(FilmLut, BilinearLookupReproducesBilinearFunctionsAndClamps) {
  const FilmAxes axes{5, 100, 200, 4};
  // Bilinear in the axes' own variables: sqrt(μ) (the angle axis is uniform in it) and d.
  auto f = [](double mu, double d) {
    const double s = std::sqrt(mu);
    return Vec3{1 + 2 * s + 0.01 * d + 0.03 * s * d, s, -d};
  };
  std::vector<Vec3> t;
  for (int j = 0; j < axes.d_count; ++j)
    for (int i = 0; i < axes.mu_count; ++i) t.push_back(f(film_axis_mu(axes, i), film_axis_d(axes, j)));
  for (double mu : {0.0, 0.1, 0.37, 0.5, 0.99, 1.0})
    for (double d : {100.0, 101.0, 150.0, 166.6, 200.0}) {
      const Vec3 a = film_lookup_bilinear(t, axes, mu, d), b = f(mu, d);
      EXPECT_LT(max_abs_diff(a, b), 1e-12) << mu << " " << d;
    }
  EXPECT_EQ(film_lookup_bilinear(t, axes, 1.5, 50), f(1, 100));  // clamped on both axes
  EXPECT_EQ(film_lookup_bilinear(t, axes, -0.5, 900), f(0, 200));
  // NaN goes where nklut::lookup sends it: μ to grazing, d to d_min.
  EXPECT_EQ(film_lookup_bilinear(t, axes, std::nan(""), std::nan("")), f(0, 100));
}

// The 5 nm grid, for tests that exercise the search's machinery rather than a shipped material's numbers.
struct Coarse {
  WavelengthGrid grid;
  Colorimetry c;
  FilmSpectrum sp;
};
const Coarse& tantalum_5nm() {
  static const Coarse k = [] {
    Coarse r;
    r.grid.step_nm = 5;
    r.c = load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_search_path(""), r.grid, "D65",
                           color_space("srgb"));
    auto rs = [&](const char* f) {
      return resample(load_dataset(test::data(f)), r.grid, Interpolation::wavelength, Extrapolation::error);
    };
    r.sp = film_spectrum(rs("nk/freesnell/ta.nk"), rs("nk/refractiveindex/Ta2O5-Cheikh-amorphous.yml"), r.grid, 1.0);
    return r;
  }();
  return k;
}

TEST(FilmLut, ChosenSizeHoldsDeltaE00AtRandomPoints) {
  // Anodised titanium over 0-300 nm, the bronze-gold-purple-blue-green sequence, from 64 angle entries. Near
  // grazing the film's top interface reflects almost fully and the film becomes a sharp cavity: 64 uniform-cos
  // entries miss ΔE00 0.5 there (0.66), so the angle axis may grow.
  REQUIRE_DATA();
  const FilmSpectrum sp =
      film_spectrum(on_grid("nk/freesnell/ti.nk"), on_grid("nk/refractiveindex/TiO2-Sarkar.yml"), kGrid, 1.0);
  FilmSearch search;
  search.max_mu_count = 1024;
  const FilmThicknessChoice choice = film_thickness_count(sp, srgb_d65(), FilmAxes{64, 0, 300, 0}, 0, search);
  ASSERT_TRUE(choice.met) << choice.error.worst;
  EXPECT_LE(choice.error.worst, 0.5);
  const FilmAxes& axes = choice.axes;
  // Fresh random points, drawn here and checked against film_rgb directly (not through film_lut_error).
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const double mu = u(rng), d = 300 * u(rng);
    worst = std::max(worst, delta_e_rgb(film_lookup_bilinear(choice.table, axes, mu, d),
                                        film_rgb(sp, srgb_d65(), mu, d), color_space("srgb")));
  }
  EXPECT_LE(worst, 0.5);
  // The size is needed: one step back along d fails, already between rows at normal incidence (where the
  // fringes run fastest in d).
  FilmAxes coarser = axes;
  coarser.d_count = (axes.d_count + 1) / 2;
  const std::vector<Vec3> coarse = compile_film_lut(sp, srgb_d65(), coarser, 0);
  double coarse_worst = 0;
  for (int j = 0; j + 1 < coarser.d_count; ++j) {
    const double d = 0.5 * (film_axis_d(coarser, j) + film_axis_d(coarser, j + 1));
    coarse_worst = std::max(coarse_worst, delta_e_rgb(film_lookup_bilinear(coarse, coarser, 1, d),
                                                      film_rgb(sp, srgb_d65(), 1, d), color_space("srgb")));
  }
  EXPECT_GT(coarse_worst, 0.5);
  // And the table is not trivially smooth: the film's colour runs through its sequence along d.
  double span = 0;
  for (int j = 0; j < axes.d_count; ++j)
    span = std::max(
        span, delta_e_rgb(choice.table[0], choice.table[static_cast<size_t>(j) * axes.mu_count], color_space("srgb")));
  EXPECT_GT(span, 30);
  RecordProperty("mu_count", axes.mu_count);
  RecordProperty("d_count", axes.d_count);
  RecordProperty("search_worst_delta_e", sci(choice.error.worst));
  RecordProperty("random_worst_delta_e", sci(worst));
}

TEST(FilmLut, SearchTableIsTheCompiledTable) {
  // The search builds its table from nested grids (both axes refined), each refinement's rows stepped from their
  // own anchors: it must be compile_film_lut's table and the per-point film_rgb to rounding (1e-12 relative).
  REQUIRE_DATA();
  const Coarse& k = tantalum_5nm();
  FilmSearch search;
  search.max_mu_count = 200;
  search.max_delta_e = 2;  // the machinery, not a shipped table: a loose target keeps the test fast
  const FilmThicknessChoice choice = film_thickness_count(k.sp, k.c, FilmAxes{9, 0, 300, 0}, 0, search);
  ASSERT_TRUE(choice.met);
  EXPECT_GT(choice.axes.mu_count, 9);  // the angle axis did grow
  const std::vector<Vec3> t = compile_film_lut(k.sp, k.c, choice.axes, 0);
  ASSERT_EQ(t.size(), choice.table.size());
  double worst = 0;
  for (int j = 0; j < choice.axes.d_count; ++j)
    for (int i = 0; i < choice.axes.mu_count; ++i) {
      const size_t at = static_cast<size_t>(j) * choice.axes.mu_count + i;
      const Vec3 exact = film_rgb(k.sp, k.c, film_axis_mu(choice.axes, i), film_axis_d(choice.axes, j));
      worst = std::max({worst, max_rel_diff(choice.table[at], t[at]), max_rel_diff(choice.table[at], exact)});
    }
  EXPECT_LT(worst, 1e-12);
  RecordProperty("max_rel_diff", sci(worst));
  // And its error is film_lut_error's for that table (same points, same seed; ΔE of values equal to rounding).
  const FilmLutError e = film_lut_error(k.sp, k.c, choice.axes, choice.table, 0, search.random_points, search.seed);
  EXPECT_NEAR(e.worst, choice.error.worst, 1e-9);
  EXPECT_EQ(e.points, choice.error.points);
}

TEST(FilmLut, ResultsDoNotDependOnThreadCount) {
  REQUIRE_DATA();
  const Coarse& k = tantalum_5nm();
  const FilmAxes axes{32, 0, 300, 33};
  const std::vector<Vec3> one = compile_film_lut(k.sp, k.c, axes, 1);
  for (int threads : {2, 3, 7}) {
    const std::vector<Vec3> many = compile_film_lut(k.sp, k.c, axes, threads);
    ASSERT_EQ(many.size(), one.size());
    EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(Vec3)), 0) << threads << " threads";
  }
  FilmSearch search;
  search.max_mu_count = 200;
  search.max_delta_e = 2;
  search.random_points = 500;
  const FilmThicknessChoice a = film_thickness_count(k.sp, k.c, FilmAxes{9, 0, 300, 0}, 1, search);
  const FilmThicknessChoice b = film_thickness_count(k.sp, k.c, FilmAxes{9, 0, 300, 0}, 3, search);
  EXPECT_EQ(a.axes.d_count, b.axes.d_count);
  EXPECT_EQ(a.axes.mu_count, b.axes.mu_count);
  EXPECT_EQ(a.error.worst, b.error.worst);
  EXPECT_EQ(a.error.worst_mu, b.error.worst_mu);
  EXPECT_EQ(a.error.worst_d_nm, b.error.worst_d_nm);
  EXPECT_EQ(a.error.points, b.error.points);
  ASSERT_EQ(a.table.size(), b.table.size());
  EXPECT_EQ(std::memcmp(a.table.data(), b.table.data(), a.table.size() * sizeof(Vec3)), 0);
}

TEST(FilmLut, SearchStopsWhenTheAngleAxisAloneMissesTheTarget) {
  // Rows stay rows at every finer count, so an error between angle entries cannot be cured by thickness entries:
  // with a fixed angle axis of only 9 entries, titanium's film between them makes the search give up at once.
  REQUIRE_DATA();
  const FilmSpectrum sp =
      film_spectrum(on_grid("nk/freesnell/ti.nk"), on_grid("nk/refractiveindex/TiO2-Sarkar.yml"), kGrid, 1.0);
  const FilmThicknessChoice c = film_thickness_count(sp, srgb_d65(), FilmAxes{9, 0, 300, 0}, 0);
  EXPECT_FALSE(c.met);
  EXPECT_EQ(c.axes.mu_count, 9);
  EXPECT_LE(c.axes.d_count, 17);
  EXPECT_GT(c.error.angle_only, 0.5);
  // A cap reached first is reported the same way.
  FilmSearch capped_search;
  capped_search.max_mu_count = 1024;
  capped_search.max_d_count = 5;
  const FilmThicknessChoice capped = film_thickness_count(sp, srgb_d65(), FilmAxes{64, 0, 300, 0}, 0, capped_search);
  EXPECT_FALSE(capped.met);
  EXPECT_EQ(capped.axes.d_count, 5);
  EXPECT_GT(capped.error.thickness_only, 0.5);
}

// The search as nkc runs it (film_tables.cpp: 33 angle entries to start, the angle axis up to 256, ΔE00 0.5) on a
// shipped film, skipping the ΔE00 its bound rules out and computing every one: the same entry counts, table and
// error to the bit (worst, where, angle_only, thickness_only, points).
void expect_same_search(const char* substrate, const char* film, double d_max_nm, int threads) {
  const FilmSpectrum sp = film_spectrum(on_grid(substrate), on_grid(film), kGrid, 1.0);
  FilmSearch search;
  search.max_mu_count = 256;
  search.max_d_count = 2049;
  FilmSearch exhaustive = search;
  exhaustive.exhaustive = true;
  const FilmAxes start{33, 0, d_max_nm, 0};
  const FilmThicknessChoice a = film_thickness_count(sp, srgb_d65(), start, threads, search);
  const FilmThicknessChoice b = film_thickness_count(sp, srgb_d65(), start, 1, exhaustive);
  EXPECT_TRUE(a.met);
  EXPECT_EQ(a.met, b.met);
  EXPECT_EQ(a.axes.mu_count, b.axes.mu_count);
  EXPECT_EQ(a.axes.d_count, b.axes.d_count);
  ASSERT_EQ(a.table.size(), b.table.size());
  EXPECT_EQ(std::memcmp(a.table.data(), b.table.data(), a.table.size() * sizeof(Vec3)), 0);
  const FilmLutError &x = a.error, &y = b.error;
  const double xs[] = {x.worst, x.worst_mu, x.worst_d_nm, x.angle_only, x.thickness_only};
  const double ys[] = {y.worst, y.worst_mu, y.worst_d_nm, y.angle_only, y.thickness_only};
  EXPECT_EQ(std::memcmp(xs, ys, sizeof xs), 0) << x.worst << " " << y.worst << ", " << x.worst_mu << " " << y.worst_mu
                                               << ", " << x.worst_d_nm << " " << y.worst_d_nm;
  EXPECT_EQ(x.points, y.points);
  EXPECT_GT(x.worst, 0.05);  // a real error, not an empty check
}

TEST(FilmLut, BoundedCheckIsTheExhaustiveCheck) {
  REQUIRE_DATA();
  expect_same_search("nk/freesnell/ti.nk", "nk/refractiveindex/TiO2-Sarkar.yml", 300, 2);
  expect_same_search("nk/freesnell/ag.nk", "nk/refractiveindex/SiO2-Malitson.yml", 500, 3);
}

TEST(FilmLut, RejectsInvalidInput) {
  EXPECT_THROW(validate(FilmAxes{1, 0, 100, 5}), std::invalid_argument);
  EXPECT_THROW(validate(FilmAxes{8, 0, 100, 1}), std::invalid_argument);
  EXPECT_THROW(validate(FilmAxes{8, -1, 100, 5}), std::invalid_argument);
  EXPECT_THROW(validate(FilmAxes{8, 100, 100, 5}), std::invalid_argument);
  EXPECT_THROW(validate(FilmAxes{8, 0, std::nan(""), 5}), std::invalid_argument);
  EXPECT_NO_THROW(validate(FilmAxes{8, 0, 100, 5}));
  Resampled short_film = constant_index(1.5);
  short_film.n.pop_back(), short_film.k.pop_back();
  EXPECT_THROW(film_spectrum(constant_index(2), short_film, kGrid, 1.0), std::invalid_argument);
  // A spectrum on another grid than the colorimetry's.
  WavelengthGrid coarse;
  coarse.step_nm = 5;
  Resampled a, b;
  a.n.assign(static_cast<size_t>(coarse.size()), 2.0), a.k.assign(a.n.size(), 3.0);
  b.n.assign(a.n.size(), 1.5), b.k.assign(a.n.size(), 0.0);
  Colorimetry c;
  c.weights.x.assign(static_cast<size_t>(kGrid.size()), 0.0), c.weights.y = c.weights.x, c.weights.z = c.weights.x;
  EXPECT_THROW(compile_film_lut(film_spectrum(a, b, coarse, 1.0), c, FilmAxes{8, 0, 100, 5}, 1), std::invalid_argument);
  EXPECT_THROW(film_rgb(film_spectrum(a, b, coarse, 1.0), c, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace nk
