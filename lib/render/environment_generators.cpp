#include "environment_generators.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <Imath/half.h>

#include <cstdio>
#include <stdexcept>

#include "atomic_file.h"
#include "color_space.h"
#include "environment.h"
#include "image_io.h"

namespace nkr {
namespace {

constexpr double kPiD = nk::kPi;
constexpr double kDeg = kPiD / 180;

void check_size(int width, int height) {
  if (width < 2 || height < 2 || height % 2 != 0 || width > (1 << 15) || height > (1 << 15))
    throw std::invalid_argument(
        "environment size: expected width >= 2 and an even height >= 2 (the horizon is a row boundary), at most 32768");
}

// Piecewise Gaussian of Wyman et al. 2013: different widths left and right of the mean.
double lobe(double l, double mu, double s1, double s2) {
  const double t = (l - mu) / (l < mu ? s1 : s2);
  return std::exp(-0.5 * t * t);
}

// Planck's law up to a constant: λ⁻⁵ / (exp(c2 / λT) − 1), c2 = hc/k = 1.438777e7 nm·K.
double planck(double lambda_nm, double kelvin) {
  return std::pow(lambda_nm, -5) / std::expm1(1.438777e7 / (lambda_nm * kelvin));
}

nk::Vec3 spectrum_to_xyz(const std::vector<double>& s, const nk::Observer& o) {
  nk::Vec3 xyz{0, 0, 0};
  for (size_t i = 0; i < s.size(); ++i) xyz[0] += s[i] * o.x[i], xyz[1] += s[i] * o.y[i], xyz[2] += s[i] * o.z[i];
  return xyz;
}

// XYZ → linear sRGB, the plain matrix of the space (no chromatic adaptation: light sources keep their colour).
V3 xyz_to_srgb(const nk::Vec3& xyz) {
  static const nk::Mat3 m = nk::inverse(nk::rgb_to_xyz(nk::color_space("srgb")));
  const nk::Vec3 c = nk::mul(m, xyz);
  return {static_cast<float>(std::max(0.0, c[0])), static_cast<float>(std::max(0.0, c[1])),
          static_cast<float>(std::max(0.0, c[2]))};
}

// The unit direction at (azimuth, elevation), environment.h's frame.
nk::Vec3 direction(double azimuth, double elevation) {
  const double theta = kPiD / 2 - elevation;
  return {std::sin(theta) * std::sin(azimuth), std::cos(theta), -std::sin(theta) * std::cos(azimuth)};
}

double smooth_ramp(double x, double feather) {  // 0 outside, 1 inside, smoothstep across [−f/2, f/2]
  if (feather <= 0) return x >= 0 ? 1 : 0;
  const double t = std::clamp(x / feather + 0.5, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

double wrap_deg(double a) { return a - 360 * std::floor((a + 180) / 360); }  // to [−180, 180)

// CIE 015:2018 Table 6, the components of daylight S0, S1, S2, 300 to 830 nm every 10 nm.
constexpr double kDaylight[3][54] = {
    {0.04,  6.0,   29.6,  55.3,  57.3,  61.8,  61.5,  68.8,  63.4,  65.8,  94.8,  104.8, 105.9, 96.8,
     113.9, 125.6, 125.5, 121.3, 121.3, 113.5, 113.1, 110.8, 106.5, 108.8, 105.3, 104.4, 100.0, 96.0,
     95.1,  89.1,  90.5,  90.3,  88.4,  84.0,  85.1,  81.9,  82.6,  84.9,  81.3,  71.9,  74.3,  76.4,
     63.3,  71.7,  77.0,  65.2,  47.7,  68.6,  65.0,  66.0,  61.0,  53.3,  58.9,  61.9},
    {0.02,  4.5,   22.4,  42.0,  40.6, 41.6,  38.0,  42.4,  38.5,  35.0,  43.4,  46.3,  43.9,  37.1,
     36.7,  35.9,  32.6,  27.9,  24.3, 20.1,  16.2,  13.2,  8.6,   6.1,   4.2,   1.9,   0.0,   -1.6,
     -3.5,  -3.5,  -5.8,  -7.2,  -8.6, -9.5,  -10.9, -10.7, -12.0, -14.0, -13.6, -12.0, -13.3, -12.9,
     -10.6, -11.6, -12.2, -10.2, -7.8, -11.2, -10.4, -10.6, -9.7,  -8.3,  -9.3,  -9.8},
    {0.0,  2.0,  4.0,  8.5,  7.8,  6.7,  5.3,  6.1,  3.0, 1.2, -1.1, -0.5, -0.7, -1.2, -2.6, -2.9, -2.8, -2.6,
     -2.6, -1.8, -1.5, -1.3, -1.2, -1.0, -0.5, -0.3, 0.0, 0.2, 0.5,  2.1,  3.2,  4.1,  4.7,  5.1,  6.7,  7.3,
     8.6,  9.8,  10.2, 8.3,  9.6,  8.5,  7.0,  7.6,  8.0, 6.7, 5.2,  7.4,  6.8,  7.0,  6.4,  5.5,  6.1,  6.5}};

double observer_y_sum(const nk::Observer& o) {
  double y = 0;
  for (double v : o.y) y += v;
  return y;
}

// Planck's spectrum at `kelvin` and luminance `luminance` in the header's unit, at nm.
struct PlanckSpectrum {
  double kelvin, factor;
  PlanckSpectrum(double k, double luminance, const nk::Observer& o, const nk::WavelengthGrid& g) : kelvin(k) {
    double y = 0;
    for (int i = 0; i < g.size(); ++i) y += planck(g.at(i), k) * o.y[i];
    factor = luminance * observer_y_sum(o) / y;
  }
  double operator()(double nm) const { return factor * planck(nm, kelvin); }
};

std::vector<double> daylight_on_bands(const std::array<double, 3>& c, const std::vector<float>& bands) {
  std::vector<double> v;
  for (float nm : bands) {
    const auto s = daylight_components(nm);
    v.push_back(c[0] * s[0] + c[1] * s[1] + c[2] * s[2]);
  }
  return v;
}

void put(LatLongImage& img, int i, int j, V3 v) {
  float* p = &img.rgb[(static_cast<size_t>(j) * img.width + i) * 3];
  p[0] = v.x, p[1] = v.y, p[2] = v.z;
}
V3 get(const LatLongImage& img, int i, int j) {
  const float* p = &img.rgb[(static_cast<size_t>(j) * img.width + i) * 3];
  return {p[0], p[1], p[2]};
}

// Preetham et al. 1999, Appendix A.2: the Perez et al. 1993 distribution F(θ, γ) = (1 + A e^(B / cos θ))
// (1 + C e^(D γ) + E cos² γ), its coefficients linear in turbidity, for Y, x and y.
struct Perez {
  double a, b, c, d, e;
  double operator()(double theta, double gamma) const {
    return (1 + a * std::exp(b / std::cos(theta))) *
           (1 + c * std::exp(d * gamma) + e * std::cos(gamma) * std::cos(gamma));
  }
};

}  // namespace

nk::Observer analytic_observer(const nk::WavelengthGrid& grid) {
  nk::Observer o{"CIE 1931 2-degree observer, Wyman-Sloan-Shirley 2013 multi-lobe fit", {}, {}, {}};
  for (int i = 0; i < grid.size(); ++i) {
    const double l = grid.at(i);
    o.x.push_back(1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) -
                  0.065 * lobe(l, 501.1, 20.4, 26.2));
    o.y.push_back(0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1));
    o.z.push_back(1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8));
  }
  return o;
}

