#include "ggx_albedo.h"
#include "ggx.h"
#include "numbers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "parallel.h"

namespace nk {
namespace {

constexpr int kRays = 32;    // rays over the half disk p1 ≥ 0; the mirror half is the same by symmetry
constexpr int kRadial = 32;  // Gauss-Legendre points on each ray
// ρ_cut to 6e-8. A misplaced cutoff costs at most the weight of the sliver it adds or drops (< 1.2e-7 of the
// disk), and far less where the weight, which vanishes at ρ_cut, rises gently.
constexpr int kBisections = 24;
static_assert(kAlbedoNodes == kRays * kRadial, "node count");

using V3 = ggx::Vec3<double>;

// Gauss-Legendre nodes and weights on [0, 1], by Newton on the three-term recurrence (Numerical Recipes §4.6).
GaussLegendre make_gauss_legendre(int n) {
  GaussLegendre g{std::vector<double>(n), std::vector<double>(n)};
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p = 1, p_prev = 0;
      for (int j = 0; j < n; ++j) {
        const double p_next = ((2 * j + 1) * z * p - j * p_prev) / (j + 1);
        p_prev = p, p = p_next;
      }
      dp = n * (z * p - p_prev) / (z * z - 1);
      const double step = p / dp;
      z -= step;
      if (std::abs(step) < 1e-15) break;  // a few ulps of z: Newton is then converged
    }
    g.x[i] = 0.5 * (1 - z);
    g.w[i] = 1 / ((1 - z * z) * dp * dp);  // 2 / ((1 − z²) P'²) on [−1, 1], halved for [0, 1]
  }
  return g;
}

}  // namespace

// Built once per order (each costs order² Newton steps of an order-long recurrence) and kept for the process.
const GaussLegendre& gauss_legendre(int n) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: order must be >= 1");
  static std::mutex m;
  static std::map<int, std::unique_ptr<const GaussLegendre>> rules;
  const std::lock_guard<std::mutex> lock(m);
  auto& r = rules[n];
  if (!r) r = std::make_unique<const GaussLegendre>(make_gauss_legendre(n));
  return *r;
}

