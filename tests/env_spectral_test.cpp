// nkenv's spectra (issue #23): the soft boxes and the sky carry their own emitted spectrum beside their RGB, in
// the spectral OpenEXR layout of Fichet et al. 2021, and spectral transport renders it. The file against the
// observer, a plane under a blackbody soft box against Planck's law, damaged channel sets, determinism.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "ciede2000.h"
#include "colorimetry.h"
#include "data_path.h"
#include "environment.h"
#include "environment_generators.h"
#include "image_io.h"
#include "input_error.h"
#include "renderer.h"
#include "scene_file.h"
#include "spectral.h"
#include "test_support.h"

namespace nkr {
namespace {

const nk::WavelengthGrid kGrid;  // 360-830 nm every 1 nm

const nk::Observer& observer() {
  static const nk::Observer o = nk::load_colorimetry(std::string(NKC_SOURCE_DIR) + "/cie/catalog.json",
                                                     nk::data_search_path(""), kGrid, "E", nk::color_space("srgb"))
                                    .observer;
  return o;
}

// A spectral EXR as the test reads it itself: RGB and the S0 bands by wavelength.
struct SpectralFile {
  int w = 0, h = 0;
  std::vector<float> rgb, nm, values;  // values texel-major
};
SpectralFile read_file(const std::string& path) {
  SpectralFile f;
  Imf::InputFile in(path.c_str());
  const auto box = in.header().dataWindow();
  f.w = box.max.x - box.min.x + 1, f.h = box.max.y - box.min.y + 1;
  std::vector<std::pair<float, std::string>> bands;
  for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
    std::string n = it.name();
    if (n.rfind("S0.", 0) != 0) continue;
    std::string num = n.substr(3, n.size() - 5);
    std::replace(num.begin(), num.end(), ',', '.');
    bands.push_back({std::stof(num), n});
  }
  std::sort(bands.begin(), bands.end());
  const size_t nb = bands.size();
  f.rgb.resize(static_cast<size_t>(f.w) * f.h * 3), f.values.resize(static_cast<size_t>(f.w) * f.h * nb);
  Imf::FrameBuffer fb;
  for (int c = 0; c < 3; ++c)
    fb.insert(std::string(1, "RGB"[c]),
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(f.rgb.data() + c), 12, 12 * f.w));
  for (size_t b = 0; b < nb; ++b) {
    f.nm.push_back(bands[b].first);
    fb.insert(bands[b].second,
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(f.values.data() + b), nb * 4, nb * 4 * f.w));
  }
  in.setFrameBuffer(fb);
  in.readPixels(box.min.y, box.max.y);
  return f;
}

// The bands linearly interpolated at every 1 nm, through the observer, XYZ / ∫ ȳ, to linear sRGB.
nk::Vec3 texel_rgb(const SpectralFile& f, size_t t) {
  const nk::Observer& o = observer();
  const size_t nb = f.nm.size();
  nk::Vec3 xyz{0, 0, 0};
  double ybar = 0;
  for (int l = 0; l < kGrid.size(); ++l) {
    const double nm = kGrid.at(l);
    size_t b = 0;
    while (b + 2 < nb && f.nm[b + 1] <= nm) ++b;
    const double a = (nm - f.nm[b]) / (f.nm[b + 1] - f.nm[b]);
    const double v = f.values[t * nb + b] + a * (f.values[t * nb + b + 1] - f.values[t * nb + b]);
    xyz[0] += v * o.x[l], xyz[1] += v * o.y[l], xyz[2] += v * o.z[l], ybar += o.y[l];
  }
  for (double& c : xyz) c /= ybar;
  static const nk::Mat3 m = nk::inverse(nk::rgb_to_xyz(nk::color_space("srgb")));
  return nk::mul(m, xyz);
}

// The largest difference between a texel's RGB channels and its spectrum's, relative to its luminance.
double band_error(const SpectralFile& f) {
  double worst = 0;
  for (size_t t = 0; t < static_cast<size_t>(f.w) * f.h; ++t) {
    const float* p = &f.rgb[t * 3];
    const double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    if (!(y > 1e-6)) continue;
    const nk::Vec3 s = texel_rgb(f, t);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(s[c] - p[c]) / y);
  }
  return worst;
}