std::vector<float> spectral_bands(float step_nm) {
  if (!(step_nm >= 0 && step_nm <= 470)) throw std::invalid_argument("spectral band step: expected 0-470 nm");
  std::vector<float> nm;
  if (step_nm == 0) return nm;
  for (int k = 0; nm.empty() || nm.back() < 830; ++k) nm.push_back(360 + step_nm * k);
  return nm;
}

std::array<double, 3> daylight_components(double nm) {
  const double t = std::clamp((nm - 300) / 10, 0.0, 53.0);
  const int i = std::min(static_cast<int>(t), 52);
  const double a = t - i;
  std::array<double, 3> s;
  for (int k = 0; k < 3; ++k) s[k] = kDaylight[k][i] + a * (kDaylight[k][i + 1] - kDaylight[k][i]);
  return s;
}

namespace {
// XYZ → the daylight components' weights: the inverse of their tristimulus values' matrix.
nk::Mat3 daylight_inverse(const nk::Observer& o, const nk::WavelengthGrid& grid) {
  nk::Mat3 a{};  // a[i][j]: component j's tristimulus value i, in the header's unit
  const double ybar = observer_y_sum(o);
  for (int l = 0; l < grid.size(); ++l) {
    const auto s = daylight_components(grid.at(l));
    const double cmf[3] = {o.x[l], o.y[l], o.z[l]};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a[i][j] += s[j] * cmf[i] / ybar;
  }
  return nk::inverse(a);
}
}  // namespace