namespace {

// The radial rule on [0, 1] with ρ = 1 − (1 − t)³: it crowds the points towards ρ_cut, where at small μ
// the weight G2/G1 rises from 0 to ~1 in a layer of width ~μ/α.
struct RadialRule {
  std::vector<double> rho, w;
  RadialRule() {
    const GaussLegendre& g = gauss_legendre(kRadial);
    for (int j = 0; j < kRadial; ++j) {
      const double u = 1 - g.x[j];
      rho.push_back(1 - u * u * u);
      w.push_back(g.w[j] * 3 * u * u);
    }
  }
};
const RadialRule& radial_rule() {
  static const RadialRule rule;
  return rule;
}

// The visible normals of wo = (sinθo, 0, μ) in the xz plane (ggx.h): there the disk's frame is t1 = (0, 1, 0),
// t2 = v × t1, so that a disk point (p1, d2) and (−p1, d2) are mirror images in y.
struct VisibleNormals {
  double mu, sin_o, a;
  ggx::VisibleNormals<double> frame;
  VisibleNormals(double mu_, double a_)
      : mu(mu_), sin_o(std::sqrt(std::max(0.0, 1 - mu_ * mu_))), a(a_), frame(V3{sin_o, 0, mu_}, a_) {}
};

// The frame of VisibleNormals as plain numbers, for the batched evaluation below.
struct Frame {
  double mu, sin_o, a, s, t1x, t1y, t1z, t2x, t2y, t2z, vx, vy, vz;
  explicit Frame(const VisibleNormals& vn)
      : mu(vn.mu),
        sin_o(vn.sin_o),
        a(vn.a),
        s(vn.frame.s),
        t1x(vn.frame.t1.x),
        t1y(vn.frame.t1.y),
        t1z(vn.frame.t1.z),
        t2x(vn.frame.t2.x),
        t2y(vn.frame.t2.y),
        t2z(vn.frame.t2.z),
        vx(vn.frame.v.x),
        vy(vn.frame.v.y),
        vz(vn.frame.v.z) {}
};

// max(0, x) as a select: std::fmax's value for every x the quadrature meets (never NaN nor −0: 1 − y and
// sums with a positive term round to +0, not −0), and a select vectorises where fmax does not.
inline double pos(double x) { return 0.0 < x ? x : 0.0; }

// For the n disk points (rho[i] cp[i], rho[i] sp[i]): cos_h = wo·h and wi.z, with exactly the operations of
// VisibleNormals::h, cos_h and wi_z (ggx::VisibleNormals::normal, then normalize) in the same order, so the same
// bits; the points are independent, so the loop vectorises (built for AVX2 and the baseline, as lut.cpp's kernel:
// without FMA no multiply-add is contracted, so both builds give the same bits).
__attribute__((target_clones("avx2", "default"))) void eval_points(const Frame& f, const double* __restrict rho,
                                                                   const double* __restrict cp,
                                                                   const double* __restrict sp,
                                                                   double* __restrict cos_h, double* __restrict wi_z,
                                                                   int n) {
  const double s = f.s, mu = f.mu, sin_o = f.sin_o, a = f.a;
  for (int i = 0; i < n; ++i) {
    const double p1 = rho[i] * cp[i], d2 = rho[i] * sp[i];
    const double p2 = (1 - s) * std::sqrt(pos(1 - p1 * p1)) + s * d2;
    const double lift = std::sqrt(pos(1 - p1 * p1 - p2 * p2));
    const double nx = p1 * f.t1x + p2 * f.t2x + lift * f.vx, ny = p1 * f.t1y + p2 * f.t2y + lift * f.vy,
                 nz = p1 * f.t1z + p2 * f.t2z + lift * f.vz;
    const double ux = a * nx, uy = a * ny, uz = pos(nz);
    const double l = std::sqrt(ux * ux + uy * uy + uz * uz);
    const double hx = ux / l, hz = uz / l;
    const double c = sin_o * hx + mu * hz;
    cos_h[i] = c;
    wi_z[i] = 2 * c * hz - mu;  // wi = 2 (wo·h) h − wo
  }
}

// The nodes' weights radial ρ G2/G1(wo) from wi.z, and cos_h clamped to [0, 1]: the operations of
// ggx::lambda_cos (with pos for its fmax), in its order.
__attribute__((target_clones("avx2", "default"))) void node_weights(
    double a, double g1o, const double* __restrict radial, const double* __restrict rho, const double* __restrict wi_z,
    double* __restrict weight, double* __restrict cos_h, int n) {
  for (int i = 0; i < n; ++i) {
    const double wz = wi_z[i], a2s2 = a * a * pos((1 - wz) * (1 + wz));
    const double lambda = a2s2 / (2 * wz * (wz + std::sqrt(wz * wz + a2s2)));
    // G2/G1(wo) = (1 + Λo)/(1 + Λo + Λi) = 1/(1 + Λi G1(wo)): 1 at μ = 0, where Λo = ∞.
    const double g2_over_g1 = wz > 0 ? 1 / (1 + lambda * g1o) : 0;
    weight[i] = radial[i] * rho[i] * g2_over_g1;
    cos_h[i] = std::clamp(cos_h[i], 0.0, 1.0);
  }
}

// The ray cut-offs of every ray at once: on each ray the bisection's ρ_cut, the first zero of wi.z to 2^-24.
// wi.z > 0 at the centre (h lies between n and wo) and ≤ 0 on the rim (h ⊥ wo or h.z = 0 send wi below the
// horizon), crossing once in between, so 24 bisection steps end at lo = m 2^-24 with wi.z(lo) > 0 (or lo = 0)
// and wi.z(lo + 2^-24) ≤ 0 (or lo + 2^-24 = 1), and such an m is unique. It is found here with fewer evaluations
// and the same bits: kBracket bisection steps, then regula falsi (Illinois: halving the stale end's value, since
// plain regula falsi stalls against the rim's square root) from that bracket guesses the zero, and the two
// dyadic points around the guess are checked; a ray whose check fails (none on the shipped grids) goes on
// bisecting as before. Every step evaluates all rays together, so the evaluation vectorises.
constexpr int kBracket = 6, kSecant = 5;
void ray_cutoffs(const Frame& f, const double* cp, const double* sp, double* lo) {
  // At μ = 0, wi.z = 2 (wo·h) h.z > 0 for every visible normal: the whole disk, without rounding at its rim.
  if (f.mu == 0) {
    std::fill(lo, lo + kRays, 1.0);
    return;
  }
  double hi[kRays], x[kRays], cos_h[kRays], wz[kRays], f_lo[kRays], f_hi[kRays];
  const auto eval = [&](const double* rho) { eval_points(f, rho, cp, sp, cos_h, wz, kRays); };
  std::fill(lo, lo + kRays, 0.0), std::fill(hi, hi + kRays, 1.0);
  eval(lo), std::copy(wz, wz + kRays, f_lo);
  eval(hi), std::copy(wz, wz + kRays, f_hi);
  for (int i = 0; i < kBracket; ++i) {
    for (int k = 0; k < kRays; ++k) x[k] = 0.5 * (lo[k] + hi[k]);
    eval(x);
    for (int k = 0; k < kRays; ++k) {
      const bool above = wz[k] > 0;
      (above ? lo[k] : hi[k]) = x[k], (above ? f_lo[k] : f_hi[k]) = wz[k];
    }
  }
  // Illinois on copies of the bracket: the guess only, the bracket [lo, hi] stays the bisection's.
  double a[kRays], b[kRays], side[kRays];
  std::copy(lo, lo + kRays, a), std::copy(hi, hi + kRays, b), std::fill(side, side + kRays, 0.0);
  for (int i = 0; i < kSecant; ++i) {
    for (int k = 0; k < kRays; ++k) {
      const double t = f_lo[k] / (f_lo[k] - f_hi[k]);  // in [0, 1) while f_lo > 0 ≥ f_hi
      x[k] = std::clamp(a[k] + t * (b[k] - a[k]), a[k], b[k]);
    }
    eval(x);
    for (int k = 0; k < kRays; ++k) {
      const bool above = wz[k] > 0;
      if (above) {
        if (side[k] > 0) f_hi[k] *= 0.5;
        a[k] = x[k], f_lo[k] = wz[k], side[k] = 1;
      } else {
        if (side[k] < 0) f_lo[k] *= 0.5;
        b[k] = x[k], f_hi[k] = wz[k], side[k] = -1;
      }
    }
  }
  // The dyadic cell of the guess, inside the bracket, and its two ends checked as the bisection would see them.
  constexpr double kGrid = 0x1p24;
  double m_lo[kRays], m_hi[kRays], ok_lo[kRays];
  for (int k = 0; k < kRays; ++k) {
    const double m = std::clamp(std::floor(x[k] * kGrid), lo[k] * kGrid, hi[k] * kGrid - 1);
    m_lo[k] = m / kGrid, m_hi[k] = (m + 1) / kGrid;
  }
  eval(m_lo);
  for (int k = 0; k < kRays; ++k) ok_lo[k] = m_lo[k] == 0 || wz[k] > 0;
  eval(m_hi);
  for (int k = 0; k < kRays; ++k) {
    if (ok_lo[k] && (m_hi[k] == 1 || !(wz[k] > 0))) {
      lo[k] = m_lo[k];
      continue;
    }
    for (int i = kBracket; i < kBisections; ++i) {  // the rest of the bisection, on this ray alone
      const double mid = 0.5 * (lo[k] + hi[k]);
      double c, w;
      eval_points(f, &mid, cp + k, sp + k, &c, &w, 1);
      (w > 0 ? lo[k] : hi[k]) = mid;
    }
  }
}

// The rays' directions: midpoints of [−π/2, π/2], with their mirror images the periodic trapezoid rule on the
// circle.
struct Rays {
  double cp[kRays], sp[kRays];
  Rays() {
    for (int k = 0; k < kRays; ++k) {
      const double phi = -0.5 * kPi + kPi * (k + 0.5) / kRays;
      cp[k] = std::cos(phi), sp[k] = std::sin(phi);
    }
  }
};
const Rays& rays() {
  static const Rays r;
  return r;
}

AlbedoQuadrature mirror(double mu) { return {{1.0}, {mu}}; }

void check_grid(int mu_count, int r_count) {
  if (mu_count < 2 || r_count < 2)
    throw std::invalid_argument("albedo table needs at least 2 entries per axis, got " + std::to_string(mu_count) +
                                " x " + std::to_string(r_count));
}

// Calls visit(quadrature) for every cell, r-major: r_i = i / (r_count − 1), μ_j = j / (mu_count − 1).
template <class Visit>
void for_each_cell(int mu_count, int r_count, Visit visit) {
  for (int i = 0; i < r_count; ++i)
    for (int j = 0; j < mu_count; ++j)
      visit(ggx_albedo_quadrature(double(j) / (mu_count - 1), double(i) / (r_count - 1)));
}

// Σ_j weight[j] of the cell's quadrature, in node order: ggx_albedo's sum, bit for bit.
double weight_sum(const AlbedoQuadrature& q) {
  double sum = 0;
  for (double w : q.weight) sum += w;
  return sum;
}

// Appends one cell's E_F for three channels, from one F call per node.
void append_rgb(std::array<std::vector<double>, 3>& out, const AlbedoQuadrature& q,
                const std::function<std::array<double, 3>(double)>& F) {
  std::array<double, 3> sum{0, 0, 0};
  for (size_t n = 0; n < q.weight.size(); ++n) {
    const std::array<double, 3> f = F(q.cos_h[n]);
    for (int c = 0; c < 3; ++c) sum[c] += q.weight[n] * f[c];
  }
  for (int c = 0; c < 3; ++c) out[c].push_back(sum[c]);
}

}  // namespace