double file_band_error(const LatLongImage& img, const std::string& path, bool half) {
  write_lat_long_exr(path, Imf::Header(img.width, img.height), img, half);
  LatLongImage rgb_only = img;
  rgb_only.bands_nm.clear(), rgb_only.spectral.clear();
  write_lat_long_exr(path + ".rgb.exr", Imf::Header(img.width, img.height), rgb_only);
  std::printf("  %s %dx%d, %zu bands: %ju bytes (RGB only %ju)\n", half ? "half" : "float", img.width, img.height,
              img.bands_nm.size(), static_cast<uintmax_t>(std::filesystem::file_size(path)),
              static_cast<uintmax_t>(std::filesystem::file_size(path + ".rgb.exr")));
  return band_error(read_file(path));
}

StudioSettings small_studio(float step) {
  StudioSettings st;
  st.width = 128, st.height = 64, st.bands_nm = spectral_bands(step);
  return st;
}
SkySettings small_sky(float step) {
  SkySettings sk;
  sk.width = 128, sk.height = 64, sk.sun_radius_deg = 3, sk.bands_nm = spectral_bands(step);
  return sk;
}

TEST(EnvSpectral, EachTexelsSpectrumThroughTheObserverIsItsRgb) {
  const nk::test::ScratchDir dir("env_spectral_file");
  // The band error of the default bands (10 nm, half): the texel's RGB from its bands' linear interpolation
  // at 1 nm against the RGB channels (Planck and the daylight components at 1 nm), relative to its luminance.
  for (float step : {5.0f, 10.0f, 20.0f})
    for (bool half : {true, false}) {
      const double studio = file_band_error(make_studio(small_studio(step), observer(), kGrid), dir / "s.exr", half);
      const double sky = file_band_error(make_sky(small_sky(step), observer(), kGrid), dir / "k.exr", half);
      std::printf("bands every %g nm, %s: largest |RGB of the spectrum - RGB| / Y: studio %.2e, sky %.2e\n", step,
                  half ? "half" : "float", studio, sky);
      if (step == kDefaultBandStepNm && half) {
        EXPECT_LT(studio, 1e-3);  // measured 4.3e-4 and 6.1e-4
        EXPECT_LT(sky, 1e-3);
      }
      if (step == kDefaultBandStepNm && !half) {
        EXPECT_LT(studio, 3e-4);  // measured 2.2e-4 and 2.2e-4: the bands' interpolation
        EXPECT_LT(sky, 3e-4);
      }
    }
  // The RGB channels are what they were without spectra, to the bit.
  StudioSettings rgb_only = small_studio(0);
  EXPECT_EQ(make_studio(rgb_only, observer(), kGrid).rgb, make_studio(small_studio(10), observer(), kGrid).rgb);
  EXPECT_EQ(make_sky(small_sky(0), observer(), kGrid).rgb, make_sky(small_sky(10), observer(), kGrid).rgb);
}

// Planck's law with its constants (CODATA 2018), per nm: 2hc² / λ⁵ / (exp(hc / λkT) − 1).
double planck_law(double nm, double kelvin) {
  const double h = 6.62607015e-34, c = 299792458, k = 1.380649e-23, l = nm * 1e-9;
  return 2 * h * c * c / std::pow(l, 5) / std::expm1(h * c / (l * k * kelvin));
}

// The renderer's reflectance spectrum of an albedo at nm (its sigmoid polynomial).
double reflectance_at(const RgbSpectrum& s, double nm) {
  const float x = static_cast<float>((nm - 360) / 470);
  return s.scale * sigmoid((s.c0 * x + s.c1) * x + s.c2);
}

struct Closed {
  nk::Vec3 spectral, rgb_times_illuminant;
};
// A white-reflector-normalised film: M ∫ ρ L x̄ȳz̄ / ∫ L ȳ (L Planck's law at luminance 1, what the box is), and
// what the uplift of the box's RGB times the illuminant, M ∫ ρ σ S x̄ȳz̄ / ∫ S ȳ, gives instead.
Closed closed_forms(const SpectralTransport& t, Color albedo, double kelvin, Color box_rgb) {
  const nk::Colorimetry& c = t.colorimetry();
  const RgbSpectrum rho = t.reflectance(albedo), e = t.emitter(box_rgb);
  nk::Vec3 a{0, 0, 0}, b{0, 0, 0};
  double ya = 0, yb = 0;
  for (int l = 0; l < kGrid.size(); ++l) {
    const double nm = kGrid.at(l), r = reflectance_at(rho, nm), p = planck_law(nm, kelvin);
    const double s = c.illuminant.s[l] * reflectance_at(e, nm);
    const double cmf[3] = {c.observer.x[l], c.observer.y[l], c.observer.z[l]};
    for (int i = 0; i < 3; ++i) a[i] += r * p * cmf[i], b[i] += r * s * cmf[i];
    ya += p * cmf[1], yb += c.illuminant.s[l] * cmf[1];
  }
  for (int i = 0; i < 3; ++i) a[i] /= ya, b[i] /= yb;
  return {nk::mul(c.xyz_to_rgb, a), nk::mul(c.xyz_to_rgb, b)};
}