std::array<double, 3> daylight_fit(const nk::Vec3& xyz, const nk::Observer& o, const nk::WavelengthGrid& grid) {
  return nk::mul(daylight_inverse(o, grid), xyz);
}

V3 blackbody_srgb(double kelvin, const nk::Observer& observer, const nk::WavelengthGrid& grid) {
  if (!(kelvin >= 500 && kelvin <= 1e5))
    throw std::invalid_argument("colour temperature: expected 500-100000 K, got " + std::to_string(kelvin));
  std::vector<double> s;
  for (int i = 0; i < grid.size(); ++i) s.push_back(planck(grid.at(i), kelvin));
  nk::Vec3 xyz = spectrum_to_xyz(s, observer);
  const double y = xyz[1];
  for (double& v : xyz) v /= y;
  return xyz_to_srgb(xyz);
}

std::vector<SoftBox> default_soft_boxes() {
  return {
      {140, 30, 40, 30, 5600, 8},   // key: behind the camera, to its right, high
      {-130, 20, 50, 25, 6500, 2},  // fill: to the camera's left, larger and dimmer
      {0, 62, 90, 12, 4800, 4},     // a strip overhead, across the view
      {-60, 12, 10, 36, 3200, 5},   // a warm vertical strip behind the objects, left, out of view: rim light
  };
}

namespace {

// A studio texel's make-up: the gradient's mean grey and each box's mean weight over its sub-samples.
struct StudioTexel {
  double grey = 0;
  std::vector<double> box;
};

// The spectra of studio texels: grey × the white daylight + Σ weight × the box's Planck spectrum, per band.
void studio_spectra(const StudioSettings& s, const std::vector<StudioTexel>& texels, const nk::Observer& observer,
                    const nk::WavelengthGrid& grid, LatLongImage& img) {
  const size_t nb = s.bands_nm.size();
  img.bands_nm = s.bands_nm;
  if (nb == 0) return;
  static const nk::Mat3 to_xyz = nk::rgb_to_xyz(nk::color_space("srgb"));
  const std::vector<double> white =
      daylight_on_bands(daylight_fit(nk::mul(to_xyz, nk::Vec3{1, 1, 1}), observer, grid), s.bands_nm);
  std::vector<std::vector<double>> box(s.boxes.size());
  for (size_t k = 0; k < s.boxes.size(); ++k) {
    const PlanckSpectrum p(s.boxes[k].kelvin, s.boxes[k].luminance, observer, grid);
    for (float nm : s.bands_nm) box[k].push_back(p(nm));
  }
  img.spectral.assign(texels.size() * nb, 0.0f);
  for (size_t t = 0; t < texels.size(); ++t)
    for (size_t b = 0; b < nb; ++b) {
      double v = texels[t].grey * white[b];
      for (size_t k = 0; k < box.size(); ++k) v += texels[t].box[k] * box[k][b];
      img.spectral[t * nb + b] = static_cast<float>(std::max(0.0, v));
    }
}

}  // namespace

