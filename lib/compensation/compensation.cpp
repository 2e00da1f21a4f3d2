#include "compensation.h"

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

#include "catalog.h"
#include "data_path.h"
#include "ciede2000.h"
#include "dataset.h"
#include "ggx_albedo.h"
#include "lut.h"
#include "pcg.h"
#include "random_walk.h"
#include "rough_tables.h"
#include "spectral_fresnel.h"

namespace nk {

namespace {

constexpr int kOrder = 64;  // Gauss-Legendre order of every hemispherical integral (E_avg's own, lib/microfacet)

Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

// Per channel F_ms from an RGB F_avg: what engines do.
Vec3 fms_rgb(const Vec3& f_avg, double e_avg) {
  return {kulla_conty_fms(f_avg[0], e_avg), kulla_conty_fms(f_avg[1], e_avg), kulla_conty_fms(f_avg[2], e_avg)};
}

// Everything the deterministic methods need at one μ: E, E_F and the Turquin-scaled E_F.
struct AtMu {
  double e = 0;
  Vec3 e_f{0, 0, 0};
};
AtMu at_mu(const CompensationMetal& m, double mu, double r) {
  const AlbedoQuadrature q = ggx_albedo_quadrature(mu, r);
  AtMu a;
  for (size_t j = 0; j < q.weight.size(); ++j) {
    const Vec3 f = m.rgb(q.cos_h[j]);
    a.e += q.weight[j];
    for (int ch = 0; ch < 3; ++ch) a.e_f[ch] += q.weight[j] * f[ch];
  }
  return a;
}

Vec3 turquin(const AtMu& a, const Vec3& f0) {
  return {a.e_f[0] * turquin_factor(f0[0], a.e), a.e_f[1] * turquin_factor(f0[1], a.e),
          a.e_f[2] * turquin_factor(f0[2], a.e)};
}

// Mean and standard error of an RGB estimator.
struct MeanRgb {
  Vec3 sum{0, 0, 0}, sum2{0, 0, 0};
  void add(const Vec3& x) {
    for (int ch = 0; ch < 3; ++ch) sum[ch] += x[ch], sum2[ch] += x[ch] * x[ch];
  }
  Vec3 mean(int n) const { return {sum[0] / n, sum[1] / n, sum[2] / n}; }
  Vec3 standard_error(int n) const {
    Vec3 se{};
    for (int ch = 0; ch < 3; ++ch) {
      const double m = sum[ch] / n, var = n > 1 ? std::max(0.0, (sum2[ch] - n * m * m) / (n - 1)) : 0.0;
      se[ch] = std::sqrt(var / n);
    }
    return se;
  }
};

// The walk's stream: a function of the seed, r and which estimate, never of the metal.
uint64_t stream_of(uint64_t seed, double r, int estimate) {
  uint64_t bits;
  std::memcpy(&bits, &r, sizeof bits);
  return nkr::mix64(seed ^ nkr::mix64(bits + 0x9e3779b97f4a7c15ULL * static_cast<uint64_t>(estimate + 1)));
}

}  // namespace

Vec3 schlick_f_avg(const Vec3& f0) {
  Vec3 f{};
  for (int ch = 0; ch < 3; ++ch) f[ch] = f0[ch] + (1 - f0[ch]) / 21;
  return f;
}

Vec3 f82_tint_f_avg(const Vec3& f0, const Vec3& a) {
  Vec3 f{};
  for (int ch = 0; ch < 3; ++ch) f[ch] = f0[ch] + (1 - f0[ch]) / 21 - a[ch] / 126;
  return f;
}

Vec3 f_avg_rgb(const CompensationMetal& m) {
  Vec3 f{};
  for (int ch = 0; ch < 3; ++ch) f[ch] = hemispherical_average([&](double mu) { return m.rgb(mu)[ch]; }, kOrder);
  return f;
}

const std::vector<std::string>& compensation_methods() {
  static const std::vector<std::string> m{"walk (truth)",    "none",        "turquin_f0",  "kc_favg_f0",
                                          "kc_favg_schlick", "kc_favg_f82", "kc_favg_rgb", "kc_fms_spectral"};
  return m;
}

CompensationMetal compensation_metal(const Recipe& recipe, const std::string& dataset,
                                     const std::vector<std::string>& roots, const Vec3& f0, const Vec3& f82_a,
                                     int table_entries) {
  if (table_entries < 2) throw std::invalid_argument("compensation_metal: table_entries must be >= 2");
  const SpectralFresnel f = spectral_fresnel(recipe, dataset, roots);
  CompensationMetal m;
  auto table = std::make_shared<std::vector<Vec3>>(static_cast<size_t>(table_entries));
  for (int i = 0; i < table_entries; ++i) (*table)[i] = f.rgb(lut_cos_theta(AngleParam::cos_theta, i, table_entries));
  for (int i = 0; i + 1 < table_entries; ++i) {
    const double c = 0.5 * (lut_cos_theta(AngleParam::cos_theta, i, table_entries) +
                            lut_cos_theta(AngleParam::cos_theta, i + 1, table_entries));
    const Vec3 exact = f.rgb(c), lerp = lut_at(*table, AngleParam::cos_theta, c);
    for (int ch = 0; ch < 3; ++ch) m.rgb_error = std::max(m.rgb_error, std::abs(exact[ch] - lerp[ch]));
  }
  m.rgb = [table](double c) { return lut_at(*table, AngleParam::cos_theta, c); };
  m.walk_rgb = [f](const float* cos_h, int bounces) { return f.walk_rgb(cos_h, bounces); };

  // The same media and colorimetry as spectral_fresnel() builds, for the per-wavelength F_avg(λ).
  auto c = std::make_shared<const Colorimetry>(
      load_colorimetry(recipe.cie_catalog, roots, recipe.grid, recipe.illuminant, color_space(recipe.space)));
  auto media = std::make_shared<const std::vector<FresnelMedium>>(
      media_on_grid(resample_dataset(recipe, dataset, roots), recipe.ambient_ior));
  m.wavelengths = media->size();
  m.reflectance = [media](size_t l, double cos) { return (*media)[l].reflectance(std::clamp(cos, 0.0, 1.0)); };
  m.spectrum_rgb = [c](const std::vector<double>& s) {
    Vec3 xyz{0, 0, 0};
    for (size_t l = 0; l < s.size(); ++l)
      xyz[0] += s[l] * c->weights.x[l], xyz[1] += s[l] * c->weights.y[l], xyz[2] += s[l] * c->weights.z[l];
    return mul(c->xyz_to_rgb, xyz);
  };
  const Vec3 mine = spectral_rgb(*media, *c, 1.0), theirs = f.rgb(1.0);
  for (int ch = 0; ch < 3; ++ch)
    if (std::abs(mine[ch] - theirs[ch]) > 1e-12)
      throw std::logic_error("compensation_metal: rebuilt media disagree with spectral_fresnel for " + dataset);
  m.f0 = f0, m.f82_a = f82_a;
  return m;
}

CompensationMetal spectral_metal(size_t wavelengths, std::function<double(size_t, double)> reflectance,
                                 std::function<Vec3(const std::vector<double>&)> spectrum_rgb, const Vec3& f0,
                                 const Vec3& f82_a) {
  CompensationMetal m;
  m.wavelengths = wavelengths;
  m.reflectance = std::move(reflectance);
  m.spectrum_rgb = std::move(spectrum_rgb);
  m.rgb = [n = wavelengths, R = m.reflectance, to_rgb = m.spectrum_rgb](double c) {
    std::vector<double> s(n);
    for (size_t l = 0; l < n; ++l) s[l] = R(l, c);
    return to_rgb(s);
  };
  m.walk_rgb = [n = wavelengths, R = m.reflectance, to_rgb = m.spectrum_rgb](const float* cos_h, int bounces) {
    std::vector<double> s(n, 1.0);
    for (size_t l = 0; l < n; ++l)
      for (int b = 0; b < bounces; ++b) s[l] *= R(l, cos_h[b]);
    return to_rgb(s);
  };
  m.f0 = f0, m.f82_a = f82_a;
  return m;
}

CompensationResult compare_compensation(const CompensationMetal& m, double r, const ColorSpace& space,
                                        const CompensationOptions& o) {
  if (!(r >= 0 && r <= 1)) throw std::invalid_argument("compare_compensation: roughness r (= sqrt(alpha)) must be in [0, 1]");
  if (o.walks < 2) throw std::invalid_argument("compare_compensation: need at least 2 walks");
  CompensationResult res;
  res.r = r;

  // ---- The walk: N walks from μ = 1, and N from μ = sqrt(u) (density 2μ), whose mean is 2∫A μ dμ. ----
  const float alpha = static_cast<float>(r * r);
  MeanRgb normal, hemi;
  for (int estimate = 0; estimate < 2; ++estimate) {
    nkr::Pcg32 pcg(o.seed, stream_of(o.seed, r, estimate));
    auto rng = [&pcg] { return pcg.uniform(); };
    MeanRgb& acc = estimate == 0 ? normal : hemi;
    for (int i = 0; i < o.walks; ++i) {
      nkr::V3 wo{0, 0, 1};
      if (estimate == 1) {
        const float mu = std::sqrt(1 - pcg.uniform());  // in (0, 1]: the walk needs wo.z > 0; φ = 0 by symmetry
        wo = {std::sqrt(std::max(0.0f, 1 - mu * mu)), 0, mu};
      }
      const nkr::Walk w = nkr::random_walk(wo, alpha, rng);
      if (w.escaped && w.bounces > 0) {
        acc.add(m.walk_rgb(w.cos_h.data(), w.bounces));
      } else {
        acc.add({0, 0, 0});
        ++res.walks_absorbed;
      }
    }
  }
  const Vec3 walk_n = normal.mean(o.walks), walk_h = hemi.mean(o.walks);
  res.walk_se_normal = normal.standard_error(o.walks), res.walk_se_hemispherical = hemi.standard_error(o.walks);
  res.walk_de_se_normal = delta_e_rgb(walk_n, add(walk_n, res.walk_se_normal), space);
  res.walk_de_se_hemispherical = delta_e_rgb(walk_h, add(walk_h, res.walk_se_hemispherical), space);

  // ---- The deterministic methods: E, E_F at μ = 1 and at the Gauss-Legendre nodes of the hemisphere. ----
  std::map<double, AtMu> nodes;  // each node's quadrature built once, whatever number of averages read it
  auto at = [&](double mu) -> const AtMu& {
    auto it = nodes.find(mu);
    if (it == nodes.end()) it = nodes.emplace(mu, at_mu(m, mu, r)).first;
    return it->second;
  };
  auto average = [&](const std::function<Vec3(const AtMu&)>& f) {
    Vec3 v{};
    for (int ch = 0; ch < 3; ++ch) v[ch] = hemispherical_average([&](double mu) { return f(at(mu))[ch]; }, kOrder);
    return v;
  };
  const AtMu& one = at(1.0);
  res.e_normal = one.e;
  res.e_avg = hemispherical_average([&](double mu) { return at(mu).e; }, kOrder);
  const Vec3 e_f_avg = average([](const AtMu& a) { return a.e_f; });

  // F_avg(λ) per wavelength, for the spectral F_ms; the RGB F_avg from the RGB Fresnel, as an engine has it.
  std::vector<double> fms_l(m.wavelengths);
  for (size_t l = 0; l < m.wavelengths; ++l)
    fms_l[l] =
        kulla_conty_fms(hemispherical_average([&](double mu) { return m.reflectance(l, mu); }, kOrder), res.e_avg);
  const Vec3 f_avg = f_avg_rgb(m);

  auto row = [&](const std::string& method, const Vec3& n, const Vec3& h) {
    res.rows.push_back({method, n, h, delta_e_rgb(n, walk_n, space), delta_e_rgb(h, walk_h, space)});
  };
  res.rows.push_back({compensation_methods()[0], walk_n, walk_h, 0, 0});
  row("none", one.e_f, e_f_avg);
  row("turquin_f0", turquin(one, m.f0), average([&](const AtMu& a) { return turquin(a, m.f0); }));
  // Kulla-Conty: A(μ) = E_F(μ) + (1 − E(μ)) F_ms; its hemispherical average is E_F,avg + (1 − E_avg) F_ms.
  auto kulla_conty = [&](const std::string& method, const Vec3& f_ms) {
    Vec3 n{}, h{};
    for (int ch = 0; ch < 3; ++ch)
      n[ch] = one.e_f[ch] + (1 - one.e) * f_ms[ch], h[ch] = e_f_avg[ch] + (1 - res.e_avg) * f_ms[ch];
    row(method, n, h);
  };
  kulla_conty("kc_favg_f0", fms_rgb(m.f0, res.e_avg));
  kulla_conty("kc_favg_schlick", fms_rgb(schlick_f_avg(m.f0), res.e_avg));
  kulla_conty("kc_favg_f82", fms_rgb(f82_tint_f_avg(m.f0, m.f82_a), res.e_avg));
  kulla_conty("kc_favg_rgb", fms_rgb(f_avg, res.e_avg));
  kulla_conty("kc_fms_spectral", m.spectrum_rgb(fms_l));
  return res;
}

}  // namespace nk
