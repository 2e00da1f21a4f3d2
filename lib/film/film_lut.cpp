#include "film_lut.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <utility>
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
// factor: the loop the film search spends its time in (vectorised: raw restrict pointers). Built for AVX2 and
// the baseline, as lut.cpp's kernel; without FMA no multiply-add is contracted, so both give the same bits.
__attribute__((target_clones("avx2", "default"))) void reflectances(const double* const* v, const double* __restrict er,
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
__attribute__((target_clones("avx2", "default"))) void step_phase(double* __restrict er, double* __restrict ei,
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

// The thickness step of a fill's rows, and the thickness of its row k: what fill_grid steps and anchors on.
double fill_step(const FilmAxes& f, const Fill& w) {
  return (f.d_max_nm - f.d_min_nm) / (f.d_count - 1) * static_cast<double>(w.row_stride);
}
double fill_d(const FilmAxes& f, const Fill& w, size_t k) {
  return film_axis_d(f, static_cast<int>(w.row_first + k * w.row_stride));
}

// rows[J][I] = the exact integral at (film_axis_mu(f, I), film_axis_d(f, J)) for fill `w`'s rows in column I.
void fill_column(std::vector<Row>& rows, const Terms& t, const Colorimetry& c, const FilmAxes& f, const Fill& w,
                 size_t I) {
  ColumnArrays a(t);
  phase_factor(t, fill_step(f, w), a.step_re.data(), a.step_im.data());
  Vec3 rgb[kRowGroup];
  for (size_t k0 = 0; k0 < w.row_count; k0 += kRowGroup) {  // a group never straddles a block: kRowGroup | kBlock
    const size_t group = std::min(kRowGroup, w.row_count - k0);
    for (size_t b = 0; b < group; ++b) {
      const size_t k = k0 + b;
      if (k % kBlock == 0)
        phase_factor(t, fill_d(f, w, k), a.e_re.data(), a.e_im.data());
      else
        step_phase(a);
      reflectances(a, b);
    }
    rgb_of(a, group, c, rgb);
    for (size_t b = 0; b < group; ++b) rows[w.row_first + (k0 + b) * w.row_stride][I] = rgb[b];
  }
}

// The columns of `w`, one per work item.
void fill_grid(std::vector<Row>& rows, const std::vector<Terms>& columns, const Colorimetry& c, const FilmAxes& f,
               const Fill& w, int threads) {
  parallel_for(w.col_count, threads, [&](size_t item) {
    const size_t I = w.col_first + item * w.col_stride;
    fill_column(rows, columns[I], c, f, w, I);
  });
}

// ---- The float estimate of the check points ---------------------------------------------------------------------
// Three quarters of a search's final fine grid are only checked against the table, never tabulated. Their values
// are estimated first in float arithmetic (8 lanes, the same stepping as the exact fill), with a bound on the
// estimate's error; the check then computes exactly (fill_grid's bits) only the points whose ΔE00 the bound
// cannot keep clear of the running worst (midpoint_error).

constexpr double kUnit = 0x1p-24;  // float's unit roundoff

// The error of r̃ = (ã + b̃ ẽ)/(1 + c̃ ẽ) in float against the double r = (a + b e)/(1 + c e), e the exact fill's
// double phase factor (|e| ≤ 1) rounded to float: inputs relative u each, then ~4 roundings in the sums and
// products of N and D, so |Ñ − N| ≤ δN = 8u(|a| + |b|) and |D̃ − D| ≤ δD = 8u(1 + |c|) (a factor ~1.5 to spare).
// To first order, with |N| ≤ |a| + |b| = n and R ≤ n²/|D|², |R̃ − R| ≤ 2 n δN/|D|² + 2 n² δD/|D|³, and
// 1/|D| ≤ (1/|D|² + 1)/2: |R̃ − R| ≤ inv (P + Q (inv + 1)), inv = 1/|D̃|², P = 2 n δN, Q = n² δD. The first-order
// terms are exact to 1e-4 of themselves while |D̃| > 0.01 (δD < 1e-6); below it the bound is infinite (kTinyDen).
// Then 8u R̃ for |N|², |D|², the product and the polarisations' mean. Per column: P and Q of each polarisation.
constexpr float kTinyDen = 1e4f;  // the largest inv trusted (|D̃| ≥ 0.01)

// Eight floats, one AVX2 register (GCC's vector extension: the baseline clone splits it in two SSE halves).
typedef float F8 __attribute__((vector_size(32), aligned(4)));  // in std::vector: no over-alignment
constexpr size_t kLanes = 8;

// A column's float inputs in blocks of 8 wavelengths (the last padded with a zero amplitude and weight, whose
// R̃ and bound are 0): per block the 12 terms, the 4 bound factors P, Q, and the 3 weights.
struct ColumnFloats {
  enum { kPs = ColumnArrays::kCount, kQs, kPp, kQp, kWx, kWy, kWz, kFields };
  std::vector<F8> in;  // block b, field f at in[b * kFields + f]
  std::vector<F8> e_re, e_im;
  size_t blocks;
  ColumnFloats(const Terms& t, const ColumnArrays& a, const Colorimetry& c)
      : blocks((t.size() + kLanes - 1) / kLanes) {
    in.assign(blocks * kFields, F8{});
    e_re.assign(blocks, F8{}), e_im.assign(blocks, F8{});
    const std::vector<double>* w[3] = {&c.weights.x, &c.weights.y, &c.weights.z};
    for (size_t l = 0; l < t.size(); ++l) {
      F8* b = &in[l / kLanes * kFields];
      const size_t j = l % kLanes;
      for (int f = 0; f < ColumnArrays::kCount; ++f) b[f][j] = static_cast<float>(a.v[f][l]);
      const std::complex<double> abc[2][3] = {{t[l].r01s, t[l].r12s, t[l].r0112s}, {t[l].r01p, t[l].r12p, t[l].r0112p}};
      for (int pol = 0; pol < 2; ++pol) {
        const double na = std::abs(abc[pol][0]), nb = std::abs(abc[pol][1]), nc = std::abs(abc[pol][2]);
        const double nsum = na + nb, dn = 8 * kUnit * nsum, dd = 8 * kUnit * (1 + nc);
        b[kPs + 2 * pol][j] = static_cast<float>(2 * nsum * dn), b[kQs + 2 * pol][j] = static_cast<float>(nsum * nsum * dd);
      }
      for (int ch = 0; ch < 3; ++ch) b[kWx + ch][j] = static_cast<float>((*w[ch])[l]);
    }
  }
  void set_phase(const ColumnArrays& a) {
    for (size_t l = 0; l < a.e_re.size(); ++l)
      e_re[l / kLanes][l % kLanes] = static_cast<float>(a.e_re[l]), e_im[l / kLanes][l % kLanes] = static_cast<float>(a.e_im[l]);
  }
};

// |N|², |D|² of the Airy form in float, as airy_r2 forms them.
inline void airy_parts_f(F8 ar, F8 ai, F8 br, F8 bi, F8 cr, F8 ci, F8 er, F8 ei, F8& nn, F8& dd) {
  const F8 num_re = ar + br * er - bi * ei, num_im = ai + br * ei + bi * er;
  const F8 den_re = 1 + cr * er - ci * ei, den_im = cr * ei + ci * er;
  nn = num_re * num_re + num_im * num_im, dd = den_re * den_re + den_im * den_im;
}

// X̃ = Σ R̃ w_x (and Y, Z) and the same sums of the bounds κ (above), 8 wavelengths a step in 8 float partial
// sums each, added in double: out[0..2] the XYZ, out[3..5] their bounds (infinite past kTinyDen).
__attribute__((target_clones("avx2", "default"))) void xyz_f(const F8* __restrict in, const F8* __restrict er,
                                                             const F8* __restrict ei, size_t blocks, double* out) {
  using C = ColumnFloats;
  const F8 u8 = F8{} + static_cast<float>(8 * kUnit), half = F8{} + 0.5f, one = F8{} + 1.0f;
  F8 x{}, y{}, z{}, bx{}, by{}, bz{}, worst{};
  for (size_t b = 0; b < blocks; ++b) {
    const F8* v = in + b * C::kFields;
    F8 ns, ds, np, dp;
    airy_parts_f(v[0], v[1], v[2], v[3], v[4], v[5], er[b], ei[b], ns, ds);
    airy_parts_f(v[6], v[7], v[8], v[9], v[10], v[11], er[b], ei[b], np, dp);
    const F8 is = one / ds, ip = one / dp;
    const F8 r = half * (ns * is + np * ip);
    const F8 k = half * (is * (v[C::kPs] + v[C::kQs] * (is + one)) + ip * (v[C::kPp] + v[C::kQp] * (ip + one))) + u8 * r;
    x += r * v[C::kWx], y += r * v[C::kWy], z += r * v[C::kWz];
    bx += k * v[C::kWx], by += k * v[C::kWy], bz += k * v[C::kWz];
    worst = worst > is ? worst : is;
    worst = worst > ip ? worst : ip;
  }
  double s[6] = {};
  float largest = 0;
  for (size_t j = 0; j < kLanes; ++j) {
    s[0] += x[j], s[1] += y[j], s[2] += z[j], s[3] += bx[j], s[4] += by[j], s[5] += bz[j];
    largest = std::max(largest, worst[j]);
  }
  for (int i = 0; i < 6; ++i) out[i] = s[i];
  if (!(largest <= kTinyDen))
    for (int i = 3; i < 6; ++i) out[i] = std::numeric_limits<double>::infinity();
}

Mat3 abs_of(const Mat3& m) {
  Mat3 a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = std::abs(m[i][j]);
  return a;
}

// The exact fill's anchors (its double phase factor at a block's first row) that estimate_column computed, per
// (fill, block), so that making an estimate exact costs no exp or sincos.
using Anchors = std::vector<std::pair<uint32_t, std::vector<double>>>;  // key fill << 16 | block; re then im
uint32_t anchor_key(size_t fill, size_t block) { return static_cast<uint32_t>(fill << 16 | block); }

// Estimates (float) of fill `w`'s rows in column I, with the phase factor of the exact fill (its anchors every
// kBlock rows, its double steps) rounded to float; and per row the bound on the estimate's XYZ error as LabOf
// converts it (rgb_to_xyz · xyz_to_rgb · XYZ, exact but for ~1e-16): Σ w κ (the Airy sums, ×1.1 for the
// first-order terms and the float sums of the bounds) plus the float colour sums' rounding (products and weights
// rounded, ≤ 60 additions per lane: ≤ 70 u of X̃, all terms positive), through |rgb_to_xyz · xyz_to_rgb|.
void estimate_column(std::vector<Row>& rows, std::vector<Vec3>& bounds, Anchors* anchors, size_t fill_id,
                     const Terms& t, const Colorimetry& c, const FilmAxes& f, const Fill& w, size_t I) {
  ColumnArrays a(t);
  ColumnFloats fl(t, a, c);
  const Mat3 through = abs_of(mul(rgb_to_xyz(c.space), c.xyz_to_rgb));
  phase_factor(t, fill_step(f, w), a.step_re.data(), a.step_im.data());
  bounds.resize(w.row_count);
  for (size_t k = 0; k < w.row_count; ++k) {
    if (k % kBlock == 0) {
      phase_factor(t, fill_d(f, w, k), a.e_re.data(), a.e_im.data());
      if (anchors) {
        std::vector<double> e(a.e_re);
        e.insert(e.end(), a.e_im.begin(), a.e_im.end());
        anchors->emplace_back(anchor_key(fill_id, k / kBlock), std::move(e));
      }
    } else {
      step_phase(a);
    }
    fl.set_phase(a);
    double out[6];
    xyz_f(fl.in.data(), fl.e_re.data(), fl.e_im.data(), fl.blocks, out);
    const size_t J = w.row_first + k * w.row_stride;
    rows[J][I] = mul(c.xyz_to_rgb, Vec3{out[0], out[1], out[2]});
    Vec3 e;
    for (int ch = 0; ch < 3; ++ch) e[ch] = 1.1 * out[3 + ch] + 70 * kUnit * std::abs(out[ch]) + 1e-15;
    bounds[k] = mul(through, e);
    for (double& x : bounds[k]) x = std::isfinite(x) ? x * (1 + 1e-9) : std::numeric_limits<double>::infinity();
  }
}

// Where interpolation errors peak: the table's grid with every cell halved in both directions. Its even rows
// and columns are the table's own nodes (film_axis_* gives them the same doubles), the rest are midpoints.
FilmAxes fine_axes(const FilmAxes& a) {
  FilmAxes f = a;
  f.mu_count = 2 * a.mu_count - 1;
  f.d_count = 2 * a.d_count - 1;
  return f;
}

// CIELAB of RGB values in one space: delta_e_rgb's conversion, with its matrix and white found once; and, for an
// estimate whose XYZ (m · rgb) is within `bound` of the exact value's, a bound on the distance between the two
// CIELAB values: f(t) = cbrt(t) (or its linear foot, slope 24389/3132) changes by at most δ max f' on
// [t − δ, t + δ], max f' = f'(max(t − δ, 216/24389)); L = 116 f_y − 16, a = 500 (f_x − f_y), b = 200 (f_y − f_z).
struct LabOf {
  Mat3 m;
  Vec3 white;
  explicit LabOf(const ColorSpace& space) : m(rgb_to_xyz(space)), white(xyz_from_chromaticity(space.white)) {}
  Lab operator()(const Vec3& rgb) const { return xyz_to_lab(mul(m, rgb), white); }
  double bound(const Vec3& rgb, const Vec3& xyz_bound) const {
    const Vec3 xyz = mul(m, rgb);
    double df[3];
    for (int ch = 0; ch < 3; ++ch) {
      const double delta = xyz_bound[ch] / white[ch], lo = std::max(xyz[ch] / white[ch] - delta, 216.0 / 24389);
      df[ch] = delta / (3 * std::cbrt(lo) * std::cbrt(lo));
    }
    const double dl = 116 * df[1], da = 500 * (df[0] + df[1]), db = 200 * (df[1] + df[2]);
    const double e = std::sqrt(dl * dl + da * da + db * db);
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  }
};

// How far ΔE00 may move when one of its colours moves by `eps` in CIELAB: away from the two places where
// CIEDE2000 is not continuous (hue differences across 180°, where the mean hue jumps, and hues of near-neutral
// colours, which the smallest error turns), its gradient is that of a weighted distance in (ΔL', ΔC', ΔH')
// (weights ≤ 1, the R_T term ≤ √2, a' = (1 + G) a ≤ 1.5 a) plus its weights' own slopes times ΔE00: at most ~3 (1 +
// ΔE00); `FilmLut.DeltaE00MovesWithinItsMargin` measures 1.3 (1 + ΔE00). The margin allows 5 (1 + ΔE00) and 0.02.
double delta_e_margin(double de, double eps) { return 0.02 + 5 * (1 + de) * eps; }

// Whether a pair is near CIEDE2000's discontinuities (above): hues (a' = (1 + G) a, b) more than 150° apart, or a
// chroma C' within 30 eps of neutral. Such a pair's estimate is not trusted at all.
bool near_discontinuity(const Lab& p, const Lab& q, double eps) {
  const double cm = (std::hypot(p.a, p.b) + std::hypot(q.a, q.b)) / 2;
  const double cm7 = std::pow(cm, 7), g = 0.5 * (1 - std::sqrt(cm7 / (cm7 + std::pow(25.0, 7))));
  const double a1 = (1 + g) * p.a, a2 = (1 + g) * q.a;
  const double c1 = std::hypot(a1, p.b), c2 = std::hypot(a2, q.b);
  if (c1 < 30 * eps + 1e-9 || c2 < 30 * eps + 1e-9) return true;
  return a1 * a2 + p.b * q.b < -0.866 * c1 * c2;  // cos 150°
}

// A fine point's value: exact (fill_grid's bits) or a float estimate, and which fill made it, so that an estimate
// can be replaced by the exact value that fill would have computed (its anchor row and steps).
struct FillRecord {
  FilmAxes f;
  Fill w;
};
struct Point {
  Lab lab = kNoLabValue();  // of the value, once some check has needed it
  double eps = 0;           // the estimate's CIELAB bound (LabOf::bound, from xyz_bound); 0 for an exact value
  Vec3 xyz_bound{0, 0, 0};  // the estimate's XYZ bound (estimate_column)
  uint16_t fill = 0;        // index into FineGrid::fills
  uint16_t k = 0;           // row k of that fill
  bool exact = true;
  static Lab kNoLabValue() { return {std::numeric_limits<double>::quiet_NaN(), 0, 0}; }
};
using PointRow = std::vector<Point>;

// Exact values on the fine grid of a table's axes (estimates at points only ever checked), with the Airy terms of
// every fine column, and per point its CIELAB once some check has needed it (the values stay as the grid refines;
// the table moves).
struct FineGrid {
  FilmAxes axes;               // the table's
  std::vector<Terms> columns;  // per fine column
  std::vector<Row> rows;       // per fine row, one value per fine column
  std::vector<PointRow> points;
  std::vector<FillRecord> fills;
  bool estimates = true;         // FilmSearch::estimates
  std::vector<Anchors> anchors;  // per fine column: estimate_column's
  long estimated = 0, made_exact = 0;
};

// Fills `w` of fine axes f: exactly, except the columns that are only checked (odd: between table columns) while
// estimates are on and the column's bound is finite.
void fill(FineGrid& g, const Colorimetry& c, const FilmAxes& f, const Fill& w, int threads) {
  if (g.fills.size() >= std::numeric_limits<uint16_t>::max() || w.row_count > std::numeric_limits<uint16_t>::max())
    throw std::logic_error("film search: too many fills or rows for a point's record");
  const uint16_t id = static_cast<uint16_t>(g.fills.size());
  g.fills.push_back({f, w});
  std::vector<long> estimated(w.col_count, 0);
  parallel_for(w.col_count, threads, [&](size_t item) {
    const size_t I = w.col_first + item * w.col_stride;
    const bool estimate = g.estimates && I % 2 == 1;
    std::vector<Vec3> bounds(w.row_count, Vec3{0, 0, 0});
    if (estimate)
      estimate_column(g.rows, bounds, &g.anchors[I], id, g.columns[I], c, f, w, I);
    else
      fill_column(g.rows, g.columns[I], c, f, w, I);
    for (size_t k = 0; k < w.row_count; ++k) {
      Point& p = g.points[w.row_first + k * w.row_stride][I];
      p = Point{};
      p.fill = id, p.k = static_cast<uint16_t>(k), p.exact = !estimate, p.xyz_bound = bounds[k];
    }
    if (estimate) estimated[item] = static_cast<long>(w.row_count);
  });
  for (long e : estimated) g.estimated += e;
}

// The exact values (fill_grid's, bit for bit) of column I's rows `js`, all estimates: per fill and block of the
// fill that estimated them, its anchor's exact phase factor, then its steps up to the last row wanted.
void make_exact(FineGrid& g, const Colorimetry& c, size_t I, std::vector<size_t> js) {
  const Terms& t = g.columns[I];
  std::sort(js.begin(), js.end(), [&](size_t x, size_t y) {
    const Point &p = g.points[x][I], &q = g.points[y][I];
    return p.fill != q.fill ? p.fill < q.fill : p.k < q.k;
  });
  ColumnArrays a(t);
  int step_of = -1;  // the fill whose step a.step_* holds
  for (size_t n = 0; n < js.size();) {
    const Point& first = g.points[js[n]][I];
    const FillRecord& r = g.fills[first.fill];
    if (step_of != first.fill) phase_factor(t, fill_step(r.f, r.w), a.step_re.data(), a.step_im.data());
    step_of = first.fill;
    const size_t anchor = first.k / kBlock * kBlock;
    const uint32_t key = anchor_key(first.fill, first.k / kBlock);
    const Anchors& saved = g.anchors[I];
    const auto found = std::find_if(saved.begin(), saved.end(), [&](const auto& x) { return x.first == key; });
    if (found != saved.end()) {
      const size_t m = t.size();
      std::copy(found->second.begin(), found->second.begin() + m, a.e_re.begin());
      std::copy(found->second.begin() + m, found->second.end(), a.e_im.begin());
    } else {
      phase_factor(t, fill_d(r.f, r.w, anchor), a.e_re.data(), a.e_im.data());
    }
    for (size_t k = anchor; n < js.size() && g.points[js[n]][I].fill == first.fill &&
                            g.points[js[n]][I].k < anchor + kBlock;
         ++k) {
      if (k > anchor) step_phase(a);
      if (g.points[js[n]][I].k != k) continue;
      reflectances(a, 0);
      Vec3 rgb;
      rgb_of(a, 1, c, &rgb);
      g.rows[js[n]][I] = rgb;
      Point& p = g.points[js[n]][I];
      p.exact = true, p.eps = 0, p.lab = Point::kNoLabValue();
      ++n;
    }
  }
}

// make_exact for every (row, column) of `wanted`, one column per work item.
void make_exact(FineGrid& g, const Colorimetry& c, const std::vector<std::pair<size_t, size_t>>& wanted, int threads) {
  std::vector<std::vector<size_t>> by_column(g.columns.size());
  for (const auto& [J, I] : wanted) by_column[I].push_back(J);
  std::vector<size_t> cols;
  for (size_t I = 0; I < by_column.size(); ++I)
    if (!by_column[I].empty()) cols.push_back(I);
  parallel_for(cols.size(), threads, [&](size_t k) { make_exact(g, c, cols[k], by_column[cols[k]]); });
  g.made_exact += static_cast<long>(wanted.size());
}

FineGrid make_fine(const FilmSpectrum& sp, const Colorimetry& c, const FilmAxes& axes, bool estimates, int threads) {
  const FilmAxes f = fine_axes(axes);
  const size_t rows = static_cast<size_t>(f.d_count), cols = static_cast<size_t>(f.mu_count);
  FineGrid g{axes, column_terms(sp, f, threads), std::vector<Row>(rows, Row(cols)),
             std::vector<PointRow>(rows, PointRow(cols)), {}, estimates, std::vector<Anchors>(cols)};
  fill(g, c, f, Fill{0, 1, rows, 0, 1, cols}, threads);
  return g;
}

// d_count n → 2n − 1: every old fine row is a new even one (same d); only the new odd rows are computed. The old
// odd rows' estimates, at even columns, are none (only odd columns are estimated), so the new table rows are exact.
void refine_thickness(FineGrid& g, const Colorimetry& c, int threads) {
  g.axes.d_count = 2 * g.axes.d_count - 1;
  const FilmAxes f = fine_axes(g.axes);
  const size_t old_rows = g.rows.size(), cols = g.columns.size();
  std::vector<Row> rows(static_cast<size_t>(f.d_count));
  std::vector<PointRow> points(rows.size());
  for (size_t J = 0; J < old_rows; ++J) rows[2 * J] = std::move(g.rows[J]), points[2 * J] = std::move(g.points[J]);
  for (size_t J = 1; J < rows.size(); J += 2) rows[J].resize(cols), points[J].resize(cols);
  g.rows = std::move(rows);
  g.points = std::move(points);
  fill(g, c, f, Fill{1, 2, old_rows - 1, 0, 1, cols}, threads);
}

// mu_count n → 2n − 1, the same way along the other axis: only the new odd columns are computed. The old odd
// columns become table columns (2I, I odd), so their estimates are made exact first.
void refine_angle(FineGrid& g, const FilmSpectrum& sp, const Colorimetry& c, int threads) {
  std::vector<std::pair<size_t, size_t>> wanted;
  for (size_t J = 0; J < g.rows.size(); ++J)
    for (size_t I = 1; I < g.columns.size(); I += 2)
      if (!g.points[J][I].exact) wanted.emplace_back(J, I);
  make_exact(g, c, wanted, threads);
  g.axes.mu_count = 2 * g.axes.mu_count - 1;
  const FilmAxes f = fine_axes(g.axes);
  const size_t old_cols = g.columns.size();
  std::vector<Terms> columns(static_cast<size_t>(f.mu_count));
  std::vector<Anchors> anchors(columns.size());
  for (size_t I = 0; I < old_cols; ++I) columns[2 * I] = std::move(g.columns[I]), anchors[2 * I] = std::move(g.anchors[I]);
  g.anchors = std::move(anchors);
  parallel_for(old_cols - 1, threads, [&](size_t k) {
    columns[2 * k + 1] = film_angle_terms(sp, film_axis_mu(f, static_cast<int>(2 * k + 1)));
  });
  g.columns = std::move(columns);
  for (Row& old : g.rows) {
    Row row(g.columns.size());
    for (size_t I = 0; I < old.size(); ++I) row[2 * I] = old[I];
    old = std::move(row);
  }
  for (PointRow& old : g.points) {
    PointRow row(g.columns.size());
    for (size_t I = 0; I < old.size(); ++I) row[2 * I] = old[I];
    old = std::move(row);
  }
  fill(g, c, f, Fill{0, 1, g.rows.size(), 1, 2, old_cols - 1}, threads);
}

std::vector<Vec3> table_from_fine(const FineGrid& g) {
  const FilmAxes& a = g.axes;
  std::vector<Vec3> table(static_cast<size_t>(a.mu_count) * a.d_count);
  for (int j = 0; j < a.d_count; ++j)
    for (int i = 0; i < a.mu_count; ++i) {
      if (!g.points[2 * j][2 * i].exact) throw std::logic_error("film search: a table node is an estimate");
      table[static_cast<size_t>(j) * a.mu_count + i] = g.rows[2 * j][2 * i];
    }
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
// (thickness_only), cell centres.
enum Kind { kAngle, kThickness, kCentre, kKinds };
Kind kind_of(size_t J, size_t I) { return J % 2 == 0 ? kAngle : I % 2 == 0 ? kThickness : kCentre; }

// ΔE00 at every fine point that is not a table node: delta_e_rgb(interpolated, exact), the exact value's Lab kept
// in the grid for the next checks. The worst of each kind, and where it is first, are the exact values' whatever
// the estimates: an estimated point is computed exactly unless its estimate's ΔE00 plus margin (delta_e_margin;
// none near the discontinuities) stays below an exact ΔE00 of its kind already found (the exact value at the
// kind's largest estimate, or at an exact point), so every point skipped is provably below its kind's worst.
FilmLutError midpoint_error(const std::vector<Vec3>& table, FineGrid& g, const Colorimetry& c, int threads) {
  const FilmAxes f = fine_axes(g.axes);
  const LabOf lab(c.space);
  const size_t rows = g.rows.size(), cols = g.columns.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> de(rows, std::vector<double>(cols, -1)), upper = de;
  std::vector<std::vector<Lab>> interp(rows, std::vector<Lab>(cols));
  // 1. Every point's ΔE00: exact, or estimated with its upper bound; per row and kind, the largest exact ΔE00
  // and the first largest estimate.
  struct RowBest {
    double exact[kKinds] = {-1, -1, -1}, estimate[kKinds] = {-1, -1, -1};
    size_t at[kKinds] = {0, 0, 0};
  };
  std::vector<RowBest> best(rows);
  auto exact_de = [&](size_t J, size_t I) {
    Point& p = g.points[J][I];
    if (std::isnan(p.lab.l)) p.lab = lab(g.rows[J][I]);
    return ciede2000(interp[J][I], p.lab);
  };
  parallel_for(rows, threads, [&](size_t J) {
    const double d = film_axis_d(f, static_cast<int>(J));
    const bool grid_row = J % 2 == 0;
    for (size_t I = grid_row ? 1 : 0; I < cols; I += grid_row ? 2 : 1) {
      const double mu = film_axis_mu(f, static_cast<int>(I));
      interp[J][I] = lab(film_lookup_bilinear(table, g.axes, mu, d));
      Point& p = g.points[J][I];
      const Kind k = kind_of(J, I);
      if (p.exact) {
        de[J][I] = upper[J][I] = exact_de(J, I);
        best[J].exact[k] = std::max(best[J].exact[k], de[J][I]);
        continue;
      }
      if (std::isnan(p.lab.l)) p.lab = lab(g.rows[J][I]), p.eps = lab.bound(g.rows[J][I], p.xyz_bound);
      const double e = ciede2000(interp[J][I], p.lab);
      upper[J][I] = near_discontinuity(interp[J][I], p.lab, p.eps) ? inf : e + delta_e_margin(e, p.eps);
      if (e > best[J].estimate[k]) best[J].estimate[k] = e, best[J].at[k] = I;
    }
  });
  // 2. A floor per kind: its largest exact ΔE00, and the exact value at its first largest estimate.
  double floor[kKinds] = {-1, -1, -1};
  std::vector<std::pair<size_t, size_t>> tops;
  for (int k = 0; k < kKinds; ++k) {
    double top = -1;
    size_t tj = 0;
    for (size_t J = 0; J < rows; ++J) {
      floor[k] = std::max(floor[k], best[J].exact[k]);
      if (best[J].estimate[k] > top) top = best[J].estimate[k], tj = J;
    }
    if (top >= 0) tops.emplace_back(tj, best[tj].at[k]);
  }
  make_exact(g, c, tops, threads);
  for (const auto& [J, I] : tops) {
    de[J][I] = exact_de(J, I);
    floor[kind_of(J, I)] = std::max(floor[kind_of(J, I)], de[J][I]);
  }
  // 3. Exact values wherever the bound does not clear the floor: of the point's own kind, and for a centre (which
  // counts only towards the worst of all) of every kind.
  const double floor_all = std::max({floor[kAngle], floor[kThickness], floor[kCentre]});
  std::vector<std::pair<size_t, size_t>> wanted;
  for (size_t J = 0; J < rows; ++J)
    for (size_t I = J % 2 == 0 ? 1 : 0; I < cols; I += J % 2 == 0 ? 2 : 1) {
      const Kind k = kind_of(J, I);
      if (!g.points[J][I].exact && upper[J][I] >= (k == kCentre ? floor_all : floor[k])) wanted.emplace_back(J, I);
    }
  make_exact(g, c, wanted, threads);
  parallel_for(wanted.size(), threads, [&](size_t n) {
    const auto [J, I] = wanted[n];
    de[J][I] = exact_de(J, I);
  });
  // 4. The worst of each kind in index order, as if every point were exact: the skipped ones (still estimates)
  // count as points, below every exact value.
  std::vector<Worst> all(rows), angle(rows), thickness(rows);
  for (size_t J = 0; J < rows; ++J) {
    const double d = film_axis_d(f, static_cast<int>(J));
    for (size_t I = J % 2 == 0 ? 1 : 0; I < cols; I += J % 2 == 0 ? 2 : 1) {
      const double mu = film_axis_mu(f, static_cast<int>(I));
      const double e = g.points[J][I].exact ? de[J][I] : -1;
      all[J].take(e, mu, d);
      if (kind_of(J, I) == kAngle)
        angle[J].take(e, mu, d);
      else if (kind_of(J, I) == kThickness)
        thickness[J].take(e, mu, d);
    }
  }
  Worst w, a, t;
  for (size_t J = 0; J < rows; ++J) w.merge(all[J]), a.merge(angle[J]), t.merge(thickness[J]);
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
    for (int k = 0; k < count; ++k) {
      const double d = axes.d_min_nm + (axes.d_max_nm - axes.d_min_nm) * rng.next();
      const Vec3 exact = mul(c.xyz_to_rgb, xyz_sum(terms, c, d));
      worst[a].take(ciede2000(lab(film_lookup_bilinear(table, axes, mu, d)), lab(exact)), mu, d);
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
  FineGrid g = make_fine(sp, c, axes, true, threads);
  return with_random(midpoint_error(table, g, c, threads),
                     random_error(table, sp, c, axes, random_points, seed, threads));
}

FilmThicknessChoice film_thickness_count(const FilmSpectrum& sp, const Colorimetry& c, FilmAxes axes, int threads,
                                         const FilmSearch& search) {
  if (search.max_d_count < 3) throw std::invalid_argument("film_thickness_count: max_d_count must be at least 3");
  axes.d_count = 3;
  validate(axes);
  check_lengths(sp, c);
  const double target = search.max_delta_e;
  FineGrid g = make_fine(sp, c, axes, search.estimates, threads);
  for (;;) {
    FilmThicknessChoice choice;
    choice.axes = g.axes;
    choice.table = table_from_fine(g);
    choice.error = midpoint_error(choice.table, g, c, threads);
    choice.estimated = g.estimated, choice.made_exact = g.made_exact;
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

FilmEstimateCheck film_estimate_check(const FilmSpectrum& sp, const Colorimetry& c, const FilmAxes& axes) {
  validate(axes);
  check_lengths(sp, c);
  const FineGrid g = make_fine(sp, c, axes, false, 0);
  const FilmAxes f = fine_axes(axes);
  const LabOf lab(c.space);
  std::vector<Row> estimates(g.rows.size(), Row(g.columns.size()));
  const Fill all{0, 1, g.rows.size(), 0, 1, g.columns.size()};
  FilmEstimateCheck r;
  for (size_t I = 1; I < g.columns.size(); I += 2) {
    std::vector<Vec3> bounds;
    estimate_column(estimates, bounds, nullptr, 0, g.columns[I], c, f, all, I);
    for (size_t J = 0; J < g.rows.size(); ++J) {
      const double eps = lab.bound(estimates[J][I], bounds[J]);
      if (!std::isfinite(eps)) {
        ++r.unbounded;
        continue;
      }
      const Lab x = lab(g.rows[J][I]), y = lab(estimates[J][I]);
      const double err = std::sqrt((x.l - y.l) * (x.l - y.l) + (x.a - y.a) * (x.a - y.a) + (x.b - y.b) * (x.b - y.b));
      r.worst_ratio = std::max(r.worst_ratio, err / eps);
      r.largest_bound = std::max(r.largest_bound, eps);
      r.largest_error = std::max(r.largest_error, err);
      ++r.points;
    }
  }
  return r;
}

double film_delta_e_margin(double delta_e, double eps) { return delta_e_margin(delta_e, eps); }
bool film_near_discontinuity(const Lab& a, const Lab& b, double eps) { return near_discontinuity(a, b, eps); }

}  // namespace nk
