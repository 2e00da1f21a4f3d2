// nkenv: writes the environments nkrender lights scenes with, as lat-long OpenEXR images (the mapping of
// lib/render/environment.h): a studio of soft boxes, or a clear sky with a sun. See docs/nkrender.md, "Environment
// light and nkenv".
#include <ImfHeader.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "catalog.h"
#include "cli_checks.h"
#include "color_space.h"
#include "data_path.h"
#include "image_io.h"
#include "environment_generators.h"

namespace {

// The tabulated observer of the colorimetry catalog; the analytic fit if the tables are not found.
nk::Observer observer(const std::string& cie, const std::string& data_dir, const nk::WavelengthGrid& grid) {
  try {
    return nk::load_colorimetry(cie, nk::data_search_path(data_dir), grid, "E", nk::color_space("srgb")).observer;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkenv: note: %s\nnkenv: using the analytic fit of the CIE 1931 observer instead\n", e.what());
    return nkr::analytic_observer(grid);
  }
}

void write(const std::string& path, const nkr::LatLongImage& img, const std::string& kind, const std::string& command,
           const std::string& observer_name, const std::vector<std::pair<std::string, std::string>>& extra, bool png) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const nk::ColorSpace cs = nk::color_space("srgb");
  Imf::Header h = nk::exr_header(img.width, img.height, cs);
  h.insert("nkenv_kind", Imf::StringAttribute(kind));
  h.insert("nkenv_command", Imf::StringAttribute(command));
  h.insert("nkenv_observer", Imf::StringAttribute(observer_name));
  h.insert("nkenv_mapping",
           Imf::StringAttribute("lat-long, +y up: v = theta/pi from +y (top row up), u = 1/2 + atan2(x, -z)/(2 pi): "
                                "the centre is -z, +x at u = 3/4; linear sRGB"));
  for (const auto& [k, v] : extra) h.insert("nkenv_" + k, Imf::StringAttribute(v));
  if (!img.bands_nm.empty())
    h.insert("nkenv_spectral", Imf::StringAttribute(fmt::format(
                                   "S0 channels: the emitted spectrum at {} bands, {:g}-{:g} nm, half; relative "
                                   "unit: XYZ = integral of S0 x cmf dnm / integral of ybar dnm, the RGB "
                                   "channels being that XYZ in linear sRGB",
                                   img.bands_nm.size(), img.bands_nm.front(), img.bands_nm.back())));
  nkr::write_lat_long_exr(path, h, img);
  if (png) {
    const std::string p = (std::filesystem::path(path).replace_extension(".png")).string();
    nk::write_png_srgb(p, img.width, img.height, img.rgb);
    std::printf("nkenv: preview (sRGB, clamped to 1) -> %s\n", p.c_str());
  }
}

