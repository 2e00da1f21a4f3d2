#include "environment_generators.h"

#include <stdexcept>

#include "color_space.h"
#include "environment.h"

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

LatLongImage make_studio(const StudioSettings& s, const nk::Observer& observer, const nk::WavelengthGrid& grid) {
  check_size(s.width, s.height);
  std::vector<V3> colour;
  for (const SoftBox& b : s.boxes) {
    if (!(b.width_deg > 0 && b.height_deg > 0 && b.luminance >= 0))
      throw std::invalid_argument("soft box: expected a positive size and a non-negative luminance");
    colour.push_back(blackbody_srgb(b.kelvin, observer, grid) * b.luminance);
  }
  LatLongImage img{s.width, s.height, std::vector<float>(static_cast<size_t>(s.width) * s.height * 3)};
  constexpr int kSub = 4;
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i) {
      V3 sum{0, 0, 0};
      for (int a = 0; a < kSub; ++a)
        for (int b = 0; b < kSub; ++b) {
          const double u = (i + (b + 0.5) / kSub) / s.width, v = (j + (a + 0.5) / kSub) / s.height;
          const double elevation = 90 - 180 * v, azimuth = 360 * (u - 0.5);
          const double grey = elevation >= 0 ? s.horizon + (s.zenith - s.horizon) * elevation / 90
                                             : s.horizon + (s.nadir - s.horizon) * -elevation / 90;
          sum += V3{1, 1, 1} * static_cast<float>(grey);
          for (size_t k = 0; k < s.boxes.size(); ++k) {
            const SoftBox& box = s.boxes[k];
            const double w =
                smooth_ramp(box.width_deg / 2 - std::abs(wrap_deg(azimuth - box.azimuth_deg)), s.feather_deg) *
                smooth_ramp(box.height_deg / 2 - std::abs(elevation - box.elevation_deg), s.feather_deg);
            if (w > 0) sum += colour[k] * static_cast<float>(w);
          }
        }
      put(img, i, j, sum / (kSub * kSub));
    }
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
// λ in µm, Ångström α = 1.3, β = 0.04608 T − 0.04586), scaled to 128 klx outside the atmosphere. Returns its
// illuminance at normal incidence in klx, per channel.
V3 sun_normal_illuminance(double T, double ts, const nk::Observer& observer, const nk::WavelengthGrid& grid) {
  const double air_mass = 1 / (std::cos(ts) + 0.15 * std::pow(93.885 - ts / kDeg, -1.253));
  const double beta = 0.04608 * T - 0.04586;
  std::vector<double> above, below;
  for (int i = 0; i < grid.size(); ++i) {
    const double um = grid.at(i) / 1000, p = planck(grid.at(i), 5778);
    above.push_back(p);
    below.push_back(p * std::exp(-air_mass * (0.008735 * std::pow(um, -4.08) + beta * std::pow(um, -1.3))));
  }
  nk::Vec3 sun_xyz = spectrum_to_xyz(below, observer);
  const double to_klx = 128 / spectrum_to_xyz(above, observer)[1];
  for (double& v : sun_xyz) v *= to_klx;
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

LatLongImage make_sky(const SkySettings& s, const nk::Observer& observer, const nk::WavelengthGrid& grid,
                      SkyInfo* info) {
  check_sky(s);
  const double T = s.turbidity, ts = (90 - s.sun_elevation_deg) * kDeg;
  const PreethamSky sky(T, ts, direction(s.sun_azimuth_deg * kDeg, s.sun_elevation_deg * kDeg));
  const V3 sun_normal = sun_normal_illuminance(T, ts, observer, grid);  // klx at normal incidence, per channel

  LatLongImage sky_img{s.width, s.height, std::vector<float>(static_cast<size_t>(s.width) * s.height * 3, 0.0f)};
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
  LatLongImage img{s.width, s.height, std::vector<float>(sky_img.rgb.size())};
  const V3 ground = e * static_cast<float>(s.ground_albedo / kPiD * scale);
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i)
      put(img, i, j, j < half ? (get(sky_img, i, j) + get(sun_img, i, j)) * static_cast<float>(scale) : ground);
  if (info) *info = {1 / scale, luminance(e_sun), luminance(e_sky), sun_radiance * static_cast<float>(scale)};
  return img;
}

}  // namespace nkr
