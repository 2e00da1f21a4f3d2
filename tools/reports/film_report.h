#pragma once
#include <string>

namespace CLI {
class App;
}

// `nkc film-report`: for every coated material of a manifest, thickness ramps (the LUT's bilinear lookup beside
// the exact spectral integral, and their ΔE00) at 0° and 60°, and what the RGB shortcuts (three wavelengths,
// Belcour & Barla with 2 and 3 orders, F82-tint) cost against the exact integral over d = 0 to d_max_nm.
struct FilmReportOptions {
  std::string manifest = "generated/manifest.json";
  std::string data_dir;
  std::string out = "out/film_report";
  double d_max_nm = 1000, d_step_nm = 1;  // the shortcuts' thickness axis
  int ramp_width = 500;                   // samples (pixels) along each ramp
  int threads = 0;
};

int run_film_report(const FilmReportOptions& o);
// Registers `film-report` and its options on `app` (nkreport, run as nkc film-report).
CLI::App* add_film_report_command(CLI::App& app, FilmReportOptions& o);