AlbedoQuadrature ggx_albedo_quadrature(double mu, double r) {
  mu = std::clamp(mu, 0.0, 1.0), r = std::clamp(r, 0.0, 1.0);
  const double a = r * r;
  if (a * a < std::numeric_limits<double>::min()) return mirror(mu);  // α² would underflow the Smith terms
  const Frame f{VisibleNormals(mu, a)};
  const double g1o = ggx::g1_cos(mu, a);
  const RadialRule& rule = radial_rule();
  const Rays& ray = rays();
  double rho_cut[kRays];
  ray_cutoffs(f, ray.cp, ray.sp, rho_cut);
  // Every node's disk point and radial weight, ray-major, then their h and weights in batches.
  std::vector<double> rho(kAlbedoNodes), cp(kAlbedoNodes), sp(kAlbedoNodes), radial(kAlbedoNodes);
  for (int k = 0, n = 0; k < kRays; ++k)
    for (int j = 0; j < kRadial; ++j, ++n) {
      rho[n] = rho_cut[k] * rule.rho[j], cp[n] = ray.cp[k], sp[n] = ray.sp[k];
      // (1/π) (2π/kRays) (w_j ρ_cut): the disk's uniform density, the φ weight of a ray with its mirror image,
      // the radial rule stretched onto [0, ρ_cut] (node_weights multiplies in the polar Jacobian ρ).
      radial[n] = (2.0 / kRays) * rule.w[j] * rho_cut[k];
    }
  AlbedoQuadrature q{std::vector<double>(kAlbedoNodes), std::vector<double>(kAlbedoNodes)};
  std::vector<double> wi_z(kAlbedoNodes);
  eval_points(f, rho.data(), cp.data(), sp.data(), q.cos_h.data(), wi_z.data(), kAlbedoNodes);
  node_weights(a, g1o, radial.data(), rho.data(), wi_z.data(), q.weight.data(), q.cos_h.data(), kAlbedoNodes);
  return q;
}