LatLongImage make_studio(const StudioSettings& s, const nk::Observer& observer, const nk::WavelengthGrid& grid) {
  check_size(s.width, s.height);
  std::vector<V3> colour;
  for (const SoftBox& b : s.boxes) {
    if (!(b.width_deg > 0 && b.height_deg > 0 && b.luminance >= 0))
      throw std::invalid_argument("soft box: expected a positive size and a non-negative luminance");
    colour.push_back(blackbody_srgb(b.kelvin, observer, grid) * b.luminance);
  }
  LatLongImage img{s.width, s.height, std::vector<float>(static_cast<size_t>(s.width) * s.height * 3), {}, {}};
  std::vector<StudioTexel> texels(s.bands_nm.empty() ? 0 : static_cast<size_t>(s.width) * s.height,
                                  StudioTexel{0, std::vector<double>(s.boxes.size(), 0.0)});
  constexpr int kSub = 4;
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i) {
      V3 sum{0, 0, 0};
      StudioTexel* texel = texels.empty() ? nullptr : &texels[static_cast<size_t>(j) * s.width + i];
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b) {
          const double u = (i + (b + 0.5) / kSub) / s.width, v = (j + (a + 0.5) / kSub) / s.height;
          const double elevation = 90 - 180 * v, azimuth = 360 * (u - 0.5);
          const double grey = elevation >= 0 ? s.horizon + (s.zenith - s.horizon) * elevation / 90
                                             : s.horizon + (s.nadir - s.horizon) * -elevation / 90;
          sum += V3{1, 1, 1} * static_cast<float>(grey);
          if (texel) texel->grey += static_cast<float>(grey) / (kSub * kSub);
          for (size_t k = 0; k < s.boxes.size(); ++k) {
            const SoftBox& box = s.boxes[k];
            const double w =
                smooth_ramp(box.width_deg / 2 - std::abs(wrap_deg(azimuth - box.azimuth_deg)), s.feather_deg) *
                smooth_ramp(box.height_deg / 2 - std::abs(elevation - box.elevation_deg), s.feather_deg);
            if (w > 0) sum += colour[k] * static_cast<float>(w);
            if (w > 0 && texel) texel->box[k] += static_cast<float>(w) / (kSub * kSub);
          }
        }
      put(img, i, j, sum / (kSub * kSub));
    }
  studio_spectra(s, texels, observer, grid, img);
  return img;
}

V3 horizontal_irradiance(const LatLongImage& img) {
  double e[3] = {0, 0, 0};
  const double dphi = 2 * kPiD / img.width;
  for (int j = 0; j < img.height; ++j) {
    const double t0 = j * kPiD / img.height, t1 = std::min((j + 1) * kPiD / img.height, kPiD / 2);
    if (t0 >= kPiD / 2) break;
    const double w =
        dphi * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2;  // ∫ cos θ dω over one pixel
    for (int i = 0; i < img.width; ++i) {
      const V3 c = get(img, i, j);
      e[0] += c.x * w, e[1] += c.y * w, e[2] += c.z * w;
    }
  }
  return {static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2])};
}

std::vector<double> horizontal_spectral_irradiance(const LatLongImage& img) {
  const size_t nb = img.bands_nm.size();
  std::vector<double> e(nb, 0.0);
  const double dphi = 2 * kPiD / img.width;
  for (int j = 0; j < img.height / 2; ++j) {  // the horizon is a row boundary (check_size)
    const double t0 = j * kPiD / img.height, t1 = (j + 1) * kPiD / img.height;
    const double w = dphi * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2;
    for (size_t t = static_cast<size_t>(j) * img.width; t < static_cast<size_t>(j + 1) * img.width; ++t)
      for (size_t b = 0; b < nb; ++b) e[b] += img.spectral[t * nb + b] * w;
  }
  return e;
}

namespace {

// The sky without the sun at turbidity T, the sun θs from the zenith towards `sun`: the zenith luminance
// (kcd/m²) and chromaticity, and the Perez distributions (Preetham et al. 1999, A.2).
struct PreethamSky {
  double ts;
  nk::Vec3 sun;
  double zY, zx, zy;
  Perez fY, fx, fy;

