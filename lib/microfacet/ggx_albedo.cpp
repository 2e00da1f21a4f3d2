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
  V3 h(double p1, double d2) const { return frame.normal(p1, d2); }  // d2: before the warp onto the projection
  double cos_h(V3 h) const { return sin_o * h.x + mu * h.z; }
  double wi_z(V3 h) const { return 2 * cos_h(h) * h.z - mu; }  // wi = 2 (wo·h) h − wo
};

// The first zero of wi.z along the ray ρ (cos φ, sin φ), by bisection: wi.z > 0 at the centre (h lies
// between n and wo) and ≤ 0 on the rim (h ⊥ wo or h.z = 0 send wi below the horizon); checked to cross
// once in between. (Regula falsi needs fewer steps on average but stalls against the rim's square root.)
double ray_cutoff(const VisibleNormals& vn, double cp, double sp) {
  // At μ = 0, wi.z = 2 (wo·h) h.z > 0 for every visible normal: the whole disk, without rounding at its rim.
  if (vn.mu == 0) return 1;
  const auto above = [&](double rho) { return vn.wi_z(vn.h(rho * cp, rho * sp)) > 0; };
  double lo = 0, hi = 1;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (above(mid) ? lo : hi) = mid;
  }
  return lo;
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
  const VisibleNormals vn(mu, a);
  const double g1o = ggx::g1_cos(mu, a);
  const RadialRule& rule = radial_rule();
  AlbedoQuadrature q;
  q.weight.reserve(kAlbedoNodes), q.cos_h.reserve(kAlbedoNodes);
  for (int k = 0; k < kRays; ++k) {
    // Midpoints of [−π/2, π/2]: with their mirror images, the periodic trapezoid rule on the circle.
    const double phi = -0.5 * kPi + kPi * (k + 0.5) / kRays, cp = std::cos(phi), sp = std::sin(phi);
    const double rho_cut = ray_cutoff(vn, cp, sp);
    for (int j = 0; j < kRadial; ++j) {
      const double rho = rho_cut * rule.rho[j];
      const V3 h = vn.h(rho * cp, rho * sp);
      const double wz = vn.wi_z(h);
      // G2/G1(wo) = (1 + Λo)/(1 + Λo + Λi) = 1/(1 + Λi G1(wo)): 1 at μ = 0, where Λo = ∞.
      const double g2_over_g1 = wz > 0 ? 1 / (1 + ggx::lambda_cos(wz, a) * g1o) : 0;
      // (1/π) (2π/kRays) (w_j ρ_cut) ρ: the disk's uniform density, the φ weight of a ray with its mirror
      // image, the radial rule stretched onto [0, ρ_cut], and the polar Jacobian.
      q.weight.push_back((2.0 / kRays) * rule.w[j] * rho_cut * rho * g2_over_g1);
      q.cos_h.push_back(std::clamp(vn.cos_h(h), 0.0, 1.0));
    }
  }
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