// Mean and standard error of each channel over the image (pixels independent).
void image_mean(const Image& img, nk::Vec3& mean, nk::Vec3& se) {
  const size_t n = img.rgb.size() / 3;
  for (int c = 0; c < 3; ++c) {
    double s = 0, s2 = 0;
    for (size_t p = 0; p < n; ++p) s += img.rgb[p * 3 + c], s2 += img.rgb[p * 3 + c] * img.rgb[p * 3 + c];
    mean[c] = s / n, se[c] = std::sqrt(std::max(0.0, s2 / n - mean[c] * mean[c]) / (n - 1));
  }
}

std::string plane_scene(const std::string& env, Color albedo) {
  char buf[600];
  std::snprintf(buf, sizeof buf, R"({"environment": {"file": "%s"},
    "camera": {"position": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 30},
    "objects": [{"type": "quad", "corner": [-50, 0, 50], "u": [100, 0, 0], "v": [0, 0, -100],
                 "material": {"type": "diffuse", "albedo": [%.3f, %.3f, %.3f]}}]})",
                env.c_str(), albedo.r, albedo.g, albedo.b);
  return buf;
}

Image render_spectral(const std::string& dir, const std::string& json, int threads = 2) {
  Scene s = load_scene_text(dir + "/scene.json", json, compiled_metals());
  enable_spectral_transport(s, nk::test::data_root());
  RenderSettings rs;
  rs.width = rs.height = 16, rs.spp = 64, rs.seed = 3, rs.threads = threads;
  RenderStats stats;
  return render(s, rs, stats);
}

