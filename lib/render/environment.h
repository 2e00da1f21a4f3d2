// Environment light from an equirectangular (latitude-longitude) RGB image, importance-sampled by its
// luminance with a 2D piecewise-constant distribution (marginal over rows, conditional per row; the model is
// pbrt-v4's PiecewiseConstant2D, util/sampling.h), so next-event estimation can draw it like any other light.
//
// Mapping, for a world direction d (unit; +y is up, as the scenes' cameras are set up):
//   θ = acos(d.y) ∈ [0, π]      0 straight up, π straight down;   v = θ / π      (row 0, the top, is up)
//   φ = atan2(d.x, −d.z) ∈ (−π, π]  0 towards −z, +π/2 towards +x;  u = ½ + φ / 2π
// So the image centre (u, v) = (½, ½) is the horizon towards −z: what a camera at +z looking at the origin
// (every scene here) sees behind the objects. u grows to the right as that camera sees it (towards +x);
// the left and right edges are +z, behind the camera. Pixel (i, j) covers u ∈ [i/W, (i+1)/W),
// v ∈ [j/H, (j+1)/H). Inverse: d = (sin θ sin φ, cos θ, −sin θ cos φ).
// rotation_deg turns the environment about +y, counter-clockwise seen from above (right-handed): what the
// image shows in direction d appears in direction R_y(rotation) d; 90° moves the image centre from −z to −x.
// Radiance in a direction is its pixel's value × intensity, constant over the pixel (no filtering): exactly
// the function the distribution is built from. Values are taken to be in the scene's working RGB space (the
// metals' space, sRGB unless the LUTs say otherwise); negative and non-finite values count as 0.
// A map may also carry each texel's spectrum (nkenv writes them, environment_generators.h): spectral transport
// then takes a texel's radiance at a lane's wavelength from its bands, RGB transport never looks at them.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "color.h"
#include "lanes.h"
#include "sampler.h"
#include "vecmath.h"

namespace nkr {

// A piecewise-constant density on [0, 1) with `size` equal bins, proportional to f (f ≥ 0).
class Distribution1D {
 public:
  explicit Distribution1D(std::vector<float> f);
  // x ∈ [0, 1) with density pdf(x); `bin` is the bin it fell in.
  float sample(float u, float& pdf, int& bin) const;
  float pdf(int bin) const { return integral_ > 0 ? static_cast<float>(f_[bin] / integral_) : 1.0f; }
  double integral() const { return integral_; }  // ∫ f = Σ f / size
  int size() const { return static_cast<int>(f_.size()); }

 private:
  std::vector<float> f_;
  std::vector<double> cdf_;  // size + 1 entries, cdf_[0] = 0, cdf_[size] = 1
  double integral_ = 0;
};

// A piecewise-constant density on [0, 1)² with width × height cells, proportional to f (row-major, f ≥ 0):
// v from the marginal over rows, then u from that row's conditional. pdf(u, v) = f(u, v) / ∫∫ f.
class Distribution2D {
 public:
  Distribution2D(const std::vector<float>& f, int width, int height);
  P2 sample(P2 u, float& pdf, int& column, int& row) const;
  float pdf(int column, int row) const;
  double integral() const { return marginal_.integral(); }

 private:
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

class EnvironmentMap {
 public:
  // rgb: width × height × 3 floats, row-major, row 0 at the top.
  EnvironmentMap(int width, int height, std::vector<float> rgb, float rotation_deg = 0, float intensity = 1);

  Color eval(V3 d) const;  // radiance arriving from direction d (pointing away from the scene, into the sky)
  // A direction drawn ∝ luminance × sin θ per pixel; pdf per unit solid angle, p(u, v) / (2π² sin θ).
  bool sample(P2 u, V3& wi, Color& le, float& pdf) const;
  float pdf(V3 d) const;  // the density sample() has for d, per unit solid angle
  bool emits() const { return distribution_.integral() > 0; }
  // ∫ luminance(L(ω)) dω over the sphere: the map's power through a unit area perpendicular to any direction
  // (∫∫ f du dv of the sampling weights, f ∝ luminance sin θ, times dω / (du dv sin θ) = 2π²).
  double radiance_integral() const { return 2 * kPi * kPi * distribution_.integral() * intensity_; }