std::string joined(int argc, char** argv) {
  std::string s = "nkenv";
  for (int i = 1; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

// What both subcommands share: the output, the size, the observer's catalog, the preview.
struct Common {
  std::string cie = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json", data_dir;
  bool png = false;
  float band_step = nkr::kDefaultBandStepNm;
};

void add_common(CLI::App* c, Common& common, std::string& out, int& width, int& height) {
  using namespace nk::cli;
  c->add_option("-o,--output", out, "output OpenEXR file")->capture_default_str();
  c->add_option("--width", width, "image width")->capture_default_str()->check(range(2, 1 << 15));
  c->add_option("--height", height, "image height (even: the horizon is a row boundary)")
      ->capture_default_str()
      ->check(range(2, 1 << 15));
  c->add_option("--cie", common.cie, "colorimetry catalog (the observer's table)")->capture_default_str();
  c->add_option("--data-dir", common.data_dir, "data root where the catalog's tables are");
  c->add_flag("--png", common.png, "also write an sRGB PNG preview beside it (clamped)");
  c->add_option("--spectral-step", common.band_step,
                "spacing of the emitted spectrum's bands (S0 channels from 360 nm to 830 nm, read by spectral "
                "transport), nm; 0: RGB only")
      ->capture_default_str()
      ->check(range(0.0f, 100.0f));
}

struct StudioCommand {
  nkr::StudioSettings settings;
  std::string out = "out/env/studio.exr";
  std::vector<std::string> boxes;
};

CLI::App* add_studio_command(CLI::App& app, Common& common, StudioCommand& c) {
  using namespace nk::cli;
  auto* s = app.add_subcommand("studio", "soft boxes of given colour temperature over a dim grey gradient");
  add_common(s, common, c.out, c.settings.width, c.settings.height);
  s->add_option("--box", c.boxes,
                "a soft box: azimuth,elevation,width,height (degrees),kelvin,luminance; repeat for more; replaces the "
                "default four");
  s->add_option("--zenith", c.settings.zenith, "gradient radiance straight up")
      ->capture_default_str()
      ->check(non_negative());
  s->add_option("--horizon", c.settings.horizon, "gradient radiance at the horizon")
      ->capture_default_str()
      ->check(non_negative());
  s->add_option("--nadir", c.settings.nadir, "gradient radiance straight down")
      ->capture_default_str()
      ->check(non_negative());
  s->add_option("--feather", c.settings.feather_deg, "width of each box edge's ramp, degrees")
      ->capture_default_str()
      ->check(range(0.0f, 90.0f));
  return s;
}

CLI::App* add_sky_command(CLI::App& app, Common& common, nkr::SkySettings& sky, std::string& out) {
  using namespace nk::cli;
  auto* k = app.add_subcommand(
      "sky", "a clear sky (Preetham et al. 1999) with a sun, normalised so a white plane facing up has radiance 1");
  add_common(k, common, out, sky.width, sky.height);
  k->add_option("--turbidity", sky.turbidity, "Preetham's turbidity T (2: very clear, 6: hazy; the fit covers 2-6)")
      ->capture_default_str()
      ->check(range(1.7f, 10.0f));
  k->add_option("--sun-elevation", sky.sun_elevation_deg, "degrees above the horizon (no night or twilight)")
      ->capture_default_str()
      ->check(range(1.0f, 90.0f));
  k->add_option("--sun-azimuth", sky.sun_azimuth_deg,
                "degrees from -z towards +x (135: behind a camera at +z, to its right)")
      ->capture_default_str()
      ->check(range(-360.0f, 360.0f));
  k->add_option("--sun-radius", sky.sun_radius_deg,
                "angular radius of the sun disk, degrees (real: 0.2666; the irradiance is kept)")
      ->capture_default_str()
      ->check(range(0.01f, 10.0f));
  k->add_option("--ground-albedo", sky.ground_albedo,
                "below the horizon: a grey Lambertian ground of this albedo lit by the sky and sun")
      ->capture_default_str()
      ->check(range(0.0f, 1.0f));
  return k;
}

// "--box a,e,w,h,K,L": six numbers, the sizes positive, the temperature and luminance too.
nkr::SoftBox parse_box(const std::string& b) {
  std::vector<float> v;
  bool numbers = true;
  std::stringstream in(b);
  for (std::string f; std::getline(in, f, ',');) {
    size_t used = 0;
    try {
      v.push_back(std::stof(f, &used));
    } catch (const std::exception&) {
    }
    numbers = numbers && used > 0 && used == f.size() && std::isfinite(v.back());
  }
  if (!numbers || v.size() != 6)
    throw std::invalid_argument("--box '" + b +
                                "': expected six numbers azimuth,elevation,width,height,kelvin,luminance");
  if (!(v[1] >= -90 && v[1] <= 90) || !(v[2] > 0 && v[2] <= 360) || !(v[3] > 0 && v[3] <= 180))
    throw std::invalid_argument("--box '" + b +
                                "': expected an elevation in [-90, 90], a width in (0, 360] and a height in (0, 180] "
                                "degrees");
  if (!(v[4] >= 500 && v[4] <= 100000) || !(v[5] >= 0))
    throw std::invalid_argument("--box '" + b + "': expected a temperature from 500 to 100000 K and a luminance >= 0");
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

int run_studio(StudioCommand& c, const nk::Observer& obs, const nk::WavelengthGrid& grid, const Common& common,
               const std::string& command) {
  if (!c.boxes.empty()) {
    c.settings.boxes.clear();
    for (const std::string& b : c.boxes) c.settings.boxes.push_back(parse_box(b));
  }
  c.settings.bands_nm = nkr::spectral_bands(common.band_step);
  const nkr::LatLongImage img = nkr::make_studio(c.settings, obs, grid);
  std::string list;
  for (const auto& b : c.settings.boxes)
    list += fmt::format("{}{:g},{:g},{:g},{:g},{:g} K,{:g}", list.empty() ? "" : "; ", b.azimuth_deg, b.elevation_deg,
                        b.width_deg, b.height_deg, b.kelvin, b.luminance);
  write(c.out, img, "studio", command, obs.name,
        {{"boxes", list}, {"colour", "blackbody through the observer, XYZ -> linear sRGB, no white balance"}},
        common.png);
  std::printf("nkenv: studio %dx%d, %zu soft boxes, %zu spectral bands -> %s\n", img.width, img.height,
              c.settings.boxes.size(), img.bands_nm.size(), c.out.c_str());
  return 0;
}

int run_sky(nkr::SkySettings sky, const std::string& out, const nk::Observer& obs, const nk::WavelengthGrid& grid,
            const Common& common, const std::string& command) {
  nkr::SkyInfo info;
  sky.bands_nm = nkr::spectral_bands(common.band_step);
  const nkr::LatLongImage img = nkr::make_sky(sky, obs, grid, &info);
  const std::vector<std::pair<std::string, std::string>> extra = {
      {"model", "Preetham, Shirley & Smits 1999 sky; sun 5778 K blackbody, 128 klx, Rayleigh + aerosol transmittance"},
      {"kcd_per_unit", fmt::format("{:.6g}", info.kcd_per_unit)}};
  write(out, img, "sky", command, obs.name, extra, common.png);
  std::printf(
      "nkenv: sky %dx%d, %zu spectral bands, T %g, sun at %g deg elevation, %g azimuth: sun %.1f klx + sky %.1f klx on "
      "the ground (1 "
      "unit = %.4g kcd/m2) -> %s\n",
      img.width, img.height, img.bands_nm.size(), sky.turbidity, sky.sun_elevation_deg, sky.sun_azimuth_deg,
      info.sun_illuminance_klx, info.sky_illuminance_klx, info.kcd_per_unit, out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "nkenv: write lat-long OpenEXR environments for nkrender (a studio of soft boxes, a clear sky with a sun)"};
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  nkenv studio -o out/env/studio.exr\n"
      "  nkenv studio --box 140,30,40,30,5600,8 --box -25,12,10,36,3200,5 -o out/env/two_boxes.exr\n"
      "  nkenv sky --sun-elevation 35 --sun-azimuth 135 --turbidity 3 -o out/env/sky.exr\n"
      "Directions: azimuth in degrees from -z (the image centre, behind the objects for a camera at +z) towards +x;\n"
      "elevation in degrees above the horizon. A scene uses the file as\n"
      "  \"environment\": {\"file\": \"studio.exr\", \"rotation_deg\": 0, \"intensity\": 1}");
  Common common;
  StudioCommand studio;
  CLI::App* studio_cmd = add_studio_command(app, common, studio);
  nkr::SkySettings sky;
  std::string sky_out = "out/env/sky.exr";
  add_sky_command(app, common, sky, sky_out);
  CLI11_PARSE(app, argc, argv);
  try {
    const nk::WavelengthGrid grid;
    const nk::Observer obs = observer(common.cie, common.data_dir, grid);
    const std::string command = joined(argc, argv);
    return *studio_cmd ? run_studio(studio, obs, grid, common, command)
                       : run_sky(sky, sky_out, obs, grid, common, command);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkenv: error: %s\n", e.what());
    return 1;
  }
}
