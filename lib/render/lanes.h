// What a colour is in the current path's lanes (color.h). In spectral transport every camera path carries
// four wavelengths (spectral.h); the few places that make a colour from scene data (a hit's albedo and
// emission, a light, the environment, a conductor's Fresnel) ask `path_spectrum()` for them. It is a
// per-thread context that the tile loop (pixel_integrator.cpp) sets for each pixel sample and vcm for each
// subpath, so integrators keep multiplying Colors without passing wavelengths through every call; null in RGB
// transport, where those places return their RGB value unchanged.
#pragma once
#include <array>
#include <cmath>

#include "color.h"

namespace nkr {

class SpectralTransport;

// A spectrum made from an RGB triple (Jakob & Hanika 2019's sigmoid polynomial):
// s(λ) = scale · sigmoid(c0 x² + c1 x + c2) [· illuminant(λ) for emitters], x = (λ − 360 nm) / 470 nm.
struct RgbSpectrum {
  float c0 = 0, c1 = 0, c2 = 0, scale = 0;
  bool emitter = false;  // times the illuminant: RGB (1, 1, 1) emits the illuminant (pbrt-v4's RGBIlluminantSpectrum)
};

// Jakob & Hanika 2019, eq. 3: a sigmoid bounded in (0, 1) without exp; ±∞ (the greys 0 and 1) at its limits.
inline float sigmoid(float t) { return std::isinf(t) ? (t > 0 ? 1.0f : 0.0f) : 0.5f + t / (2 * std::sqrt(1 + t * t)); }

// A path's four wavelengths and what each lane needs at it, computed once per path (SpectralTransport::path).
struct PathSpectrum {
  const SpectralTransport* transport = nullptr;
  std::array<float, 4> nm{}, pdf{};              // the wavelengths and their sampling densities (per nm)
  std::array<float, 4> x{};                      // (λ − 360) / 470: the sigmoid polynomial's argument
  std::array<float, 4> illuminant{};             // the illuminant's relative power
  std::array<std::array<float, 3>, 4> to_rgb{};  // a lane's contribution to the film's RGB per unit radiance
  bool hero_only = false;                        // terminate_secondary was called

  // pbrt-v4's SampledWavelengths::TerminateSecondary: after a scattering whose direction depends on the
  // wavelength (a dispersive refraction) only the hero (lane 0) goes on. The others' densities become 0 and the
  // hero's is divided by the lane count, so the film takes the whole sample, what its lanes gathered before
  // too, from the hero alone, four times as heavily: each lane's wavelength has the density pdf on its own
  // (spectral.h), so either estimate is unbiased.
  void terminate_secondary() {
    if (hero_only) return;
    hero_only = true;
    pdf[0] /= 4;
    for (float& c : to_rgb[0]) c *= 4;
    for (int i = 1; i < 4; ++i) pdf[i] = 0, to_rgb[i] = {0, 0, 0};
  }

  float value(const RgbSpectrum& s, int i) const {
    const float v = s.scale * sigmoid((s.c0 * x[i] + s.c1) * x[i] + s.c2);
    return s.emitter ? v * illuminant[i] : v;
  }
  Color lanes(const RgbSpectrum& s) const { return {value(s, 0), value(s, 1), value(s, 2), value(s, 3)}; }
};

// The current thread's path, or null (RGB transport): read-only where colours are made, mutable where a
// dispersive refraction terminates its secondary lanes. Every sample (a pixel sample, or one of vcm's
// subpaths: each has its own copy of the iteration's wavelengths) owns its lanes.
extern thread_local PathSpectrum* g_path_spectrum;
inline const PathSpectrum* path_spectrum() { return g_path_spectrum; }
inline PathSpectrum* own_path_spectrum() { return g_path_spectrum; }

// Sets the current path for a scope (a sample); restores the previous one after.
class PathSpectrumScope {
 public:
  explicit PathSpectrumScope(PathSpectrum* p) : previous_(g_path_spectrum) { g_path_spectrum = p; }
  ~PathSpectrumScope() { g_path_spectrum = previous_; }
  PathSpectrumScope(const PathSpectrumScope&) = delete;
  PathSpectrumScope& operator=(const PathSpectrumScope&) = delete;

 private:
  PathSpectrum* previous_;
};

// A sample whose secondary lanes were terminated, read through the film of wavelengths that were not: the
// hero's radiance four times, the others none (terminate_secondary's weights moved onto the lanes).
inline Color hero_lanes(Color l) { return {4 * l.r, 0, 0, 0}; }

// Conductor `metal`'s reflectance at the path's wavelengths (SpectralTransport::fresnel).
Color lane_fresnel(const PathSpectrum& p, int metal, float cos_theta, float film_nm);

// A colour from scene data as the current path carries it: `rgb` in RGB transport, its spectrum `s` at the
// path's wavelengths in spectral transport.
inline Color carried(Color rgb, const RgbSpectrum& s) {
  const PathSpectrum* p = path_spectrum();
  return p ? p->lanes(s) : rgb;
}

}  // namespace nkr