  PreethamSky(double T, double ts_, nk::Vec3 sun_) : ts(ts_), sun(sun_) {
    const double chi = (4.0 / 9 - T / 120) * (kPiD - 2 * ts);
    zY = (4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192;
    const double t2 = ts * ts, t3 = t2 * ts;
    zx = T * T * (0.00166 * t3 - 0.00375 * t2 + 0.00209 * ts) +
         T * (-0.02903 * t3 + 0.06377 * t2 - 0.03202 * ts + 0.00394) +
         (0.11693 * t3 - 0.21196 * t2 + 0.06052 * ts + 0.25886);
    zy = T * T * (0.00275 * t3 - 0.00610 * t2 + 0.00317 * ts) +
         T * (-0.04214 * t3 + 0.08970 * t2 - 0.04153 * ts + 0.00516) +
         (0.15346 * t3 - 0.26756 * t2 + 0.06670 * ts + 0.26688);
    fY = {0.1787 * T - 1.4630, -0.3554 * T + 0.4275, -0.0227 * T + 5.3251, 0.1206 * T - 2.5771, -0.0670 * T + 0.3703};
    fx = {-0.0193 * T - 0.2592, -0.0665 * T + 0.0008, -0.0004 * T + 0.2125, -0.0641 * T - 0.8989, -0.0033 * T + 0.0452};
    fy = {-0.0167 * T - 0.2608, -0.0950 * T + 0.0092, -0.0079 * T + 0.2102, -0.0441 * T - 1.6537, -0.0109 * T + 0.0529};
  }
  V3 operator()(const nk::Vec3& d) const {
    const double theta =
        std::min(std::acos(std::clamp(d[1], -1.0, 1.0)), kPiD / 2 - 1e-3);  // the horizon's value at grazing
    const double gamma = std::acos(std::clamp(d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2], -1.0, 1.0));
    const double Y = zY * fY(theta, gamma) / fY(0, ts), x = zx * fx(theta, gamma) / fx(0, ts),
                 y = zy * fy(theta, gamma) / fy(0, ts);
    return xyz_to_srgb({x / y * Y, Y, (1 - x - y) / y * Y});
  }
};

// The sun: 5778 K through Rayleigh and aerosol extinction at Kasten's air mass (Preetham et al. 1999, A.2;
// λ in µm, Ångström α = 1.3, β = 0.04608 T − 0.04586), scaled to 128 klx outside the atmosphere.
struct SunSpectrum {
  double air_mass, beta, to_klx = 1;
  SunSpectrum(double T, double ts, const nk::Observer& observer, const nk::WavelengthGrid& grid)
      : air_mass(1 / (std::cos(ts) + 0.15 * std::pow(93.885 - ts / kDeg, -1.253))), beta(0.04608 * T - 0.04586) {
    std::vector<double> above;
    for (int i = 0; i < grid.size(); ++i) above.push_back(planck(grid.at(i), 5778));
    to_klx = 128 / spectrum_to_xyz(above, observer)[1];
  }
  double transmitted(double nm) const {  // times to_klx: klx per unit of spectrum_to_xyz's sum
    const double um = nm / 1000;
    return planck(nm, 5778) * std::exp(-air_mass * (0.008735 * std::pow(um, -4.08) + beta * std::pow(um, -1.3)));
  }
};

// The sun's illuminance at normal incidence in klx, per channel.
V3 sun_normal_illuminance(const SunSpectrum& sun, const nk::Observer& observer, const nk::WavelengthGrid& grid) {
  std::vector<double> below;
  for (int i = 0; i < grid.size(); ++i) below.push_back(sun.transmitted(grid.at(i)));
  nk::Vec3 sun_xyz = spectrum_to_xyz(below, observer);
  for (double& v : sun_xyz) v *= sun.to_klx;
  return xyz_to_srgb(sun_xyz);
}

// Above the horizon: the sky (2 × 2 samples per pixel) into sky_img, and the fraction of each pixel the sun
// disk covers (16 × 16 samples, near the sun only) into coverage. Returns the disk's solid angle as the map
// holds it, Σ coverage × pixel solid angle.
double sky_and_sun_disk(const SkySettings& s, const PreethamSky& sky, LatLongImage& sky_img,
                        std::vector<float>& coverage) {
  const nk::Vec3& sun = sky.sun;
  const int half = s.height / 2;
  const double r = s.sun_radius_deg * kDeg, cos_r = std::cos(r);
  const double reach =
      r + 0.5 * std::hypot(kPiD / s.height, 2 * kPiD / s.width);  // a pixel centre farther than this sees no sun
  double sun_solid_angle = 0;
  for (int j = 0; j < half; ++j)
    for (int i = 0; i < s.width; ++i) {
      V3 sum{0, 0, 0};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
          sum += sky(direction(2 * kPiD * ((i + 0.25 + 0.5 * b) / s.width - 0.5),
                               kPiD / 2 - kPiD * (j + 0.25 + 0.5 * a) / s.height));
      put(sky_img, i, j, sum / 4);
      const nk::Vec3 c = direction(2 * kPiD * ((i + 0.5) / s.width - 0.5), kPiD / 2 - kPiD * (j + 0.5) / s.height);
      if (std::acos(std::clamp(c[0] * sun[0] + c[1] * sun[1] + c[2] * sun[2], -1.0, 1.0)) > reach) continue;
      constexpr int kSub = 16;
      int inside = 0;
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b) {
          const nk::Vec3 d = direction(2 * kPiD * ((i + (b + 0.5) / kSub) / s.width - 0.5),
                                       kPiD / 2 - kPiD * (j + (a + 0.5) / kSub) / s.height);
          inside += d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2] >= cos_r;
        }
      if (!inside) continue;
      coverage[static_cast<size_t>(j) * s.width + i] = static_cast<float>(inside) / (kSub * kSub);
      const double omega = 2 * kPiD / s.width * (std::cos(j * kPiD / s.height) - std::cos((j + 1) * kPiD / s.height));
      sun_solid_angle += coverage[static_cast<size_t>(j) * s.width + i] * omega;
    }
  return sun_solid_angle;
}