// One 2700 K soft box over the whole upper hemisphere (luminance 1, nothing else): a diffuse plane facing up
// has radiance ρ(λ) L(λ), its colour the closed form above exactly (the box is uniform: no shadow, no edge).
TEST(EnvSpectral, PlaneUnderABlackbodySoftBoxHasTheBlackbodysColour) {
  REQUIRE_DATA();
  const nk::test::ScratchDir dir("env_spectral_plane");
  StudioSettings st;
  st.width = 64, st.height = 32, st.zenith = st.horizon = st.nadir = 0, st.feather_deg = 0;
  const double kelvin = 2700;
  st.boxes = {{0, 45, 360, 90, static_cast<float>(kelvin), 1}};
  LatLongImage img = make_studio(st, observer(), kGrid);
  write_lat_long_exr(dir / "spectral.exr", Imf::Header(img.width, img.height), img);
  const Color box{img.rgb[0], img.rgb[1], img.rgb[2]};
  img.bands_nm.clear(), img.spectral.clear();
  write_lat_long_exr(dir / "rgb.exr", Imf::Header(img.width, img.height), img);

  Scene probe = load_scene_text(dir / "scene.json", plane_scene("spectral.exr", {1, 1, 1}), compiled_metals());
  const SpectralTransport t(probe.metals, nk::test::data_root());
  const nk::ColorSpace srgb = nk::color_space("srgb");
  const Color blue{0.05f, 0.3f, 0.9f};
  {  // the same albedo under a 2000 K box, closed forms only: the difference grows as the light warms
    StudioSettings warmer = st;
    warmer.boxes[0].kelvin = 2000, warmer.bands_nm.clear();
    const LatLongImage w = make_studio(warmer, observer(), kGrid);
    const Closed c = closed_forms(t, blue, 2000, {w.rgb[0], w.rgb[1], w.rgb[2]});
    const double de = nk::delta_e_rgb(c.spectral, c.rgb_times_illuminant, srgb);
    std::printf("albedo (0.05, 0.3, 0.9) under 2000 K: Planck against RGB x illuminant dE00 %.2f\n", de);
    EXPECT_GT(de, 1.5);
  }
  for (const Color albedo : {Color{1, 1, 1}, blue}) {
    const Closed want = closed_forms(t, albedo, kelvin, box);
    nk::Vec3 spectral, se, rgb, se_rgb;
    image_mean(render_spectral(dir, plane_scene("spectral.exr", albedo)), spectral, se);
    image_mean(render_spectral(dir, plane_scene("rgb.exr", albedo)), rgb, se_rgb);
    const double de = nk::delta_e_rgb(want.spectral, want.rgb_times_illuminant, srgb);
    std::printf(
        "albedo (%.2f, %.2f, %.2f) under 2700 K: render (%.4f, %.4f, %.4f), Planck (%.4f, %.4f, %.4f), RGB x "
        "illuminant (%.4f, %.4f, %.4f) rendered (%.4f, %.4f, %.4f): dE00 %.2f; render vs Planck dE00 %.2f\n",
        albedo.r, albedo.g, albedo.b, spectral[0], spectral[1], spectral[2], want.spectral[0], want.spectral[1],
        want.spectral[2], want.rgb_times_illuminant[0], want.rgb_times_illuminant[1], want.rgb_times_illuminant[2],
        rgb[0], rgb[1], rgb[2], de, nk::delta_e_rgb(spectral, want.spectral, srgb));
    std::printf("standard errors (%.2g %.2g %.2g), rgb (%.2g %.2g %.2g); renders dE00 %.2f\n", se[0], se[1], se[2],
                se_rgb[0], se_rgb[1], se_rgb[2], nk::delta_e_rgb(spectral, rgb, srgb));
    for (int c = 0; c < 3; ++c) {
      // 4.5 standard errors, and 2e-3 for the bands (half, 10 nm, linearly interpolated) against Planck's law.
      EXPECT_NEAR(spectral[c], want.spectral[c], 4.5 * se[c] + 2e-3 * want.spectral[c]) << "channel " << c;
      EXPECT_NEAR(rgb[c], want.rgb_times_illuminant[c], 4.5 * se_rgb[c] + 1e-3 * want.spectral[c]) << "channel " << c;
    }
    if (albedo.r == 1) {  // white: the box's own RGB (the closed form is the blackbody's XYZ, as nkenv made it)
      EXPECT_NEAR(want.spectral[0], box.r, 2e-3 * box.r);
      EXPECT_NEAR(want.spectral[2], box.b, 2e-3 * box.b);
      EXPECT_LT(de, 0.1);  // one bounce off white: the uplift's round trip is exact
    } else {
      // The point of the work: a coloured surface under a warm light. The two renders share their wavelengths
      // (same seed), so their difference is far less noisy than either and reproduces the closed forms'.
      EXPECT_GT(de, 0.6);
      EXPECT_NEAR(nk::delta_e_rgb(spectral, rgb, srgb), de, 0.15);
    }
  }
}

// A 4 × 2 map with RGB and the given S0 channels, `bad` (if not empty) made negative at row 1, column 2.
std::string damaged(const nk::test::ScratchDir& dir, const std::string& name, const std::vector<std::string>& channels,
                    const std::string& bad = "") {
  const int w = 4, h = 2;
  Imf::Header header(w, h);
  std::vector<std::string> all = {"R", "G", "B"};
  all.insert(all.end(), channels.begin(), channels.end());
  for (const auto& c : all) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  std::vector<std::vector<float>> data(all.size(), std::vector<float>(w * h, 0.5f));
  Imf::FrameBuffer fb;
  for (size_t c = 0; c < all.size(); ++c) {
    if (all[c] == bad) data[c][1 * w + 2] = -0.25f;
    fb.insert(all[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(data[c].data()), 4, 4 * w));
  }
  const std::string path = dir / name;
  Imf::OutputFile out(path.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(h);
  return path;
}

std::vector<std::string> band_names(float from, float to, float step, float skip = -1) {
  std::vector<std::string> v;
  for (float nm = from; nm <= to + 1e-3f; nm += step)
    if (nm != skip) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "S0.%d,000000nm", static_cast<int>(nm));
      v.push_back(buf);
    }
  return v;
}

void expect_error(const std::string& path, const std::vector<std::string>& words) {
  try {
    load_environment_map(path, 0, 1);
    ADD_FAILURE() << path << " loaded";
  } catch (const nk::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    for (const auto& w : words) EXPECT_NE(what.find(w), std::string::npos) << "'" << w << "' not in: " << what;
  }
}

