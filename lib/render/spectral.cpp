#include "spectral.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "data_path.h"
#include "film_lut.h"
#include "ggx_albedo.h"
#include "lut.h"
#include "recipe.h"
#include "scene.h"
#include "spectral_fresnel.h"
#include "thin_film.h"

namespace nkr {

thread_local PathSpectrum* g_path_spectrum = nullptr;

const nk::EnumNames<Transport>& transport_names() {
  static const nk::EnumNames<Transport> names{"transport",
                                              {{Transport::rgb, "rgb"}, {Transport::spectral, "spectral"}}};
  return names;
}

float sample_visible_wavelength(float u) { return 538 - 138.888889f * std::atanh(0.85691062f - 1.82750197f * u); }

float visible_wavelength_pdf(float nm) {
  if (nm < 360 || nm > 830) return 0;
  const float c = std::cosh(0.0072f * (nm - 538));
  return 0.0039398042f / (c * c);
}

namespace {

constexpr double kX0 = 360, kXSpan = 470;  // the sigmoid polynomial's λ axis, normalised to [0, 1]

// Linear interpolation of a table on the grid at nm (clamped to its ends).
double on_grid(const std::vector<double>& v, const nk::WavelengthGrid& g, double nm) {
  const double t = std::clamp((nm - g.start_nm) / g.step_nm, 0.0, static_cast<double>(v.size() - 1));
  const size_t i = std::min(static_cast<size_t>(t), v.size() - 2);
  return v[i] + (t - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

// The grey s(λ) = v exactly (pbrt-v4's RGBToSpectrumTable does the same): sigmoid(c2) = v.
RgbSpectrum grey(double v) {
  const float c2 = v <= 0 ? -INFINITY : v >= 1 ? INFINITY : static_cast<float>((v - 0.5) / std::sqrt(v * (1 - v)));
  return {0, 0, c2, 1, false};
}

// hemispherical_average's nodes and weights, read off it once (it is a linear rule): the compiler's own
// F_avg quadrature at every grid wavelength of every metal, without remaking the rule each time.
struct Quadrature {
  std::vector<double> mu, w;
};
const Quadrature& hemisphere_rule() {
  static const Quadrature q = [] {
    Quadrature r;
    nk::hemispherical_average([&](double mu) { return r.mu.push_back(mu), 0.0; });
    for (const double node : r.mu)
      r.w.push_back(nk::hemispherical_average([&](double mu) { return mu == node ? 1.0 : 0.0; }));
    return r;
  }();
  return q;
}

}  // namespace

SpectralTransport::~SpectralTransport() = default;

SpectralTransport::SpectralTransport(const MetalLibrary& lib, const std::string& data_dir) {
  if (lib.luts.empty()) throw std::runtime_error("--transport spectral: no metals to take the colorimetry from");
  lib.color_space();  // throws if the metals disagree
  const auto roots = nk::data_search_path(data_dir);
  const nk::Recipe r0 = nk::recipe_of(lib.luts[0].meta, lib.catalog, lib.cie_catalog);
  grid_ = r0.grid;
  c_ = nk::load_colorimetry(r0.cie_catalog, roots, r0.grid, r0.illuminant, nk::color_space(r0.space));
  for (const auto& l : lib.luts) {
    const nk::Recipe r = nk::recipe_of(l.meta, lib.catalog, lib.cie_catalog);
    if (r.grid.start_nm != r0.grid.start_nm || r.grid.step_nm != r0.grid.step_nm || r.grid.end_nm != r0.grid.end_nm ||
        r.illuminant != r0.illuminant)
      throw std::runtime_error(std::string("--transport spectral: ") + l.meta.name +
                               " was compiled on another grid or illuminant than " + lib.luts[0].meta.name);
    const nk::Resampled nk = nk::resample_dataset(r, l.meta.source, roots);
    Metal m{nk::media_on_grid(nk, r.ambient_ior), nullptr, {}};
    if (l.film)
      m.film = std::make_shared<const nk::FilmSpectrum>(
          nk::film_spectrum(nk, nk::resample_dataset(r, l.film->film, roots), r.grid, r.ambient_ior));
    const Quadrature& q = hemisphere_rule();
    for (const auto& medium : m.media) {
      double f = 0;
      for (size_t i = 0; i < q.mu.size(); ++i) f += q.w[i] * medium.reflectance(q.mu[i]);
      m.f_avg.push_back(f);
    }
    metals_.push_back(std::move(m));
  }
  double y = 0;
  for (size_t l = 0; l < c_.observer.y.size(); ++l) y += c_.illuminant.s[l] * c_.observer.y[l];
  y_norm_ = y * r0.grid.step_nm;  // the Riemann sum of ∫ S ȳ dλ on the grid, as the LUTs' weights have it
  double ybar = 0;
  for (double v : c_.observer.y) ybar += v;
  band_scale_ = y / ybar;
}

PathSpectrum SpectralTransport::path(float u) const {
  PathSpectrum p;
  p.transport = this;
  const nk::WavelengthGrid& g = grid_;
  for (int i = 0; i < 4; ++i) {
    float ui = u + 0.25f * i;
    if (ui >= 1) ui -= 1;  // Wilkie et al. 2014: the others rotated from the hero by a quarter of the range
    const float nm = std::clamp(sample_visible_wavelength(ui), 360.0f, 830.0f);
    p.nm[i] = nm, p.pdf[i] = visible_wavelength_pdf(nm);
    p.x[i] = static_cast<float>((nm - kX0) / kXSpan);
    p.illuminant[i] = static_cast<float>(on_grid(c_.illuminant.s, g, nm));
    const nk::Vec3 rgb = nk::mul(c_.xyz_to_rgb, nk::Vec3{on_grid(c_.observer.x, g, nm), on_grid(c_.observer.y, g, nm),
                                                         on_grid(c_.observer.z, g, nm)});
    const double w = 1 / (4 * p.pdf[i] * y_norm_);  // the four lanes' average, per unit white
    for (int c = 0; c < 3; ++c) p.to_rgb[i][c] = static_cast<float>(rgb[c] * w);
  }
  return p;
}

Color SpectralTransport::to_rgb(Color l, const PathSpectrum& p) const {
  Color out;
  float* o[3] = {&out.r, &out.g, &out.b};
  for (int c = 0; c < 3; ++c)
    *o[c] = l.r * p.to_rgb[0][c] + l.g * p.to_rgb[1][c] + l.b * p.to_rgb[2][c] + l.w * p.to_rgb[3][c];
  out.w = out.g;
  return out;
}

namespace {

// The colour of sigmoid(c0 x² + c1 x + c2) under the colorimetry's illuminant, and its derivatives by c.
struct FitPoint {
  nk::Vec3 rgb;
  nk::Mat3 jacobian;  // d rgb[i] / d c[j]
};
FitPoint fit_point(const nk::Colorimetry& c, const nk::WavelengthGrid& g, const nk::Vec3& coeffs) {
  nk::Vec3 xyz{0, 0, 0};
  nk::Mat3 dxyz{};
  const nk::TristimulusWeights& w = c.weights;
  for (size_t l = 0; l < w.x.size(); ++l) {
    const double x = (g.at(static_cast<int>(l)) - kX0) / kXSpan;
    const double t = (coeffs[0] * x + coeffs[1]) * x + coeffs[2];
    const double s = 0.5 + t / (2 * std::sqrt(1 + t * t)), ds = 0.5 / std::pow(1 + t * t, 1.5);
    const double wl[3] = {w.x[l], w.y[l], w.z[l]}, dt[3] = {x * x, x, 1};
    for (int i = 0; i < 3; ++i) {
      xyz[i] += s * wl[i];
      for (int j = 0; j < 3; ++j) dxyz[i][j] += ds * dt[j] * wl[i];
    }
  }
  return {nk::mul(c.xyz_to_rgb, xyz), nk::mul(c.xyz_to_rgb, dxyz)};
}
double norm2(const nk::Vec3& v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; }

}  // namespace

RgbSpectrum SpectralTransport::reflectance(Color rgb) const {
  if (rgb.r == rgb.g && rgb.g == rgb.b) return grey(rgb.r);
  // A bounded spectrum reaches 0 and 1 only in the limit: the target is kept just inside.
  const nk::Vec3 target{std::clamp<double>(rgb.r, 1e-5, 1 - 1e-5), std::clamp<double>(rgb.g, 1e-5, 1 - 1e-5),
                        std::clamp<double>(rgb.b, 1e-5, 1 - 1e-5)};
  const RgbSpectrum start = grey((target[0] + target[1] + target[2]) / 3);
  nk::Vec3 c{0, 0, start.c2};
  FitPoint f = fit_point(c_, grid_, c);
  auto residual = [&](const FitPoint& q) {
    return nk::Vec3{q.rgb[0] - target[0], q.rgb[1] - target[1], q.rgb[2] - target[2]};
  };
  double err = norm2(residual(f));
  // Gauss-Newton (three equations, three unknowns: Newton), its step halved until the residual shrinks.
  for (int it = 0; it < 100 && err > 1e-16; ++it) {
    const nk::Vec3 step = nk::mul(nk::inverse(f.jacobian), residual(f));
    bool better = false;
    for (double a = 1; a > 1e-4 && !better; a /= 2) {
      const nk::Vec3 next{c[0] - a * step[0], c[1] - a * step[1], c[2] - a * step[2]};
      const FitPoint g = fit_point(c_, grid_, next);
      const double e = norm2(residual(g));
      if (std::isfinite(e) && e < err) c = next, f = g, err = e, better = true;
    }
    if (!better) break;
  }
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), 1, false};
}

RgbSpectrum SpectralTransport::emitter(Color rgb) const {
  const float m = std::max({rgb.r, rgb.g, rgb.b});
  if (!(m > 0)) return {0, 0, 0, 0, true};
  RgbSpectrum s = reflectance(rgb / (2 * m));  // pbrt-v4's RGBIlluminantSpectrum: a fit at half the maximum
  s.scale = 2 * m, s.emitter = true;
  return s;
}

Color SpectralTransport::rgb_of(const RgbSpectrum& s) const {
  // An emitter's spectrum is scale · σ · S, and the film divides by ∫ S ȳ: its colour is scale · σ's reflectance
  // colour.
  nk::Vec3 xyz{0, 0, 0};
  for (size_t l = 0; l < c_.weights.x.size(); ++l) {
    const float x = static_cast<float>((grid_.at(static_cast<int>(l)) - kX0) / kXSpan);
    const double v = s.scale * sigmoid((s.c0 * x + s.c1) * x + s.c2);
    xyz[0] += v * c_.weights.x[l], xyz[1] += v * c_.weights.y[l], xyz[2] += v * c_.weights.z[l];
  }
  const nk::Vec3 rgb = nk::mul(c_.xyz_to_rgb, xyz);
  return {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])};
}