void check_sky(const SkySettings& s) {
  check_size(s.width, s.height);
  if (!(s.turbidity >= 1.7f && s.turbidity <= 10))
    throw std::invalid_argument("turbidity: expected 1.7-10 (Preetham's fit covers 2-6)");
  if (!(s.sun_elevation_deg >= 1 && s.sun_elevation_deg <= 90))
    throw std::invalid_argument("sun elevation: expected 1-90 degrees (the model has no night or twilight)");
  if (!(s.sun_radius_deg > 0 && s.sun_radius_deg <= 10))
    throw std::invalid_argument("sun radius: expected (0, 10] degrees");
  if (!(s.ground_albedo >= 0 && s.ground_albedo <= 1)) throw std::invalid_argument("ground albedo: expected 0-1");
}

}  // namespace

namespace {

// The sky's spectra (SkySettings::bands_nm): each sky texel's daylight_fit to its XYZ plus the sun disk's
// coverage × its spectrum, times `scale`; below the horizon the ground, albedo / π × the spectral irradiance.
void sky_spectra(const SkySettings& s, const LatLongImage& sky_img, const std::vector<float>& coverage,
                 const std::vector<double>& sun_radiance, double scale, const nk::Observer& observer,
                 const nk::WavelengthGrid& grid, LatLongImage& img) {
  const size_t nb = s.bands_nm.size();
  img.bands_nm = s.bands_nm;
  if (nb == 0) return;
  static const nk::Mat3 to_xyz = nk::rgb_to_xyz(nk::color_space("srgb"));
  std::vector<std::array<double, 3>> components;
  for (float nm : s.bands_nm) components.push_back(daylight_components(nm));
  const nk::Mat3 fit = daylight_inverse(observer, grid);
  img.spectral.assign(static_cast<size_t>(s.width) * s.height * nb, 0.0f);
  const size_t half = static_cast<size_t>(s.width) * (s.height / 2);
  for (size_t t = 0; t < half; ++t) {
    const float* p = &sky_img.rgb[t * 3];
    const nk::Vec3 c = nk::mul(fit, nk::mul(to_xyz, nk::Vec3{p[0], p[1], p[2]}));
    for (size_t b = 0; b < nb; ++b) {
      const auto& d = components[b];
      const double v = c[0] * d[0] + c[1] * d[1] + c[2] * d[2] + coverage[t] * sun_radiance[b];
      img.spectral[t * nb + b] = static_cast<float>(std::max(0.0, v * scale));
    }
  }
  const std::vector<double> e = horizontal_spectral_irradiance(img);
  for (size_t t = half; t < static_cast<size_t>(s.width) * s.height; ++t)
    for (size_t b = 0; b < nb; ++b) img.spectral[t * nb + b] = static_cast<float>(e[b] * s.ground_albedo / kPiD);
}

}  // namespace

