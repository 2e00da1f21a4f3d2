// Environments the project makes itself (there is no HDRI to download): a photographer's studio (soft
// boxes of given colour temperature over a dim gradient) and a clear sky with a sun (Preetham, Shirley &
// Smits 1999). Lat-long images in environment.h's mapping, linear sRGB (Rec. 709 primaries, D65 white).
// Directions are given as azimuth (degrees, φ of environment.h: 0 towards −z, the image centre, 90 towards
// +x) and elevation (degrees above the horizon, 90 − θ).
// Beside the RGB, each texel's emitted spectrum on a few bands (issue #23: spectral transport renders the
// soft boxes' and the sky's own spectra, not an uplift of their RGB). Unit: an equal-energy spectrum of value
// 1 has luminance 1, XYZ = ∫ L(λ) (x̄, ȳ, z̄)(λ) dλ / ∫ ȳ dλ, the RGB channels being that XYZ in linear sRGB:
// the two agree up to the bands' linear interpolation (environment_spectral_test measures it).
#pragma once
#include <ImfHeader.h>

#include <array>
#include <string>
#include <vector>

#include "cie.h"
#include "color_space.h"
#include "vecmath.h"

namespace nkr {

struct LatLongImage {
  int width = 0, height = 0;
  std::vector<float> rgb;       // row-major, row 0 at the top (straight up)
  std::vector<float> bands_nm;  // the spectral bands' wavelengths, increasing; empty: RGB only
  std::vector<float> spectral;  // width × height × bands, texel-major, the unit above
};

// Bands every step_nm from 360 nm until 830 nm is covered (step 0: none, an RGB-only map). The default, 10 nm:
// both spectra are smooth (environment_spectral_test's band error).
std::vector<float> spectral_bands(float step_nm);
constexpr float kDefaultBandStepNm = 10;

// The CIE daylight components S0, S1, S2 (CIE 015:2018, Table 6; 10 nm from 300 to 830 nm), linearly
// interpolated, at nm; clamped to the table's ends.
std::array<double, 3> daylight_components(double nm);
// The spectrum a S0 + b S1 + c S2 whose XYZ through the observer (the unit above) is exactly xyz: how
// Preetham et al. 1999 (section 3.2) give their sky a spectrum, solved here for all three of XYZ at once.
// Used for the sky and for the studio's neutral gradient (sRGB white: a D65-like daylight).
std::array<double, 3> daylight_fit(const nk::Vec3& xyz, const nk::Observer& observer, const nk::WavelengthGrid& grid);

// Writes the map as OpenEXR: R, G, B in float (as nkenv always wrote them), and when it has bands their
// spectra as emissive channels "S0.550,000000nm" in the layout of Fichet, Pacanowski & Wilkie, "An OpenEXR
// Layout for Spectral Images" (JCGT 10(3), 2021), with its spectralLayoutVersion and emissiveUnits attributes;
// `half_spectral` stores them in half (a third of float's size; environment_spectral_test measures the error).
void write_lat_long_exr(const std::string& path, Imf::Header header, const LatLongImage& img,
                        bool half_spectral = true);

// The CIE 1931 observer approximated by Wyman, Sloan & Shirley 2013's multi-lobe Gaussian fit (JCGT 2(2),
// "Simple analytic approximations to the CIE XYZ colour matching functions"): what nkenv uses when the
// tabulated observer of the colorimetry catalog is not found.
nk::Observer analytic_observer(const nk::WavelengthGrid& grid);

// Planck's law at `kelvin` through the observer, XYZ → linear sRGB by the plain matrix (no white balance:
// 6504 K comes out near white, 3200 K orange), scaled to luminance Y = 1; negative channels clamped to 0.
V3 blackbody_srgb(double kelvin, const nk::Observer& observer, const nk::WavelengthGrid& grid);

// A rectangle in (azimuth, elevation), its edges feathered; luminance in the map's units.
struct SoftBox {
  float azimuth_deg, elevation_deg, width_deg, height_deg, kelvin, luminance;
};
// Key (front right, 5600 K), fill (front left, 6500 K), a top strip (4800 K) and a warm rim strip
// behind the objects (3200 K), for a camera at +z looking at the origin.
std::vector<SoftBox> default_soft_boxes();

struct StudioSettings {
  int width = 1024, height = 512;
  std::vector<SoftBox> boxes = default_soft_boxes();
  float zenith = 0.05f, horizon = 0.015f, nadir = 0.005f;  // a neutral grey gradient, linear in elevation
  float feather_deg = 2;                                   // each box edge ramps up over this width (smoothstep)
  std::vector<float> bands_nm = spectral_bands(kDefaultBandStepNm);  // empty: no spectra
};
// Each pixel is the mean of 4 × 4 samples inside it (anti-aliased box edges). Spectra: each box's Planck
// spectrum at its luminance, the gradient daylight_fit's sRGB white.
LatLongImage make_studio(const StudioSettings& s, const nk::Observer& observer, const nk::WavelengthGrid& grid);

struct SkySettings {
  int width = 1024, height = 512;
  float turbidity = 3;  // Preetham's T, 2 (very clear) to 6 (hazy); the fit holds for 2-6
  float sun_elevation_deg = 35, sun_azimuth_deg = 135;
  float sun_radius_deg = 0.5f;  // the real sun is 0.2666°; larger softens shadows at the same irradiance
  float ground_albedo = 0.2f;   // below the horizon: a grey Lambertian ground lit by this sky and sun
  std::vector<float> bands_nm = spectral_bands(kDefaultBandStepNm);  // empty: no spectra
};
struct SkyInfo {
  double kcd_per_unit = 0;                                  // the map's unit in kcd/m² (Preetham's luminance unit)
  double sun_illuminance_klx = 0, sky_illuminance_klx = 0;  // on a horizontal plane, before normalising
  V3 sun_rgb;                                               // the sun disk's radiance in the map
};
// The sky: Preetham's Perez distributions of Y, x, y and zenith values for turbidity T (their Appendix A.2),
// xyY → XYZ → linear sRGB. The sun: a disk of sun_radius_deg whose illuminance at normal incidence is the
// extraterrestrial 128 klx through Preetham's Rayleigh and Ångström aerosol transmittances (their
// Appendix A.2, ozone, water and mixed-gas absorption left out) at Kasten's relative air mass, with the
// spectrum of a 5778 K blackbody. Normalised so that the horizontal illuminance (sky + sun) is π: a white
// Lambertian plane facing up has radiance 1. Deterministic: pixels are means of fixed sub-samples.
// Spectra: the sky texel's daylight_fit to its XYZ, the sun's attenuated 5778 K Planck spectrum, the ground
// the albedo / π times the spectral irradiance.
LatLongImage make_sky(const SkySettings& s, const nk::Observer& observer, const nk::WavelengthGrid& grid,
                      SkyInfo* info = nullptr);

// ∫ over the upper hemisphere of the map's radiance × cos θ: the irradiance of a plane facing up, per
// channel, exact for the piecewise-constant map (each row's ∫ cos θ dω in closed form).
V3 horizontal_irradiance(const LatLongImage& img);
// The same per spectral band.
std::vector<double> horizontal_spectral_irradiance(const LatLongImage& img);

}  // namespace nkr
