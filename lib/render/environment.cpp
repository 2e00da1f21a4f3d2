#include "environment.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "image_io.h"
#include "input_error.h"

namespace nkr {

Distribution1D::Distribution1D(std::vector<float> f) : f_(std::move(f)), cdf_(f_.size() + 1, 0.0) {
  if (f_.empty()) throw std::invalid_argument("Distribution1D: no bins");
  const double n = static_cast<double>(f_.size());
  for (size_t i = 0; i < f_.size(); ++i) {
    if (!(f_[i] > 0)) f_[i] = 0;  // negative and NaN weigh nothing
    cdf_[i + 1] = cdf_[i] + f_[i] / n;
  }
  integral_ = cdf_.back();
  for (size_t i = 1; i <= f_.size(); ++i) cdf_[i] = integral_ > 0 ? cdf_[i] / integral_ : i / n;  // all zero: uniform
  cdf_.back() = 1;
}

float Distribution1D::sample(float u, float& pdf, int& bin) const {
  // The last bin whose cdf is ≤ u; bins of zero weight have equal cdf ends and are never chosen.
  const int n = size();
  bin = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), static_cast<double>(u)) - cdf_.begin()) - 1;
  bin = std::clamp(bin, 0, n - 1);
  const double width = cdf_[bin + 1] - cdf_[bin];
  const double du = width > 0 ? (u - cdf_[bin]) / width : 0.5;
  pdf = this->pdf(bin);
  const float x = static_cast<float>((bin + std::clamp(du, 0.0, 1.0)) / n);
  return std::min(x, std::nextafter(1.0f, 0.0f));
}

namespace {
std::vector<Distribution1D> make_rows(const std::vector<float>& f, int width, int height) {
  if (width <= 0 || height <= 0 || f.size() != static_cast<size_t>(width) * height)
    throw std::invalid_argument("Distribution2D: size mismatch");
  std::vector<Distribution1D> rows;
  rows.reserve(height);
  for (int j = 0; j < height; ++j)
    rows.emplace_back(
        std::vector<float>(f.begin() + static_cast<size_t>(j) * width, f.begin() + static_cast<size_t>(j + 1) * width));
  return rows;
}
std::vector<float> row_integrals(const std::vector<Distribution1D>& rows) {
  std::vector<float> m;
  for (const auto& r : rows) m.push_back(static_cast<float>(r.integral()));
  return m;
}
}  // namespace

Distribution2D::Distribution2D(const std::vector<float>& f, int width, int height)
    : rows_(make_rows(f, width, height)), marginal_(row_integrals(rows_)) {}

P2 Distribution2D::sample(P2 u, float& pdf, int& column, int& row) const {
  float pdf_v, pdf_u;
  const float v = marginal_.sample(u.y, pdf_v, row);
  const float x = rows_[row].sample(u.x, pdf_u, column);
  pdf = pdf_u * pdf_v;
  return {x, v};
}

float Distribution2D::pdf(int column, int row) const { return marginal_.pdf(row) * rows_[row].pdf(column); }

P2 EnvironmentMap::direction_to_uv(V3 d) {
  // θ by atan2 rather than acos(d.y): accurate near the poles, where the density goes as 1 / sin θ.
  const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y), phi = std::atan2(d.x, -d.z);
  return {0.5f + phi / (2 * kPi), theta / kPi};
}

V3 EnvironmentMap::uv_to_direction(P2 uv) {
  const float theta = uv.y * kPi, phi = (uv.x - 0.5f) * 2 * kPi;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

namespace {
// The density's weight of each pixel: its luminance × sin θ at the row's centre (the lat-long map's
// solid angle per pixel is ∝ sin θ, so this is ∝ the pixel's share of the sphere's radiant power).
std::vector<float> sampling_weights(const std::vector<float>& rgb, int width, int height, bool on) {
  std::vector<float> f(static_cast<size_t>(width) * height, 0.0f);
  if (!on) return f;
  for (int j = 0; j < height; ++j) {
    const float s = std::sin((j + 0.5f) * kPi / height);
    for (int i = 0; i < width; ++i) {
      const float* p = &rgb[(static_cast<size_t>(j) * width + i) * 3];
      f[static_cast<size_t>(j) * width + i] = luminance(Color{p[0], p[1], p[2]}) * s;
    }
  }
  return f;
}
std::vector<float> clamped(int width, int height, std::vector<float> rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * height * 3)
    throw std::invalid_argument("EnvironmentMap: expected width × height × 3 values");
  for (float& v : rgb)
    if (!(v > 0) || !std::isfinite(v)) v = 0;  // negative, NaN and infinite: no light
  return rgb;
}
}  // namespace

