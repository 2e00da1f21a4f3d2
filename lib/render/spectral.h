// Spectral transport (issue #23, `nkrender --transport spectral`): each camera path carries four
// wavelengths (Wilkie et al. 2014's hero wavelength: one from the sampler's Dim::wavelength, the other three
// rotated from it by a quarter of the range), drawn by the visible response as pbrt-v4's
// SampleVisibleWavelengths does. The colours transport makes are taken at those wavelengths (lanes.h:
// carried): conductors from their dataset's n, k, diffuse albedos and emitters from sigmoid-polynomial
// spectra (Jakob & Hanika 2019) fitted here by Gauss-Newton to each RGB value of the scene. The film turns the
// four lanes into XYZ with the LUTs' own observer and into their RGB space with their colorimetry (Bradford
// from the illuminant's white to the space's), normalised so that a white reflector under RGB (1, 1, 1)
// emission, which is the illuminant's spectrum, is (1, 1, 1): the same colours as RGB transport wherever
// one bounce is all there is.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "colorimetry.h"
#include "dispersion.h"
#include "enum_names.h"
#include "fresnel.h"
#include "lanes.h"

namespace nk {
struct FilmSpectrum;
}

namespace nkr {

struct Scene;
struct MetalLibrary;

enum class Transport { rgb, spectral };
const nk::EnumNames<Transport>& transport_names();  // rgb, spectral

// pbrt-v4 (util/spectrum.h, SampleVisibleWavelengths): λ over [360, 830] nm with density
// ∝ 1 / cosh²(0.0072 (λ − 538)).
float sample_visible_wavelength(float u);
float visible_wavelength_pdf(float nm);

class SpectralTransport {
 public:
  // The colorimetry of the metals' LUTs (their recipe's observer, illuminant and space) and every metal's
  // n, k on the recipe's grid, from the datasets (found as --fresnel spectral finds them).
  SpectralTransport(const MetalLibrary& metals, const std::string& data_dir);
  ~SpectralTransport();

  // The wavelengths of a path whose hero comes from u ∈ [0, 1).
  PathSpectrum path(float u) const;
  // The film: four lanes of radiance at p's wavelengths as an RGB estimate.
  Color to_rgb(Color lanes, const PathSpectrum& p) const;

  // A smooth reflectance spectrum in (0, 1) whose colour under the illuminant is rgb (each in [0, 1]).
  RgbSpectrum reflectance(Color rgb) const;
  // An emitter whose colour is rgb: scale · reflectance(rgb / scale) · illuminant, scale = 2 max(rgb).
  RgbSpectrum emitter(Color rgb) const;
  // The colour of a spectrum: under the illuminant for a reflectance, as emitted for an emitter.
  Color rgb_of(const RgbSpectrum& s) const;

  // Conductor `metal` (an index into the library's LUTs) at the path's wavelengths: its reflectance at cos θ
  // (under a film film_nm thick when coated and film_nm ≥ 0), the product along a microsurface walk, and
  // Kulla & Conty's F_ms from its per-wavelength F_avg.
  Color fresnel(int metal, float cos_theta, float film_nm, const PathSpectrum& p) const;
  Color walk(int metal, const float* cos_h, int bounces, float film_nm, const PathSpectrum& p) const;
  Color fms(int metal, float e_avg, const PathSpectrum& p) const;
  // The bare metal's reflectance at one wavelength (tests integrate it independently of the film).
  double reflectance_at(int metal, double nm, double cos_theta) const;

  // Dispersive dielectric `dielectric` (Material::dispersion, an index into Scene::dielectrics) at nm.
  float dielectric_ior(int dielectric, float nm) const;

  const nk::Colorimetry& colorimetry() const { return c_; }
  // What a spectral environment texel (environment_generators.h's unit: XYZ = ∫ L x̄ȳz̄ dλ / ∫ ȳ dλ) is
  // multiplied by in the lanes so the film (÷ ∫ S ȳ dλ) gives its XYZ: ∫ S ȳ dλ / ∫ ȳ dλ.
  double band_scale() const { return band_scale_; }

 private:
  struct Metal {
    std::vector<nk::FresnelMedium> media;          // on the grid
    std::shared_ptr<const nk::FilmSpectrum> film;  // coated metals
    std::vector<double> f_avg;                     // 2 ∫ F μ dμ per grid wavelength
  };
  nk::Colorimetry c_;
  nk::WavelengthGrid grid_;
  std::vector<Metal> metals_;
  double y_norm_ = 1;                       // ∫ S ȳ dλ: the film's normalisation (the white reflector's Y = 1)
  double band_scale_ = 1;
  std::vector<DielectricIor> dielectrics_;  // the scene's (enable_spectral_transport copies them)
  friend void enable_spectral_transport(Scene& s, const std::string& data_dir);
  float lane_reflectance(const Metal& m, float nm, float cos_theta, float film_nm) const;
};

// --transport spectral for a loaded scene: makes the scene's SpectralTransport and fits a spectrum to every
// albedo and emission it has (materials, lights, the uniform environment and each environment-map texel; a
// map with its own spectra keeps them, scaled by band_scale).
// Call it on the finished scene (after collect_lights): a light or material added later has no spectrum.
void enable_spectral_transport(Scene& s, const std::string& data_dir);

}  // namespace nkr
