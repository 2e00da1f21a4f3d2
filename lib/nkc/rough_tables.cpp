#include "rough_tables.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ciede2000.h"
#include "lut.h"

namespace nk {

namespace {

// lut_at's entry and fraction: i and t − i of the position t of cos θ on the LUT's axis.
void lut_position(size_t entries, AngleParam p, double cos_theta, size_t& i, double& f) {
  const double c = std::clamp(cos_theta, 0.0, 1.0), last = static_cast<double>(entries - 1);
  const double t = p == AngleParam::cos_theta ? (1 - c) * last : std::acos(c) * (2 / M_PI) * last;
  i = std::min(static_cast<size_t>(t), entries - 2);
  f = t - static_cast<double>(i);
}

}  // namespace

Vec3 lut_at(const std::vector<Vec3>& lut, AngleParam p, double cos_theta) {
  size_t i;
  double f;
  lut_position(lut.size(), p, cos_theta, i, f);
  const Vec3 &a = lut[i], &b = lut[i + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

LutNodes lut_nodes(const AlbedoGrid& grid, AngleParam param, size_t entries) {
  if (entries < 2 || entries > UINT32_MAX) throw std::invalid_argument("lut_nodes: a LUT needs 2 to 2^32 entries");
  LutNodes n{&grid, entries, param, {}, {}, {}};
  for (const AlbedoQuadrature& q : grid.cells) {
    n.offset.push_back(n.index.size());
    for (double cos_h : q.cos_h) {
      size_t i;
      double f;
      lut_position(entries, param, cos_h, i, f);
      n.index.push_back(static_cast<uint32_t>(i)), n.frac.push_back(f);
    }
  }
  return n;
}

AlbedoTables albedo_tables(const Recipe& r) { return albedo_tables(make_albedo_grid(r.rough_mu, r.rough_r), 1); }

AlbedoTables albedo_tables(const AlbedoGrid& grid, int threads) {
  const AlbedoTable t = make_albedo_table(grid, threads);
  return {t.mu_count, t.r_count, t.e, t.e_avg};
}

namespace {

// E_F of kCells cells side by side: Σ_n weight_n lut_at(cos_h_n) per channel, each cell's channel one sequential
// sum in node order (tabulate_rgb's sums, without its std::function), with the LUT positions found once
// (lut_nodes). The cells' sums are independent chains, so they overlap instead of waiting on one another.
constexpr size_t kCells = 4;
void cells_e_f(const LutNodes& nodes, const Vec3* lut, size_t first, size_t count, Vec3* out) {
  const std::vector<AlbedoQuadrature>& cells = nodes.grid->cells;
  double s[kCells][3] = {};
  const double* w[kCells];
  const uint32_t* idx[kCells];
  const double* fr[kCells];
  size_t offset = nodes.offset[first];
  size_t len = cells[first].weight.size();
  for (size_t k = 0; k < count; ++k) {
    const AlbedoQuadrature& q = cells[first + k];
    w[k] = q.weight.data(), idx[k] = nodes.index.data() + offset, fr[k] = nodes.frac.data() + offset;
    offset += q.weight.size();
    len = std::min(len, q.weight.size());
  }
  // Lockstep over the nodes the cells have in common (all of them on a full grid), then any cell's rest alone.
  const auto add = [&](size_t k, size_t n) {
    const Vec3 &a = lut[idx[k][n]], &b = lut[idx[k][n] + 1];
    const double f = fr[k][n], wn = w[k][n];
    s[k][0] += wn * (a[0] + f * (b[0] - a[0])), s[k][1] += wn * (a[1] + f * (b[1] - a[1])),
        s[k][2] += wn * (a[2] + f * (b[2] - a[2]));
  };
  if (count == kCells)
    for (size_t n = 0; n < len; ++n)
      for (size_t k = 0; k < kCells; ++k) add(k, n);
  else
    len = 0;
  for (size_t k = 0; k < count; ++k)
    for (size_t n = len; n < cells[first + k].weight.size(); ++n) add(k, n);
  for (size_t k = 0; k < count; ++k) out[k] = {s[k][0], s[k][1], s[k][2]};
}

// F_avg per wavelength, hemispherical_average's 64-node sum with the wavelengths side by side (the loop over them
// vectorises; each is still one sequential sum over the nodes).
std::vector<double> f_avg_per_wavelength(const std::vector<FresnelMedium>& media) {
  const GaussLegendre& g = gauss_legendre(64);
  std::vector<double> sum(media.size(), 0.0);
  for (size_t i = 0; i < g.x.size(); ++i) {
    const double w = g.w[i], x = g.x[i];
    for (size_t l = 0; l < media.size(); ++l)
      sum[l] += w * FresnelMedium::reflectance(media[l].eta2_re, media[l].eta2_im, x) * x;
  }
  for (double& v : sum) v *= 2;
  return sum;
}

// The RGB F_avg: the exact integral at the 64 nodes (one spectral pass for the three channels), then each
// channel's sum as hemispherical_average forms it.
Vec3 f_avg_rgb(const std::vector<FresnelMedium>& media, const Colorimetry& c) {
  const GaussLegendre& g = gauss_legendre(64);
  std::vector<Vec3> rgb(g.x.size());
  spectral_rgb_block(media, c, g.x.data(), static_cast<int>(g.x.size()), rgb.data());
  Vec3 f;
  for (int ch = 0; ch < 3; ++ch) {
    size_t i = 0;
    f[ch] = hemispherical_average_of([&](double) { return rgb[i++][ch]; }, 64);
  }
  return f;
}

}  // namespace

RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const AlbedoGrid& grid, const AlbedoTables& albedo) {
  return compile_rough(media, lut, r, c, lut_nodes(grid, r.param, lut.size()), albedo);
}

RoughTables compile_rough(const std::vector<FresnelMedium>& media, const std::vector<Vec3>& lut, const Recipe& r,
                          const Colorimetry& c, const LutNodes& nodes, const AlbedoTables& albedo) {
  if (lut.size() != nodes.entries || r.param != nodes.param)
    throw std::invalid_argument("compile_rough: the LUT's size or spacing is not the one its nodes were placed in");
  RoughTables t;
  const size_t cells = nodes.grid->cells.size();
  t.e_f.resize(cells);
  for (size_t first = 0; first < cells; first += kCells)
    cells_e_f(nodes, lut.data(), first, std::min(kCells, cells - first), t.e_f.data() + first);
  t.f_avg = f_avg_rgb(media, c);
  // Kulla-Conty's F_ms is not linear in F: per wavelength first, then the colour integral.
  const std::vector<double> f_avg_l = f_avg_per_wavelength(media);
  for (int i = 0; i < albedo.r_count; ++i) {
    const double e_avg = albedo.e_avg[i];
    Vec3 xyz{0, 0, 0};
    for (size_t l = 0; l < media.size(); ++l) {
      const double f = kulla_conty_fms(f_avg_l[l], e_avg);
      xyz[0] += f * c.weights.x[l], xyz[1] += f * c.weights.y[l], xyz[2] += f * c.weights.z[l];
    }
    t.f_ms.push_back(mul(c.xyz_to_rgb, xyz));
    t.f_ms_rgb.push_back(
        {kulla_conty_fms(t.f_avg[0], e_avg), kulla_conty_fms(t.f_avg[1], e_avg), kulla_conty_fms(t.f_avg[2], e_avg)});
    t.f_ms_de.push_back(delta_e_rgb(t.f_ms.back(), t.f_ms_rgb.back(), c.space));
  }
  return t;
}

}  // namespace nk