LatLongImage make_sky(const SkySettings& s, const nk::Observer& observer, const nk::WavelengthGrid& grid,
                      SkyInfo* info) {
  check_sky(s);
  const double T = s.turbidity, ts = (90 - s.sun_elevation_deg) * kDeg;
  const PreethamSky sky(T, ts, direction(s.sun_azimuth_deg * kDeg, s.sun_elevation_deg * kDeg));
  const SunSpectrum sun(T, ts, observer, grid);
  const V3 sun_normal = sun_normal_illuminance(sun, observer, grid);  // klx at normal incidence, per channel

  LatLongImage sky_img{
      s.width, s.height, std::vector<float>(static_cast<size_t>(s.width) * s.height * 3, 0.0f), {}, {}};
  LatLongImage sun_img = sky_img;
  const int half = s.height / 2;
  std::vector<float> coverage(static_cast<size_t>(s.width) * half, 0.0f);
  const double sun_solid_angle = sky_and_sun_disk(s, sky, sky_img, coverage);
  if (!(sun_solid_angle > 0)) throw std::logic_error("make_sky: the sun covers no pixel");
  // The disk's radiance so that the map's sun gives exactly the sun's illuminance at normal incidence.
  const V3 sun_radiance = sun_normal / static_cast<float>(sun_solid_angle);  // kcd/m²
  for (int j = 0; j < half; ++j)
    for (int i = 0; i < s.width; ++i) put(sun_img, i, j, sun_radiance * coverage[static_cast<size_t>(j) * s.width + i]);

  // Normalise: horizontal illuminance π. The ground below the horizon reflects what falls on it.
  const V3 e_sky = horizontal_irradiance(sky_img), e_sun = horizontal_irradiance(sun_img), e = e_sky + e_sun;
  const double scale = kPiD / luminance(e);
  LatLongImage img{s.width, s.height, std::vector<float>(sky_img.rgb.size()), {}, {}};
  const V3 ground = e * static_cast<float>(s.ground_albedo / kPiD * scale);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
      put(img, i, j, j < half ? (get(sky_img, i, j) + get(sun_img, i, j)) * static_cast<float>(scale) : ground);
  std::vector<double> sun_bands;  // the disk's spectral radiance, in the header's unit (spectrum_to_xyz has no ∫ ȳ)
  for (float nm : s.bands_nm)
    sun_bands.push_back(sun.transmitted(nm) * sun.to_klx * observer_y_sum(observer) / sun_solid_angle);
  sky_spectra(s, sky_img, coverage, sun_bands, scale, observer, grid, img);
  if (info) *info = {1 / scale, luminance(e_sun), luminance(e_sky), sun_radiance * static_cast<float>(scale)};
  return img;
}

namespace {
// "S0.550,000000nm": Fichet et al. 2021 §3.1, the emissive (unpolarised: Stokes S0) channel at 550 nm, its
// decimal separator a comma because '.' separates OpenEXR layers.
std::string spectral_channel_name(float nm) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "S0.%.6fnm", static_cast<double>(nm));
  std::string s = buf;
  s[s.find('.', 3)] = ',';
  return s;
}
}  // namespace

void write_lat_long_exr(const std::string& path, Imf::Header header, const LatLongImage& img, bool half_spectral) {
  const size_t nb = img.bands_nm.size(), n = static_cast<size_t>(img.width) * img.height;
  if (img.rgb.size() != n * 3 || img.spectral.size() != n * nb)
    throw std::logic_error(path + ": the image's channels do not match its size");
  if (nb == 0) return nk::write_exr_rgb(path, header, img.rgb);
  header.insert("spectralLayoutVersion", Imf::StringAttribute("1.0"));
  header.insert("emissiveUnits", Imf::StringAttribute("W.m^-2.sr^-1"));
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  const Imf::PixelType type = half_spectral ? Imf::HALF : Imf::FLOAT;
  for (float nm : img.bands_nm) header.channels().insert(spectral_channel_name(nm), Imf::Channel(type));
  std::vector<Imath::half> halves;
  if (half_spectral) halves.assign(img.spectral.begin(), img.spectral.end());
  nk::write_atomically(path, [&](const std::string& tmp) {
    try {
      Imf::OutputFile file(tmp.c_str(), header);
      Imf::FrameBuffer fb;
      char* rgb = const_cast<char*>(reinterpret_cast<const char*>(img.rgb.data()));
      const size_t px = 3 * sizeof(float);
      for (int c = 0; c < 3; ++c)
        fb.insert(c == 0   ? "R"
                  : c == 1 ? "G"
                           : "B",
                  Imf::Slice(Imf::FLOAT, rgb + c * sizeof(float), px, px * img.width));
      const size_t size = half_spectral ? sizeof(Imath::half) : sizeof(float);
      char* spectral = half_spectral ? reinterpret_cast<char*>(halves.data())
                                     : const_cast<char*>(reinterpret_cast<const char*>(img.spectral.data()));
      for (size_t b = 0; b < nb; ++b)
        fb.insert(spectral_channel_name(img.bands_nm[b]),
                  Imf::Slice(type, spectral + b * size, nb * size, nb * size * img.width));
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": cannot write OpenEXR: " + e.what());
    }
  });
}

}  // namespace nkr