TEST(EnvSpectral, DamagedSpectralChannelsAreErrorsNamingFileAndChannel) {
  const nk::test::ScratchDir dir("env_spectral_damaged");
  const EnvironmentMap good = load_environment_map(damaged(dir, "good.exr", band_names(360, 830, 10)), 0, 1);
  EXPECT_TRUE(good.has_spectra());
  EXPECT_EQ(good.bands_nm().size(), 48u);
  EXPECT_FALSE(load_environment_map(damaged(dir, "rgb.exr", {}), 0, 1).has_spectra());
  expect_error(damaged(dir, "missing.exr", band_names(360, 830, 10, 550)), {"S0.560,000000nm", "missing"});
  expect_error(damaged(dir, "short.exr", band_names(400, 830, 10)), {"S0.400,000000nm", "360-830"});
  std::vector<std::string> repeated = band_names(360, 830, 10);
  repeated.push_back("S0.550nm");  // the same wavelength spelled differently
  expect_error(damaged(dir, "repeated.exr", repeated), {"S0.550nm", "S0.550,000000nm", "increasing"});
  expect_error(damaged(dir, "negative.exr", band_names(360, 830, 10), "S0.600,000000nm"),
               {"S0.600,000000nm", "row 1, column 2", "non-negative"});
  std::vector<std::string> garbled = band_names(360, 830, 10);
  garbled.push_back("S0.5x0nm");
  expect_error(damaged(dir, "garbled.exr", garbled), {"S0.5x0nm", "decimal comma"});
}

// A scene file's map keeps only its RGB until spectral transport asks for its bands (RGB transport never reads
// them); a damaged band is then the error, naming the file and the channel.
TEST(EnvSpectral, SceneFileMapsReadTheirBandsForSpectralTransportOnly) {
  REQUIRE_DATA();
  const nk::test::ScratchDir dir("env_spectral_deferred");
  damaged(dir, "good.exr", band_names(360, 830, 10));
  const std::string bad = damaged(dir, "bad.exr", band_names(360, 830, 10), "S0.600,000000nm");
  Scene s = load_scene_text(dir / "scene.json", plane_scene("good.exr", {1, 1, 1}), compiled_metals());
  EXPECT_FALSE(s.environment_map->has_spectra());
  EXPECT_NE(s.environment_map->deferred_spectra().find("good.exr"), std::string::npos);
  enable_spectral_transport(s, nk::test::data_root());
  ASSERT_TRUE(s.environment_map->has_spectra());
  EXPECT_EQ(s.environment_map->bands_nm().size(), 48u);
  EXPECT_TRUE(s.environment_map->deferred_spectra().empty());
  Scene b = load_scene_text(dir / "b.json", plane_scene("bad.exr", {1, 1, 1}), compiled_metals());  // RGB: fine
  try {
    enable_spectral_transport(b, nk::test::data_root());
    ADD_FAILURE() << "a negative band was accepted";
  } catch (const nk::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(bad), std::string::npos) << what;
    EXPECT_NE(what.find("S0.600,000000nm"), std::string::npos) << what;
  }
}

TEST(EnvSpectral, DeterministicAndRgbTransportUnchanged) {
  REQUIRE_DATA();
  const nk::test::ScratchDir dir("env_spectral_determinism");
  StudioSettings st = small_studio(10);
  const LatLongImage a = make_studio(st, observer(), kGrid), b = make_studio(st, observer(), kGrid);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.spectral, b.spectral);
  const LatLongImage k1 = make_sky(small_sky(10), observer(), kGrid), k2 = make_sky(small_sky(10), observer(), kGrid);
  EXPECT_EQ(k1.spectral, k2.spectral);
  write_lat_long_exr(dir / "spectral.exr", Imf::Header(a.width, a.height), a);
  LatLongImage rgb_only = a;
  rgb_only.bands_nm.clear(), rgb_only.spectral.clear();
  write_lat_long_exr(dir / "rgb.exr", Imf::Header(a.width, a.height), rgb_only);
  const std::string json = plane_scene("spectral.exr", {0.3f, 0.6f, 0.4f});
  EXPECT_EQ(render_spectral(dir, json, 1).rgb, render_spectral(dir, json, 2).rgb);
  // RGB transport never reads the bands: the same image, to the bit, as the map without them.
  RenderSettings rs;
  rs.width = rs.height = 12, rs.spp = 8;
  RenderStats stats;
  const Image with = render(load_scene_text(dir / "a.json", json, compiled_metals()), rs, stats);
  const Image without =
      render(load_scene_text(dir / "b.json", plane_scene("rgb.exr", {0.3f, 0.6f, 0.4f}), compiled_metals()), rs, stats);
  EXPECT_EQ(with.rgb, without.rgb);
}

}  // namespace
}  // namespace nkr