EnvironmentMap::EnvironmentMap(int width, int height, std::vector<float> rgb, float rotation_deg, float intensity)
    : width_(width),
      height_(height),
      rgb_(clamped(width, height, std::move(rgb))),
      cos_rot_(std::cos(rotation_deg * kPi / 180)),
      sin_rot_(std::sin(rotation_deg * kPi / 180)),
      intensity_(std::max(0.0f, intensity)),
      distribution_(sampling_weights(rgb_, width_, height_, intensity_ > 0), width_, height_) {}

// R_y(α): x' = x cos α + z sin α, z' = −x sin α + z cos α (right-handed about +y).
V3 EnvironmentMap::to_world(V3 d) const {
  return {d.x * cos_rot_ + d.z * sin_rot_, d.y, -d.x * sin_rot_ + d.z * cos_rot_};
}
V3 EnvironmentMap::to_image(V3 d) const {
  return {d.x * cos_rot_ - d.z * sin_rot_, d.y, d.x * sin_rot_ + d.z * cos_rot_};
}

Color EnvironmentMap::texel(int i, int j) const {
  const size_t k = static_cast<size_t>(j) * width_ + i;
  const float* p = &rgb_[k * 3];
  const PathSpectrum* s = path_spectrum();
  if (s && band_values_) return band_lanes(k, *s) * intensity_;
  return (s && !spectra_.empty() ? s->lanes(spectra_[k]) : Color{p[0], p[1], p[2]}) * intensity_;
}

Color EnvironmentMap::band_lanes(size_t k, const PathSpectrum& p) const {
  const int nb = static_cast<int>(bands_nm_.size());
  const float* v = band_values_->data() + k * nb;
  const float first = bands_nm_.front(), step = (bands_nm_.back() - first) / (nb - 1);
  float out[4];
  for (int i = 0; i < 4; ++i) {
    const float t = std::clamp((p.nm[i] - first) / step, 0.0f, static_cast<float>(nb - 1));
    const int b = std::min(static_cast<int>(t), nb - 2);
    out[i] = (v[b] + (t - b) * (v[b + 1] - v[b])) * band_scale_;
  }
  return {out[0], out[1], out[2], out[3]};
}

void EnvironmentMap::set_spectra(std::vector<float> bands_nm, std::vector<float> values) {
  if (bands_nm.size() < 2 || values.size() != bands_nm.size() * width_ * height_)
    throw std::invalid_argument("EnvironmentMap: expected at least two bands and width × height × bands values");
  bands_nm_ = std::move(bands_nm);
  band_values_ = std::make_shared<const std::vector<float>>(std::move(values));
}

namespace {
int cell(float x, int n) { return std::clamp(static_cast<int>(x * n), 0, n - 1); }
}  // namespace

Color EnvironmentMap::eval(V3 d) const {
  const P2 uv = direction_to_uv(to_image(d));
  return texel(cell(uv.x, width_), cell(uv.y, height_));
}

bool EnvironmentMap::sample(P2 u, V3& wi, Color& le, float& pdf) const {
  if (!emits()) return false;
  float pdf_uv;
  int i, j;
  const P2 uv = distribution_.sample(u, pdf_uv, i, j);
  const float sin_theta = std::sin(uv.y * kPi);
  if (!(pdf_uv > 0) || !(sin_theta > 0)) return false;
  wi = to_world(uv_to_direction(uv));
  le = texel(i, j);
  pdf = pdf_uv / (2 * kPi * kPi * sin_theta);  // du dv = dω / (2π² sin θ)
  return std::isfinite(pdf);
}

float EnvironmentMap::pdf(V3 d) const {
  if (!emits()) return 0;
  const V3 local = to_image(d);
  const P2 uv = direction_to_uv(local);
  const float sin_theta = std::sqrt(local.x * local.x + local.z * local.z) / length(local);
  if (!(sin_theta > 0)) return 0;
  return distribution_.pdf(cell(uv.x, width_), cell(uv.y, height_)) / (2 * kPi * kPi * sin_theta);
}

