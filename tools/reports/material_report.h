// `nkc report`: per metal, plots of its reflectance against angle and of the n, k it came from; a swatch
// sheet rendered with the LUT and with the spectral integral and their CIEDE2000 difference; the errors of
// the cheap models; all gathered in one self-contained HTML page. `nkc film-report` is film_report.h.
#pragma once
#include <string>

namespace CLI {
class App;
}

struct ReportOptions {
  std::string manifest = "generated/manifest.json";
  std::string data_dir;
  std::string out = "out/report";
  int swatch_size = 160, swatch_spp = 64;
  int threads = 0;
};

int run_report(const ReportOptions& o);
// Registers `report` and its options on `app` (nkreport, run as nkc report).
CLI::App* add_report_command(CLI::App& app, ReportOptions& o);