float SpectralTransport::lane_reflectance(const Metal& m, float nm, float cos_theta, float film_nm) const {
  const double t = std::clamp((nm - grid_.start_nm) / grid_.step_nm, 0.0, static_cast<double>(m.media.size() - 1));
  const double mu = std::clamp(static_cast<double>(cos_theta), 0.0, 1.0);
  if (film_nm >= 0 && m.film) {  // the Airy sum at the nearest grid wavelength (1 nm apart in the shipped recipe)
    const nk::FilmSpectrum& f = *m.film;
    const size_t l = static_cast<size_t>(std::lround(t));
    return static_cast<float>(
        nk::reflectance_at(nk::film_angle_terms(f.n0, f.film[l], f.substrate[l], f.lambda_nm[l], mu), film_nm));
  }
  const size_t i = std::min(static_cast<size_t>(t), m.media.size() - 2);
  const double a = t - static_cast<double>(i);
  nk::FresnelMedium medium = m.media[i];  // η² interpolated between the grid's wavelengths
  medium.eta2_re += a * (m.media[i + 1].eta2_re - medium.eta2_re);
  medium.eta2_im += a * (m.media[i + 1].eta2_im - medium.eta2_im);
  return static_cast<float>(medium.reflectance(mu));
}

Color SpectralTransport::fresnel(int metal, float cos_theta, float film_nm, const PathSpectrum& p) const {
  const Metal& m = metals_[metal];
  return {lane_reflectance(m, p.nm[0], cos_theta, film_nm), lane_reflectance(m, p.nm[1], cos_theta, film_nm),
          lane_reflectance(m, p.nm[2], cos_theta, film_nm), lane_reflectance(m, p.nm[3], cos_theta, film_nm)};
}