namespace {

// The wavelength of an emissive channel "S0.<λ>nm" (Fichet et al. 2021: the decimal separator a comma), or
// −1 when the channel is not one; throws naming a channel that starts so but does not parse.
double emissive_wavelength(const std::string& path, const std::string& name) {
  if (name.rfind("S0.", 0) != 0) return -1;
  std::string number = name.substr(3);
  const bool nm = number.size() > 2 && number.compare(number.size() - 2, 2, "nm") == 0;
  if (nm) number.resize(number.size() - 2);
  std::replace(number.begin(), number.end(), ',', '.');
  size_t used = 0;
  double v = -1;
  try {
    v = std::stod(number, &used);
  } catch (const std::exception&) {
  }
  if (!nm || used != number.size() || !(v > 0) || !std::isfinite(v))
    throw nk::InputError(
        path, 0,
        "spectral channel '" + name + "': expected S0.<wavelength>nm with a decimal comma, e.g. S0.550,000000nm");
  return v;
}

struct Band {
  double nm;
  std::string channel;
};

// The file's emissive bands by wavelength, checked: distinct, uniformly spaced, covering 360-830 nm.
std::vector<Band> emissive_bands(const std::string& path, const Imf::Header& h) {
  std::vector<Band> bands;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    const double nm = emissive_wavelength(path, it.name());
    if (nm > 0) bands.push_back({nm, it.name()});
  }
  if (bands.empty()) return bands;
  std::sort(bands.begin(), bands.end(), [](const Band& a, const Band& b) { return a.nm < b.nm; });
  if (bands.size() < 2)
    throw nk::InputError(path, 0,
                         "spectral channel '" + bands[0].channel + "' is alone: expected bands over 360-830 nm");
  for (size_t i = 1; i < bands.size(); ++i)
    if (!(bands[i].nm > bands[i - 1].nm))
      throw nk::InputError(path, 0,
                           "spectral channels '" + bands[i - 1].channel + "' and '" + bands[i].channel +
                               "' have the same wavelength: expected strictly increasing wavelengths");
  const double step = bands[1].nm - bands[0].nm;
  for (size_t i = 2; i < bands.size(); ++i)
    if (std::abs(bands[i].nm - bands[i - 1].nm - step) > 1e-3 * step)
      throw nk::InputError(path, 0,
                           "spectral channel '" + bands[i].channel + "' is " +
                               std::to_string(bands[i].nm - bands[i - 1].nm) + " nm after '" + bands[i - 1].channel +
                               "', the first bands " + std::to_string(step) +
                               " nm apart: expected uniformly spaced bands (is one missing?)");
  if (bands.front().nm > 360 || bands.back().nm < 830)
    throw nk::InputError(path, 0,
                         "spectral channels from '" + bands.front().channel + "' to '" + bands.back().channel +
                             "': expected bands covering 360-830 nm, the wavelengths spectral transport samples");
  return bands;
}

// Reads the emissive bands into `map` (none: the map stays RGB-only).
void read_spectra(const std::string& path, EnvironmentMap& map) {
  std::vector<Band> bands;
  std::vector<float> values;
  const int w = map.width(), h = map.height();
  try {
    Imf::InputFile file(path.c_str());
    bands = emissive_bands(path, file.header());
    if (bands.empty()) return;
    const size_t nb = bands.size(), px = nb * sizeof(float);
    values.assign(static_cast<size_t>(w) * h * nb, 0.0f);
    const auto box = file.header().dataWindow();
    Imf::FrameBuffer fb;
    for (size_t b = 0; b < nb; ++b)
      fb.insert(bands[b].channel, Imf::Slice::Make(Imf::FLOAT, values.data() + b, box, px, px * w));
    file.setFrameBuffer(fb);
    file.readPixels(box.min.y, box.max.y);
  } catch (const nk::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw nk::InputError(path, 0, std::string("cannot read the spectral channels: ") + e.what());
  }
  const size_t nb = bands.size();
  for (size_t i = 0; i < values.size(); ++i)
    if (!(values[i] >= 0) || !std::isfinite(values[i])) {
      const size_t px = i / nb;
      throw nk::InputError(path, 0,
                           "spectral channel '" + bands[i % nb].channel + "' at row " + std::to_string(px / w) +
                               ", column " + std::to_string(px % w) + " has " + std::to_string(values[i]) +
                               ": expected finite, non-negative radiance");
    }
  std::vector<float> nm;
  for (const Band& b : bands) nm.push_back(static_cast<float>(b.nm));
  map.set_spectra(std::move(nm), std::move(values));
}

}  // namespace

EnvironmentMap load_environment_map(const std::string& path, float rotation_deg, float intensity,
                                    EnvSpectra spectra) {
  int width = 0, height = 0;
  std::vector<float> rgb = nk::read_exr_rgb(path, width, height);
  for (size_t i = 0; i < rgb.size(); ++i)  // radiance: a NaN, an infinity or a negative value is a broken map
    if (!(rgb[i] >= 0) || !std::isfinite(rgb[i])) {
      const size_t px = i / 3;
      throw nk::InputError(path, 0,
                           "texel at row " + std::to_string(px / width) + ", column " + std::to_string(px % width) +
                               " has " + "RGB"[i % 3] + " = " + std::to_string(rgb[i]) +
                               ": expected finite, non-negative radiance");
    }
  EnvironmentMap map(width, height, std::move(rgb), rotation_deg, intensity);
  if (spectra == EnvSpectra::read)
    read_spectra(path, map);
  else
    map.defer_spectra(path);
  return map;
}

void read_environment_spectra(EnvironmentMap& map) {
  if (map.deferred_spectra().empty()) return;
  read_spectra(map.deferred_spectra(), map);
  map.defer_spectra({});
}

}  // namespace nkr