double integrate(const AlbedoQuadrature& q, const std::function<double(double)>& F) {
  double sum = 0;
  for (size_t j = 0; j < q.weight.size(); ++j) sum += q.weight[j] * F(q.cos_h[j]);
  return sum;
}

double ggx_albedo(double mu, double r) { return weight_sum(ggx_albedo_quadrature(mu, r)); }

double hemispherical_average(const std::function<double(double)>& f, int order) {
  if (order < 1) throw std::invalid_argument("hemispherical_average: order must be >= 1");
  return hemispherical_average_of(f, order);
}

double kulla_conty_lobe(double e_o, double e_i, double e_avg) {
  if (e_avg >= 1) return 0;
  return (1 - e_o) * (1 - e_i) / (kPi * (1 - e_avg));
}

double kulla_conty_fms(double f_avg, double e_avg) {
  // 1 − F_avg(1 − E_avg) written as (1 − F_avg) + F_avg E_avg, which is exactly E_avg at F_avg = 1.
  return f_avg * f_avg * e_avg / ((1 - f_avg) + f_avg * e_avg);
}

double kulla_conty_sample_mu(double u) { return std::sqrt(std::clamp(u, 0.0, 1.0)); }
double kulla_conty_pdf(double mu_i) { return std::max(0.0, mu_i) / kPi; }

