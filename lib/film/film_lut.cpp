#include "film_lut.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "ciede2000.h"
#include "parallel.h"

namespace nk {
namespace {

using Terms = std::vector<FilmAngleTerms>;  // one per grid wavelength, for one μ
using Row = std::vector<Vec3>;

void check_lengths(const FilmSpectrum& sp, const Colorimetry& c) {
  const size_t n = sp.lambda_nm.size();
  if (sp.film.size() != n || sp.substrate.size() != n)
    throw std::invalid_argument("FilmSpectrum: film, substrate and lambda_nm differ in length");
  if (c.weights.x.size() != n || c.weights.y.size() != n || c.weights.z.size() != n)
    throw std::invalid_argument("film LUT: the spectrum has " + std::to_string(n) + " wavelengths, the colorimetry " +
                                std::to_string(c.weights.x.size()));
}

// X = Σ R w_x (and Y, Z) in one sequential sum per value, as spectral_rgb sums the bare metal.
Vec3 xyz_sum(const Terms& terms, const Colorimetry& c, double d) {
  const double* wx = c.weights.x.data();
  const double* wy = c.weights.y.data();
  const double* wz = c.weights.z.data();
  double x = 0, y = 0, z = 0;
  for (size_t l = 0; l < terms.size(); ++l) {
    const double r = reflectance_at(terms[l], d);
    x += r * wx[l], y += r * wy[l], z += r * wz[l];
  }
  return {x, y, z};
}

// The d-independent terms of every column of `axes`, one column per work item.
std::vector<Terms> column_terms(const FilmSpectrum& sp, const FilmAxes& axes, int threads) {
  std::vector<Terms> t(static_cast<size_t>(axes.mu_count));
  parallel_for(t.size(), threads,
               [&](size_t i) { t[i] = film_angle_terms(sp, film_axis_mu(axes, static_cast<int>(i))); });
  return t;
}

// Rows whose colour sums run side by side (rgb_of): each is one sequential sum, latency-bound alone.
constexpr size_t kRowGroup = 4;

// The d-independent terms of one column in separate arrays per component (structure of arrays), so that the
// loops over wavelengths below vectorise; copied from the column's Terms once per block of rows.
struct ColumnArrays {
  enum { kR01sRe, kR01sIm, kR12sRe, kR12sIm, kRsRe, kRsIm, kR01pRe, kR01pIm, kR12pRe, kR12pIm, kRpRe, kRpIm, kCount };
  std::vector<double> v[kCount];
  std::vector<double> e_re, e_im, step_re, step_im;  // the phase factor and its step per wavelength
  std::vector<double> r[kRowGroup];                  // R per wavelength of a group of rows
  explicit ColumnArrays(const Terms& t) {
    const size_t n = t.size();
    for (std::vector<double>& a : v) a.resize(n);
    e_re.resize(n), e_im.resize(n), step_re.resize(n), step_im.resize(n);
    for (std::vector<double>& a : r) a.resize(n);
    for (size_t l = 0; l < n; ++l) {
      const std::complex<double> c[6] = {t[l].r01s, t[l].r12s, t[l].r0112s, t[l].r01p, t[l].r12p, t[l].r0112p};
      for (int k = 0; k < 6; ++k) v[2 * k][l] = c[k].real(), v[2 * k + 1][l] = c[k].imag();
    }
  }
};

// exp(i φ d) (thin_film.cpp's round_trip): Im φ ≥ 0, so it never grows with d.
void phase_factor(const Terms& t, double d, double* re, double* im) {
  for (size_t l = 0; l < t.size(); ++l) {
    const double decay = std::exp(-t[l].phase_per_nm.imag() * d), angle = t[l].phase_per_nm.real() * d;
    re[l] = decay * std::cos(angle), im[l] = decay * std::sin(angle);
  }
}

// |r|² of the Airy sum r = (r01 + r12 e)/(1 + r01 r12 e), Born & Wolf §1.6.4, in real arithmetic: the same
// operations as thin_film.cpp's airy_reflectance.
inline double airy_r2(double ar, double ai, double br, double bi, double cr, double ci, double er, double ei) {
  const double num_re = ar + br * er - bi * ei, num_im = ai + br * ei + bi * er;
  const double den_re = 1 + cr * er - ci * ei, den_im = cr * ei + ci * er;
  return (num_re * num_re + num_im * num_im) / (den_re * den_re + den_im * den_im);
}

// Unpolarised R(λ) = (|r_s|² + |r_p|²)/2 at n wavelengths, v the 12 component arrays of ColumnArrays, e the phase
// factor: the loop the film search spends its time in (vectorised: raw restrict pointers). Built for AVX-512 (8
// doubles a vector; 3-5% less CPU than AVX2 on the project's machine), AVX2 and the baseline; this file is
// compiled with -ffp-contract=off (lib/nkc/CMakeLists.txt), so no clone fuses a multiply-add and all give the
// same bits.
__attribute__((target_clones("avx512f", "avx2", "default"))) void reflectances(const double* const* v, const double* __restrict er,
                                                                    const double* __restrict ei, double* __restrict r,
                                                                    size_t n) {
  const double* __restrict s0 = v[0], * __restrict s1 = v[1], * __restrict s2 = v[2];
  const double* __restrict s3 = v[3], * __restrict s4 = v[4], * __restrict s5 = v[5];
  const double* __restrict p0 = v[6], * __restrict p1 = v[7], * __restrict p2 = v[8];
  const double* __restrict p3 = v[9], * __restrict p4 = v[10], * __restrict p5 = v[11];
  for (size_t l = 0; l < n; ++l)
    r[l] = 0.5 * (airy_r2(s0[l], s1[l], s2[l], s3[l], s4[l], s5[l], er[l], ei[l]) +
                  airy_r2(p0[l], p1[l], p2[l], p3[l], p4[l], p5[l], er[l], ei[l]));
}

void reflectances(ColumnArrays& a, size_t row) {
  const double* v[ColumnArrays::kCount];
  for (int k = 0; k < ColumnArrays::kCount; ++k) v[k] = a.v[k].data();
  reflectances(v, a.e_re.data(), a.e_im.data(), a.r[row].data(), a.r[row].size());
}

// e ← e · step: exp(i φ (d + Δd)) = exp(i φ d) exp(i φ Δd), one complex multiply instead of exp and sincos.
__attribute__((target_clones("avx512f", "avx2", "default"))) void step_phase(double* __restrict er, double* __restrict ei,
                                                                  const double* __restrict sr,
                                                                  const double* __restrict si, size_t n) {
  for (size_t l = 0; l < n; ++l) {
    const double re = er[l] * sr[l] - ei[l] * si[l], im = er[l] * si[l] + ei[l] * sr[l];
    er[l] = re, ei[l] = im;
  }
}

void step_phase(ColumnArrays& a) {
  step_phase(a.e_re.data(), a.e_im.data(), a.step_re.data(), a.step_im.data(), a.e_re.size());
}

// The colours of the first `rows` rows of a's group: per row X = Σ R w_x (and Y, Z), each one sequential sum over
// the wavelengths as xyz_sum forms it; the rows' sums are independent, so side by side they overlap.
void rgb_of(const ColumnArrays& a, size_t rows, const Colorimetry& c, Vec3* out) {
  const double* wx = c.weights.x.data();
  const double* wy = c.weights.y.data();
  const double* wz = c.weights.z.data();
  double x[kRowGroup] = {}, y[kRowGroup] = {}, z[kRowGroup] = {};
  const double* r[kRowGroup];
  for (size_t b = 0; b < kRowGroup; ++b) r[b] = a.r[b].data();
  const size_t n = a.e_re.size();
  if (rows == kRowGroup) {
    for (size_t l = 0; l < n; ++l)
      for (size_t b = 0; b < kRowGroup; ++b) x[b] += r[b][l] * wx[l], y[b] += r[b][l] * wy[l], z[b] += r[b][l] * wz[l];
  } else {
    for (size_t b = 0; b < rows; ++b)
      for (size_t l = 0; l < n; ++l) x[b] += r[b][l] * wx[l], y[b] += r[b][l] * wy[l], z[b] += r[b][l] * wz[l];
  }
  for (size_t b = 0; b < rows; ++b) out[b] = mul(c.xyz_to_rgb, Vec3{x[b], y[b], z[b]});
}

// Rows are evaluated in blocks along the uniform thickness axis: the phase factor exactly (exp, sincos) at a
// block's first row, then stepped by one complex multiply per row. The rounding of the steps grows with
// their number; blocks of 32 keep it near 1e-14 relative, and a block's values do not depend on the threads.
constexpr size_t kBlock = 32;
static_assert(kBlock % kRowGroup == 0, "row groups within blocks");

// Which rows and columns of a fine grid to fill: rows row_first + k row_stride (k < row_count), the same for
// columns, all of fine axes `f`.
struct Fill {
  size_t row_first, row_stride, row_count;
  size_t col_first, col_stride, col_count;
};

// rows[J][I] = the exact integral at (film_axis_mu(f, I), film_axis_d(f, J)) for the rows and columns of `w`;
// each work item is one column (its phase step computed once).
void fill_grid(std::vector<Row>& rows, const std::vector<Terms>& columns, const Colorimetry& c, const FilmAxes& f,
               const Fill& w, int threads) {
  const double dd = (f.d_max_nm - f.d_min_nm) / (f.d_count - 1) * static_cast<double>(w.row_stride);
  parallel_for(w.col_count, threads, [&](size_t item) {
    const size_t I = w.col_first + item * w.col_stride;
    const Terms& t = columns[I];
    ColumnArrays a(t);
    phase_factor(t, dd, a.step_re.data(), a.step_im.data());
    Vec3 rgb[kRowGroup];
    for (size_t k0 = 0; k0 < w.row_count; k0 += kRowGroup) {  // a group never straddles a block: kRowGroup | kBlock
      const size_t group = std::min(kRowGroup, w.row_count - k0);
      for (size_t b = 0; b < group; ++b) {
        const size_t k = k0 + b;
        if (k % kBlock == 0)
          phase_factor(t, film_axis_d(f, static_cast<int>(w.row_first + k * w.row_stride)), a.e_re.data(),
                       a.e_im.data());
        else
          step_phase(a);
        reflectances(a, b);
      }
      rgb_of(a, group, c, rgb);
      for (size_t b = 0; b < group; ++b) rows[w.row_first + (k0 + b) * w.row_stride][I] = rgb[b];
    }
  });
}

// Where interpolation errors peak: the table's grid with every cell halved in both directions. Its even rows
// and columns are the table's own nodes (film_axis_* gives them the same doubles), the rest are midpoints.
FilmAxes fine_axes(const FilmAxes& a) {
  FilmAxes f = a;
  f.mu_count = 2 * a.mu_count - 1;
  f.d_count = 2 * a.d_count - 1;
  return f;
}

// CIELAB of RGB values in one space: delta_e_rgb's conversion, with its matrix and white found once.
struct LabOf {
  Mat3 m;
  Vec3 white;
  explicit LabOf(const ColorSpace& space) : m(rgb_to_xyz(space)), white(xyz_from_chromaticity(space.white)) {}
  Lab operator()(const Vec3& rgb) const { return xyz_to_lab(mul(m, rgb), white); }
};
// A Lab not yet computed (no RGB value converts to a NaN lightness but a NaN one, whose Lab is simply redone).
constexpr Lab kNoLab{std::numeric_limits<double>::quiet_NaN(), 0, 0};
using LabRow = std::vector<Lab>;

// Exact values on the fine grid of a table's axes, with the Airy terms of every fine column, and the CIELAB of
// each value once some check has needed it (the exact values stay as the grid refines; the table moves).
struct FineGrid {
  FilmAxes axes;               // the table's
  std::vector<Terms> columns;  // per fine column
  std::vector<Row> rows;       // per fine row, one value per fine column
  std::vector<LabRow> labs;    // the same shape: CIELAB of rows, or kNoLab
};

FineGrid make_fine(const FilmSpectrum& sp, const Colorimetry& c, const FilmAxes& axes, int threads) {
  const FilmAxes f = fine_axes(axes);
  const size_t rows = static_cast<size_t>(f.d_count), cols = static_cast<size_t>(f.mu_count);
  FineGrid g{axes, column_terms(sp, f, threads), std::vector<Row>(rows, Row(cols)),
             std::vector<LabRow>(rows, LabRow(cols, kNoLab))};
  fill_grid(g.rows, g.columns, c, f, Fill{0, 1, rows, 0, 1, cols}, threads);
  return g;
}

// d_count n → 2n − 1: every old fine row is a new even one (same d); only the new odd rows are computed.
void refine_thickness(FineGrid& g, const Colorimetry& c, int threads) {
  g.axes.d_count = 2 * g.axes.d_count - 1;
  const FilmAxes f = fine_axes(g.axes);
  std::vector<Row> rows(static_cast<size_t>(f.d_count));
  for (size_t J = 0; J < g.rows.size(); ++J) rows[2 * J] = std::move(g.rows[J]);
  for (size_t J = 1; J < rows.size(); J += 2) rows[J].resize(g.columns.size());
  fill_grid(rows, g.columns, c, f, Fill{1, 2, g.rows.size() - 1, 0, 1, g.columns.size()}, threads);
  g.rows = std::move(rows);
  std::vector<LabRow> labs(g.rows.size(), LabRow(g.columns.size(), kNoLab));
  for (size_t J = 0; J < g.labs.size(); ++J) labs[2 * J] = std::move(g.labs[J]);
  g.labs = std::move(labs);
}

// mu_count n → 2n − 1, the same way along the other axis: only the new odd columns are computed.
void refine_angle(FineGrid& g, const FilmSpectrum& sp, const Colorimetry& c, int threads) {
  g.axes.mu_count = 2 * g.axes.mu_count - 1;
  const FilmAxes f = fine_axes(g.axes);
  std::vector<Terms> columns(static_cast<size_t>(f.mu_count));
  for (size_t I = 0; I < g.columns.size(); ++I) columns[2 * I] = std::move(g.columns[I]);
  parallel_for(g.columns.size() - 1, threads, [&](size_t k) {
    columns[2 * k + 1] = film_angle_terms(sp, film_axis_mu(f, static_cast<int>(2 * k + 1)));
  });
  const size_t old_cols = g.columns.size();
  g.columns = std::move(columns);
  for (Row& old : g.rows) {
    Row row(g.columns.size());
    for (size_t I = 0; I < old.size(); ++I) row[2 * I] = old[I];
    old = std::move(row);
  }
  for (LabRow& old : g.labs) {
    LabRow row(g.columns.size(), kNoLab);
    for (size_t I = 0; I < old.size(); ++I) row[2 * I] = old[I];
    old = std::move(row);
  }
  fill_grid(g.rows, g.columns, c, f, Fill{0, 1, g.rows.size(), 1, 2, old_cols - 1}, threads);
}

std::vector<Vec3> table_from_fine(const FineGrid& g) {
  const FilmAxes& a = g.axes;
  std::vector<Vec3> table(static_cast<size_t>(a.mu_count) * a.d_count);
  for (int j = 0; j < a.d_count; ++j)
    for (int i = 0; i < a.mu_count; ++i) table[static_cast<size_t>(j) * a.mu_count + i] = g.rows[2 * j][2 * i];
  return table;
}

struct Worst {
  double de = -1, mu = 1, d = 0;
  long points = 0;
  void take(double e, double m, double dd) {
    ++points;
    if (e > de) de = e, mu = m, d = dd;
  }
  void merge(const Worst& w) {  // in index order, so the location reported is the first worst whatever the threads
    points += w.points;
    if (w.de > de) de = w.de, mu = w.mu, d = w.d;
  }
};

// The three kinds of check point: μ-midpoints on grid rows (angle_only), d-midpoints on grid columns
// (thickness_only), cell centres (only in the worst of all).
enum Kind { kAngle, kThickness, kCentre, kKinds };

// ΔE00 at every fine point that is not a table node, one fine row per work item: delta_e_rgb(interpolated, exact),
// the exact value's Lab kept in the grid for the next checks. What the check records is each row's largest ΔE00
// per kind and where it first occurs, so a point whose bound (ciede2000_bound) is below an exact ΔE00 already
// found in its row, of its kind (of any kind, for a centre), cannot change it: its ΔE00 is not computed unless
// `exhaustive` (FilmSearch::exhaustive). Each row's floor is the exact ΔE00 at its largest bound per kind.
FilmLutError midpoint_error(const std::vector<Vec3>& table, FineGrid& g, const ColorSpace& space, bool exhaustive,
                            int threads) {
  const FilmAxes f = fine_axes(g.axes);
  const LabOf lab(space);
  std::vector<Worst> all(g.rows.size()), angle(g.rows.size()), thickness(g.rows.size());
  parallel_for(g.rows.size(), threads, [&](size_t J) {
    const double d = film_axis_d(f, static_cast<int>(J));
    const bool grid_row = J % 2 == 0;
    const size_t first = grid_row ? 1 : 0, stride = grid_row ? 2 : 1;
    const size_t n = (g.columns.size() - first + stride - 1) / stride;
    std::vector<Lab> interp(n);
    std::vector<double> bound(n), de(n, -1);
    auto kind = [&](size_t k) { return grid_row ? kAngle : (first + k * stride) % 2 == 0 ? kThickness : kCentre; };
    double top[kKinds] = {-1, -1, -1}, floor[kKinds] = {-1, -1, -1};
    size_t at[kKinds] = {0, 0, 0};
    for (size_t k = 0; k < n; ++k) {
      const size_t I = first + k * stride;
      Lab& exact = g.labs[J][I];
      if (std::isnan(exact.l)) exact = lab(g.rows[J][I]);
      interp[k] = lab(film_lookup_bilinear(table, g.axes, film_axis_mu(f, static_cast<int>(I)), d));
      bound[k] = exhaustive ? std::numeric_limits<double>::infinity() : ciede2000_bound(interp[k], exact);
      if (bound[k] > top[kind(k)]) top[kind(k)] = bound[k], at[kind(k)] = k;
    }
    for (int c = 0; c < kKinds; ++c)
      if (top[c] >= 0) floor[c] = de[at[c]] = ciede2000(interp[at[c]], g.labs[J][first + at[c] * stride]);
    const double floor_all = std::max({floor[kAngle], floor[kThickness], floor[kCentre]});
    for (size_t k = 0; k < n; ++k) {
      const size_t I = first + k * stride;
      if (de[k] < 0 && bound[k] >= (kind(k) == kCentre ? floor_all : floor[kind(k)]))
        de[k] = ciede2000(interp[k], g.labs[J][I]);
      // A point left out counts, below every computed value (ΔE00 ≥ 0 > −1): it is not its row's worst.
      const double mu = film_axis_mu(f, static_cast<int>(I));
      all[J].take(de[k], mu, d);
      if (kind(k) == kAngle)
        angle[J].take(de[k], mu, d);
      else if (kind(k) == kThickness)
        thickness[J].take(de[k], mu, d);
    }
  });
  Worst w, a, t;
  for (size_t J = 0; J < g.rows.size(); ++J) w.merge(all[J]), a.merge(angle[J]), t.merge(thickness[J]);
  return {std::max(w.de, 0.0), w.mu, w.d, std::max(a.de, 0.0), std::max(t.de, 0.0), w.points};
}

// Reproducible uniform doubles in [0, 1) (splitmix64; std::uniform_real_distribution differs between libraries).
struct Random {
  uint64_t s;
  double next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// ΔE00 at random (μ, d). The Airy terms cost far more than one thickness, so the points come in groups of
// kPerAngle thicknesses at one random angle.
constexpr int kPerAngle = 16;

Worst random_error(const std::vector<Vec3>& table, const FilmSpectrum& sp, const Colorimetry& c, const FilmAxes& axes,
                   int points, uint64_t seed, int threads) {
  const LabOf lab(c.space);  // delta_e_rgb's conversion
  const int angles = (points + kPerAngle - 1) / kPerAngle;
  std::vector<Worst> worst(static_cast<size_t>(angles));
  parallel_for(worst.size(), threads, [&](size_t a) {
    Random rng{seed + 0x100000001b3ull * a};  // each angle's own stream: independent of the thread count
    const double mu = rng.next();
    const Terms terms = film_angle_terms(sp, mu);
    const int count = std::min(kPerAngle, points - static_cast<int>(a) * kPerAngle);
    double d[kPerAngle];
    for (int k = 0; k < count; ++k) d[k] = axes.d_min_nm + (axes.d_max_nm - axes.d_min_nm) * rng.next();
    // xyz_sum's values in fill_grid's kernels: the phase factor as reflectance_at forms it (film_round_trip), the
    // same Airy operations 4 wavelengths a vector, the same sequential sums, 4 thicknesses side by side.
    ColumnArrays arrays(terms);
    for (int k0 = 0; k0 < count; k0 += static_cast<int>(kRowGroup)) {
      const size_t group = std::min(kRowGroup, static_cast<size_t>(count - k0));
      for (size_t b = 0; b < group; ++b) {
        for (size_t l = 0; l < terms.size(); ++l) {
          const std::complex<double> e = film_round_trip(terms[l].phase_per_nm, d[k0 + b]);
          arrays.e_re[l] = e.real(), arrays.e_im[l] = e.imag();
        }
        reflectances(arrays, b);
      }
      Vec3 exact[kRowGroup];
      rgb_of(arrays, group, c, exact);
      for (size_t b = 0; b < group; ++b) {
        const double dd = d[k0 + b];
        worst[a].take(ciede2000(lab(film_lookup_bilinear(table, axes, mu, dd)), lab(exact[b])), mu, dd);
      }
    }
  });
  Worst w;
  for (const Worst& x : worst) w.merge(x);
  return w;
}

FilmLutError with_random(FilmLutError e, const Worst& r) {
  e.points += r.points;
  if (r.de > e.worst) e.worst = r.de, e.worst_mu = r.mu, e.worst_d_nm = r.d;
  return e;
}

// Linear position of x ∈ [0, n − 1] on n uniform entries: cell i0 ∈ [0, n − 2] and the fraction t ∈ [0, 1].
void cell(double x, int n, int& i0, double& t) {
  i0 = std::min(static_cast<int>(x), n - 2);
  t = x - i0;
}

}  // namespace

void validate(const FilmAxes& a) {
  if (a.mu_count < 2)
    throw std::invalid_argument("film LUT: mu_count must be at least 2, got " + std::to_string(a.mu_count));
  if (a.d_count < 2)
    throw std::invalid_argument("film LUT: d_count must be at least 2, got " + std::to_string(a.d_count));
  if (!(std::isfinite(a.d_min_nm) && std::isfinite(a.d_max_nm) && a.d_min_nm >= 0 && a.d_max_nm > a.d_min_nm))
    throw std::invalid_argument("film LUT: thickness range must satisfy 0 <= d_min < d_max, got " +
                                std::to_string(a.d_min_nm) + " to " + std::to_string(a.d_max_nm) + " nm");
}

// Uniform in sqrt(μ): near grazing a film is a sharp resonant cavity (its top surface reflects almost all)
// and its colour turns fast with angle, so the entries crowd there (μ = 0.05 at entry 0.78 (n − 1), not 0.95).
double film_axis_mu(const FilmAxes& a, int i) {
  if (i == a.mu_count - 1) return 0;
  const double s = 1 - static_cast<double>(i) / (a.mu_count - 1);
  return s * s;
}

double film_axis_d(const FilmAxes& a, int j) {
  if (j == a.d_count - 1) return a.d_max_nm;
  return a.d_min_nm + (a.d_max_nm - a.d_min_nm) * (static_cast<double>(j) / (a.d_count - 1));
}

FilmSpectrum film_spectrum(const Resampled& substrate, const Resampled& film, const WavelengthGrid& grid,
                           double ambient_ior) {
  const size_t n = static_cast<size_t>(grid.size());
  if (substrate.n.size() != n || substrate.k.size() != n || film.n.size() != n || film.k.size() != n)
    throw std::invalid_argument("film_spectrum: substrate and film must be resampled onto the grid (" +
                                std::to_string(n) + " wavelengths)");
  FilmSpectrum sp;
  sp.n0 = ambient_ior;
  for (size_t l = 0; l < n; ++l) {
    sp.lambda_nm.push_back(grid.at(static_cast<int>(l)));
    sp.film.emplace_back(film.n[l], film.k[l]);
    sp.substrate.emplace_back(substrate.n[l], substrate.k[l]);
  }
  return sp;
}

Vec3 film_xyz(const FilmSpectrum& sp, const Colorimetry& c, double mu, double d_nm) {
  check_lengths(sp, c);
  return xyz_sum(film_angle_terms(sp, mu), c, d_nm);
}

Vec3 film_rgb(const FilmSpectrum& sp, const Colorimetry& c, double mu, double d_nm) {
  return mul(c.xyz_to_rgb, film_xyz(sp, c, mu, d_nm));
}

std::vector<Vec3> compile_film_lut(const FilmSpectrum& sp, const Colorimetry& c, const FilmAxes& axes, int threads) {
  validate(axes);
  check_lengths(sp, c);
  const std::vector<Terms> columns = column_terms(sp, axes, threads);
  const size_t rows = static_cast<size_t>(axes.d_count), cols = static_cast<size_t>(axes.mu_count);
  std::vector<Row> grid(rows, Row(cols));
  fill_grid(grid, columns, c, axes, Fill{0, 1, rows, 0, 1, cols}, threads);
  std::vector<Vec3> table;
  table.reserve(rows * cols);
  for (const Row& row : grid) table.insert(table.end(), row.begin(), row.end());
  return table;
}

Vec3 film_lookup_bilinear(const std::vector<Vec3>& table, const FilmAxes& a, double mu, double d_nm) {
  // Clamped as nklut::lookup clamps: written so that a NaN μ goes to grazing and a NaN d to d_min.
  const double m = mu > 0 ? (mu < 1 ? mu : 1.0) : 0.0;
  const double d = d_nm > a.d_min_nm ? (d_nm < a.d_max_nm ? d_nm : a.d_max_nm) : a.d_min_nm;
  int i, j;
  double t, s;
  cell((1 - std::sqrt(m)) * (a.mu_count - 1), a.mu_count, i, t);
  cell((d - a.d_min_nm) / (a.d_max_nm - a.d_min_nm) * (a.d_count - 1), a.d_count, j, s);
  const Vec3* r0 = table.data() + static_cast<size_t>(j) * a.mu_count + i;
  const Vec3* r1 = r0 + a.mu_count;
  Vec3 v;
  for (int ch = 0; ch < 3; ++ch) {
    const double lo = r0[0][ch] + t * (r0[1][ch] - r0[0][ch]), hi = r1[0][ch] + t * (r1[1][ch] - r1[0][ch]);
    v[ch] = lo + s * (hi - lo);
  }
  return v;
}

FilmLutError film_lut_error(const FilmSpectrum& sp, const Colorimetry& c, const FilmAxes& axes,
                            const std::vector<Vec3>& table, int threads, int random_points, uint64_t seed) {
  validate(axes);
  check_lengths(sp, c);
  if (table.size() != static_cast<size_t>(axes.mu_count) * axes.d_count)
    throw std::invalid_argument("film_lut_error: the table's size is not mu_count x d_count");
  FineGrid g = make_fine(sp, c, axes, threads);
  return with_random(midpoint_error(table, g, c.space, false, threads),
                     random_error(table, sp, c, axes, random_points, seed, threads));
}

FilmThicknessChoice film_thickness_count(const FilmSpectrum& sp, const Colorimetry& c, FilmAxes axes, int threads,
                                         const FilmSearch& search) {
  if (search.max_d_count < 3) throw std::invalid_argument("film_thickness_count: max_d_count must be at least 3");
  axes.d_count = 3;
  validate(axes);
  check_lengths(sp, c);
  const double target = search.max_delta_e;
  FineGrid g = make_fine(sp, c, axes, threads);
  for (;;) {
    FilmThicknessChoice choice;
    choice.axes = g.axes;
    choice.table = table_from_fine(g);
    choice.error = midpoint_error(choice.table, g, c.space, search.exhaustive, threads);
    if (choice.error.worst <= target)  // random points only once the midpoints pass: they need fresh Airy terms
      choice.error = with_random(choice.error,
                                 random_error(choice.table, sp, c, g.axes, search.random_points, search.seed, threads));
    choice.met = choice.error.worst <= target;
    if (choice.met) return choice;
    // The error at a point is about the sum of the two axes' own linear errors, so refine the axis whose own
    // error is larger. Grid rows stay grid rows at every finer d_count: an angle-only error over the target is
    // final unless the angle axis may grow.
    const bool may_grow_angle = 2 * g.axes.mu_count - 1 <= search.max_mu_count;
    const bool angle_over = choice.error.angle_only > target;
    if (may_grow_angle && (angle_over || choice.error.angle_only > choice.error.thickness_only)) {
      refine_angle(g, sp, c, threads);
    } else {
      if (angle_over || 2 * g.axes.d_count - 1 > search.max_d_count) return choice;
      refine_thickness(g, c, threads);
    }
  }
}

}  // namespace nk