Color SpectralTransport::walk(int metal, const float* cos_h, int bounces, float film_nm, const PathSpectrum& p) const {
  Color t(1, 1, 1, 1);
  for (int b = 0; b < bounces; ++b) t *= fresnel(metal, cos_h[b], film_nm, p);
  return t;
}

Color SpectralTransport::fms(int metal, float e_avg, const PathSpectrum& p) const {
  const Metal& m = metals_[metal];
  float v[4];
  for (int i = 0; i < 4; ++i) v[i] = static_cast<float>(nk::kulla_conty_fms(on_grid(m.f_avg, grid_, p.nm[i]), e_avg));
  return {v[0], v[1], v[2], v[3]};
}

double SpectralTransport::reflectance_at(int metal, double nm, double cos_theta) const {
  return lane_reflectance(metals_[metal], static_cast<float>(nm), static_cast<float>(cos_theta), -1);
}

Color lane_fresnel(const PathSpectrum& p, int metal, float cos_theta, float film_nm) {
  return p.transport->fresnel(metal, cos_theta, film_nm, p);
}

float SpectralTransport::dielectric_ior(int dielectric, float nm) const { return dielectrics_[dielectric].at(nm); }

void enable_spectral_transport(Scene& s, const std::string& data_dir) {
  auto t = std::make_shared<SpectralTransport>(s.metals, data_dir);
  t->dielectrics_ = s.dielectrics;
  std::map<std::array<float, 3>, RgbSpectrum> fitted;  // an environment map repeats its values: fit each once
  auto emitter = [&](Color c) {
    const std::array<float, 3> key{c.r, c.g, c.b};
    const auto it = fitted.find(key);
    return it != fitted.end() ? it->second : fitted.emplace(key, t->emitter(c)).first->second;
  };
  for (Material& m : s.materials)
    m.albedo_spectrum = t->reflectance(m.albedo), m.emission_spectrum = emitter(m.emission);
  for (Light& l : s.lights) l.spectrum = emitter(l.emission);
  s.environment_spectrum = emitter(s.environment);
  if (s.environment_map) {
    auto map = std::make_shared<EnvironmentMap>(*s.environment_map);
    read_environment_spectra(*map);  // a scene file's map was read without them
    if (map->has_spectra())
      map->set_band_scale(static_cast<float>(t->band_scale()));  // its own spectra: no uplift of its RGB
    else
      map->fit_spectra(emitter);
    s.environment_map = map;
  }
  s.spectral = t;
}

}  // namespace nkr