double turquin_factor(double f0, double e) { return 1 + f0 * (1 - e) / e; }

AlbedoGrid make_albedo_grid(int mu_count, int r_count, int threads) {
  check_grid(mu_count, r_count);
  AlbedoGrid g{mu_count, r_count, std::vector<AlbedoQuadrature>(size_t(mu_count) * r_count)};
  // Each cell is its own computation written by index: the grid does not depend on the thread count.
  parallel_for(g.cells.size(), threads, [&](size_t c) {
    g.cells[c] = ggx_albedo_quadrature(double(c % mu_count) / (mu_count - 1), double(c / mu_count) / (r_count - 1));
  });
  return g;
}

std::vector<double> tabulate(const AlbedoGrid& grid, const std::function<double(double)>& F) {
  std::vector<double> out;
  out.reserve(grid.cells.size());
  for (const AlbedoQuadrature& q : grid.cells) out.push_back(integrate(q, F));
  return out;
}

std::array<std::vector<double>, 3> tabulate_rgb(const AlbedoGrid& grid,
                                                const std::function<std::array<double, 3>(double)>& F) {
  std::array<std::vector<double>, 3> out;
  for (const AlbedoQuadrature& q : grid.cells) append_rgb(out, q, F);
  return out;
}

std::vector<double> tabulate(int mu_count, int r_count, const std::function<double(double)>& F) {
  check_grid(mu_count, r_count);
  std::vector<double> out;
  out.reserve(size_t(mu_count) * r_count);
  for_each_cell(mu_count, r_count, [&](const AlbedoQuadrature& q) { out.push_back(integrate(q, F)); });
  return out;
}

std::array<std::vector<double>, 3> tabulate_rgb(int mu_count, int r_count,
                                                const std::function<std::array<double, 3>(double)>& F) {
  check_grid(mu_count, r_count);
  std::array<std::vector<double>, 3> out;
  for_each_cell(mu_count, r_count, [&](const AlbedoQuadrature& q) { append_rgb(out, q, F); });
  return out;
}

AlbedoTable make_albedo_table(int mu_count, int r_count) {
  return make_albedo_table(make_albedo_grid(mu_count, r_count, 1), 1);
}

AlbedoTable make_albedo_table(const AlbedoGrid& grid, int threads) {
  AlbedoTable t;
  t.mu_count = grid.mu_count, t.r_count = grid.r_count;
  for (const AlbedoQuadrature& q : grid.cells) t.e.push_back(weight_sum(q));  // Σ weight · 1, as tabulate sums it
  // E_avg(r) at hemispherical_average's 64 nodes: each r is one sequential sum, and the 64 × r_count cells are
  // built in parallel first (their E in index order, then the sum as hemispherical_average_of forms it).
  const GaussLegendre& g = gauss_legendre(64);
  std::vector<double> e(g.x.size() * grid.r_count);
  parallel_for(e.size(), threads,
               [&](size_t k) { e[k] = ggx_albedo(g.x[k % g.x.size()], double(k / g.x.size()) / (grid.r_count - 1)); });
  for (int i = 0; i < grid.r_count; ++i) {
    const double* ei = &e[size_t(i) * g.x.size()];
    t.e_avg.push_back(hemispherical_average_of([&](double) { return *ei++; }, 64));
  }
  return t;
}

double bilinear(const std::vector<double>& table, int mu_count, int r_count, double mu, double r) {
  check_grid(mu_count, r_count);
  if (table.size() != size_t(mu_count) * r_count)
    throw std::invalid_argument("bilinear: table has " + std::to_string(table.size()) + " entries, not " +
                                std::to_string(mu_count) + " x " + std::to_string(r_count));
  const double x = std::clamp(mu, 0.0, 1.0) * (mu_count - 1), y = std::clamp(r, 0.0, 1.0) * (r_count - 1);
  const int j = std::min(int(x), mu_count - 2), i = std::min(int(y), r_count - 2);
  const double tx = x - j, ty = y - i;
  const double* row0 = &table[size_t(i) * mu_count + j];
  const double* row1 = row0 + mu_count;
  return (1 - ty) * ((1 - tx) * row0[0] + tx * row0[1]) + ty * ((1 - tx) * row1[0] + tx * row1[1]);
}

}  // namespace nk
