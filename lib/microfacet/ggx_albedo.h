// Pre-integrated GGX quantities for rough metals: the single-scattering directional albedo E_F(μ, r) for
// any Fresnel F, its hemispherical average, tables of both, and the two multiple-scattering compensations
// built on them (Kulla & Conty 2017, Turquin 2019).
//
// The model is ggx.h's, which the renderer and the random walk use too: GGX / Trowbridge-Reitz NDF
//   D(h) = α² / (π ((α² − 1) cos²θh + 1)²),
// height-correlated Smith G2 = 1 / (1 + Λ(wo) + Λ(wi)), G1 = 1 / (1 + Λ), Λ(w) = (−1 + sqrt(1 + α² tan²θ)) / 2.
// Conventions, everywhere below: r is the perceptual roughness with α = r² (the renderer's `roughness` is
// α itself), μ = cos θ of the outgoing (view) direction wo, both in [0, 1] and clamped there; cos_h is
// wo·h, the angle the Fresnel term is evaluated at. Everything is in double.
#pragma once
#include <array>
#include <functional>
#include <vector>

namespace nk {

// ---- Directional albedo ------------------------------------------------------------------------------

// E_F(μ, r) = ∫ F(wo·h) D G2 / (4 μ) dωi  =  Σ_j weight[j] F(cos_h[j]).
// The nodes do not depend on F, so one quadrature serves F = 1, an RGB Fresnel LUT or each wavelength.
struct AlbedoQuadrature {
  std::vector<double> weight, cos_h;
};

// Nodes over the visible-normal distribution of wo (Heitz 2018, JCGT 7(4), the unit disk → h map), with
// the estimator weight G2(wo, wi) / G1(wo) and wi = reflect(wo, h). On each ray of the disk from its
// centre the region where wi is above the horizon is [0, ρ_cut), found by bisection, so the cutoff is an
// end of every Gauss-Legendre interval instead of a kink inside one. kAlbedoNodes nodes (32 rays over the
// half disk, mirror symmetry doubles them, × 32 Gauss-Legendre points); |E − exact| < 3e-6 on [0, 1]².
// r = 0 (more exactly α² below the smallest normal double) is the mirror: one node, weight 1, cos_h = μ.
// μ = 0 is the limit μ → 0, evaluated exactly: G2/G1 → 1 and every visible normal reflects upwards, so
// E(0, r) = 1 for F = 1 (height-correlated masking: at grazing only the highest, unshadowed facets are seen).
// E approaches it steeply, 1 − E ≈ μ ln(1/μ) at r = 1.
constexpr int kAlbedoNodes = 32 * 32;
AlbedoQuadrature ggx_albedo_quadrature(double mu, double r);

// Σ_j weight[j] F(cos_h[j]).
double integrate(const AlbedoQuadrature& q, const std::function<double(double cos_h)>& F);

// E(μ, r) with F = 1: the energy single scattering keeps.
double ggx_albedo(double mu, double r);

// ---- Hemispherical averages --------------------------------------------------------------------------

// Gauss-Legendre nodes x (descending from near 1) and weights w on [0, 1], of the given order (≥ 1): built once
// per order and kept (thread-safe).
struct GaussLegendre {
  std::vector<double> x, w;
};
const GaussLegendre& gauss_legendre(int order);

// 2 ∫₀¹ f(μ) μ dμ by Gauss-Legendre of the given order (exact for f a polynomial of degree 2·order − 2).
// E_avg(r) = hemispherical_average(E(·, r)), F_avg = hemispherical_average(F).
double hemispherical_average(const std::function<double(double mu)>& f, int order = 64);

// The same sum without a std::function: f is called once per node, in node order.
template <class F>
double hemispherical_average_of(const F& f, int order = 64) {
  const GaussLegendre& g = gauss_legendre(order);
  double sum = 0;
  for (int i = 0; i < order; ++i) sum += g.w[i] * f(g.x[i]) * g.x[i];
  return 2 * sum;
}

// ---- Multiple-scattering compensation ----------------------------------------------------------------

// Kulla & Conty 2017 ("Revisiting Physically Based Shading at Imageworks", SIGGRAPH course), the white
// multiple-scattering lobe, without the cosine: f_ms(μo, μi) = (1 − E(μo)) (1 − E(μi)) / (π (1 − E_avg)),
// chosen so that ∫ f_ms μi dωi = 1 − E(μo): with F = 1 single + multiple scattering keeps all the energy.
// e_avg = 1 (the mirror, where E = 1 too) gives 0, the limit.
double kulla_conty_lobe(double e_o, double e_i, double e_avg);

// Kulla & Conty 2017: the colour of the multiple-scattering lobe, which the white lobe is multiplied by,
// F_ms = F_avg² E_avg / (1 − F_avg (1 − E_avg)): the energy of the bounces after the first,
// F_avg E_avg Σ_{k≥1} (F_avg (1 − E_avg))^k, over its F = 1 value 1 − E_avg. 1 for F_avg = 1 exactly.
// Needs e_avg > 0 (GGX E_avg ≥ 0.409 for r ≤ 1).
double kulla_conty_fms(double f_avg, double e_avg);

// Sampling the lobe: cosine-weighted, μi = sqrt(u) (φ uniform), density μi / π per steradian. The lobe's
// own μi shape (1 − E(μi)) μi is close to it and the weight f_ms μi / pdf = π f_ms stays bounded.
double kulla_conty_sample_mu(double u);
double kulla_conty_pdf(double mu_i);

// Turquin 2019 ("Practical multiple scattering compensation for microfacet models", Ubisoft tech report):
// scale the single-scattering lobe by 1 + f0 (1 − E) / E, with E = E(μo) the white albedo, f0 the
// normal-incidence reflectance. Needs e > 0.
double turquin_factor(double f0, double e);

// ---- Tables ------------------------------------------------------------------------------------------

// Entries at μ_j = j / (mu_count − 1), r_i = i / (r_count − 1) (both counts ≥ 2), r-major.
struct AlbedoTable {
  int mu_count = 0, r_count = 0;
  std::vector<double> e;      // e[i * mu_count + j] = E(μ_j, r_i)
  std::vector<double> e_avg;  // e_avg[i] = E_avg(r_i), from the exact E (not the table) at order 64
};
AlbedoTable make_albedo_table(int mu_count = 32, int r_count = 32);

// E_F on the same grid, r-major; tabulate_rgb builds each cell's quadrature once for the three channels.
std::vector<double> tabulate(int mu_count, int r_count, const std::function<double(double cos_h)>& F);
std::array<std::vector<double>, 3> tabulate_rgb(int mu_count, int r_count,
                                                const std::function<std::array<double, 3>(double cos_h)>& F);

// The same, with the quadratures of the whole grid built once and kept, for tabulating many F (every metal
// of a catalog, every wavelength): building them is ~60 µs a cell, summing one F over a cell ~1000 times
// less per node. Memory: kAlbedoNodes × 16 bytes a cell, 16 MB for 32 × 32.
struct AlbedoGrid {
  int mu_count = 0, r_count = 0;
  std::vector<AlbedoQuadrature> cells;  // cells[i * mu_count + j] at (μ_j, r_i)
};
AlbedoGrid make_albedo_grid(int mu_count = 32, int r_count = 32, int threads = 1);  // threads 0: all cores

// The F = 1 table from a grid's quadratures (E is their weight sums) and E_avg from its own 64 × r_count cells,
// built on `threads` workers; the same values as make_albedo_table(grid.mu_count, grid.r_count), bit for bit.
AlbedoTable make_albedo_table(const AlbedoGrid& grid, int threads);
std::vector<double> tabulate(const AlbedoGrid& grid, const std::function<double(double cos_h)>& F);
std::array<std::vector<double>, 3> tabulate_rgb(const AlbedoGrid& grid,
                                                const std::function<std::array<double, 3>(double cos_h)>& F);

// Bilinear look-up in a table laid out as above, μ and r clamped to [0, 1].
// Linear in μ is coarse near μ = 0, where E has an infinite slope and, at small r, a dip (see README.md).
double bilinear(const std::vector<double>& table, int mu_count, int r_count, double mu, double r);

}  // namespace nk