  // The mapping above, exposed for tests and for the generator (directions in the image's own frame,
  // before rotation).
  static P2 direction_to_uv(V3 d);
  static V3 uv_to_direction(P2 uv);
  // Spectral transport: a spectrum per texel, made by `emitter` from its RGB (lanes.h).
  template <typename Emitter>
  void fit_spectra(Emitter&& emitter) {
    spectra_.resize(static_cast<size_t>(width_) * height_);
    for (size_t k = 0; k < spectra_.size(); ++k)
      spectra_[k] = emitter(Color{rgb_[k * 3], rgb_[k * 3 + 1], rgb_[k * 3 + 2]});
  }
  // Each texel's spectral radiance on bands_nm (uniformly spaced, increasing; width × height × bands values,
  // texel-major) in environment_generators.h's unit. In spectral transport a texel's radiance at λ is the
  // bands' linear interpolation (held beyond the first and last) × band_scale, instead of its RGB's uplift;
  // sampling stays on the RGB luminance (it is only a density). band_scale = ∫ S ȳ dλ / ∫ ȳ dλ of the film
  // (SpectralTransport::band_scale): what makes a spectrum of XYZ = sRGB (1, 1, 1) render as the RGB (1, 1, 1)
  // emitter, the illuminant S, does.
  void set_spectra(std::vector<float> bands_nm, std::vector<float> values);
  void set_band_scale(float s) { band_scale_ = s; }
  bool has_spectra() const { return band_values_ != nullptr; }
  // The EXR a map was read from without its spectral channels (load_environment_map's EnvSpectra::later),
  // which read_environment_spectra reads when spectral transport needs them; empty otherwise.
  const std::string& deferred_spectra() const { return deferred_spectra_; }
  void defer_spectra(std::string path) { deferred_spectra_ = std::move(path); }
  const std::vector<float>& bands_nm() const { return bands_nm_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  std::vector<float> rgb_;
  std::vector<RgbSpectrum> spectra_;  // empty in RGB transport
  std::vector<float> bands_nm_;
  std::shared_ptr<const std::vector<float>> band_values_;  // shared: the spectral copy of the map keeps them
  float band_scale_ = 1;
  std::string deferred_spectra_;
  Color band_lanes(size_t texel, const PathSpectrum& p) const;
  float cos_rot_, sin_rot_, intensity_;
  Distribution2D distribution_;
  V3 to_image(V3 d) const;  // world → the image's frame: R_y(−rotation)
  V3 to_world(V3 d) const;  // R_y(rotation)
  Color texel(int i, int j) const;
};

// Rec. 709 / sRGB luminance weights: the sampling density's weight of a pixel (only the variance depends on
// them, never the mean).
inline float luminance(V3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// Reads an RGB OpenEXR lat-long map (nk::read_exr_rgb); throws naming the file, and for a texel that is NaN,
// infinite or negative, its row and column (the constructor, for generated maps, clamps those to zero).
// Emissive spectral channels in the layout of Fichet et al. 2021 ("S0.550,000000nm"; other Stokes components
// and reflective channels are ignored) are read too: they must parse, have distinct, uniformly spaced
// wavelengths covering 360-830 nm (a gap is a missing band) and finite, non-negative values, or the error names
// the file and the channel.
// EnvSpectra::later skips the spectral channels (RGB transport never reads them, and a 1024 × 512 map's 48
// bands are 100 MB) and leaves the path for read_environment_spectra, which spectral transport calls.
enum class EnvSpectra { read, later };
EnvironmentMap load_environment_map(const std::string& path, float rotation_deg, float intensity,
                                    EnvSpectra spectra = EnvSpectra::read);
void read_environment_spectra(EnvironmentMap& map);

}  // namespace nkr
