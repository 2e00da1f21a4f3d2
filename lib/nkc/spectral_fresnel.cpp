#include "spectral_fresnel.h"

#include <algorithm>
#include <optional>

#include "catalog.h"
#include "data_path.h"
#include "dataset.h"
#include "film_lut.h"
#include "lut.h"

namespace nk {

struct SpectralFresnelData {
  std::vector<FresnelMedium> media;
  Colorimetry colorimetry;
  std::optional<FilmSpectrum> film;
};

std::array<double, 3> SpectralFresnel::rgb(double cos_theta) const {
  return spectral_rgb(data_->media, data_->colorimetry, std::clamp(cos_theta, 0.0, 1.0));
}

std::array<double, 3> SpectralFresnel::film_rgb(double cos_theta, double film_nm) const {
  if (!data_->film) return rgb(cos_theta);
  return nk::film_rgb(*data_->film, data_->colorimetry, std::clamp(cos_theta, 0.0, 1.0), film_nm);
}

std::array<double, 3> SpectralFresnel::walk_rgb(const float* cos_h, int bounces, double film_nm) const {
  const Colorimetry& c = data_->colorimetry;
  const FilmSpectrum* f = film_nm >= 0 && data_->film ? &*data_->film : nullptr;
  Vec3 xyz{0, 0, 0};
  for (size_t l = 0; l < data_->media.size(); ++l) {
    double t = 1;
    for (int b = 0; b < bounces; ++b) {
      const double mu = std::clamp(static_cast<double>(cos_h[b]), 0.0, 1.0);
      t *= f ? reflectance_at(film_angle_terms(f->n0, f->film[l], f->substrate[l], f->lambda_nm[l], mu), film_nm)
             : data_->media[l].reflectance(mu);
    }
    xyz[0] += t * c.weights.x[l], xyz[1] += t * c.weights.y[l], xyz[2] += t * c.weights.z[l];
  }
  return mul(c.xyz_to_rgb, xyz);
}

Recipe recipe_of(const nklut::Metadata& m, const std::string& catalog, const std::string& cie_catalog) {
  Recipe r;
  r.angles = m.size;
  r.param = m.param;
  r.grid = {m.grid_start_nm, m.grid_end_nm, m.grid_step_nm};
  r.interpolation = interpolation_from_string(m.interpolation);
  r.extrapolation = extrapolation_from_string(m.extrapolation);
  r.observer = m.observer;
  r.illuminant = m.illuminant;
  r.space = m.color_space;
  r.ambient_ior = m.ambient_ior;
  r.catalog = catalog;
  r.cie_catalog = cie_catalog;
  validate(r);
  return r;
}

Resampled resample_dataset(const Recipe& r, const std::string& dataset, const std::vector<std::string>& roots) {
  return resample(load_dataset(resolve_catalog_file(r.catalog, dataset, roots)), r.grid, r.interpolation,
                  r.extrapolation);
}

SpectralFresnel spectral_fresnel(const Recipe& r, const std::string& dataset, const std::vector<std::string>& roots,
                                 const std::string& film_dataset) {
  Colorimetry c = load_colorimetry(r.cie_catalog, roots, r.grid, r.illuminant, color_space(r.space));
  if (c.observer.name != r.observer)
    throw std::runtime_error(r.cie_catalog + ": observer is '" + c.observer.name + "' but the LUT was compiled with '" +
                             r.observer + "'");
  const Resampled nk = resample_dataset(r, dataset, roots);
  std::optional<FilmSpectrum> film;
  if (!film_dataset.empty()) film = film_spectrum(nk, resample_dataset(r, film_dataset, roots), r.grid, r.ambient_ior);
  SpectralFresnel f;
  f.data_ = std::make_shared<const SpectralFresnelData>(
      SpectralFresnelData{media_on_grid(nk, r.ambient_ior), std::move(c), std::move(film)});
  return f;
}

}  // namespace nk
