// nkreport: what nkc's `report` and `film-report` run (nkc hands those subcommands to this program): the
// material report renders swatches with the renderer, which nkc itself does not link. See README.md, "nkc report".
#include <CLI/CLI.hpp>
#include <cstdio>

#include "data_path.h"
#include "material_report.h"

int main(int argc, char** argv) {
  CLI::App app{
      "nkreport (run as nkc report / nkc film-report): plots, swatches and model errors of compiled materials"};
  app.require_subcommand(1);

  ReportOptions ro;
  auto* report = app.add_subcommand(
      "report", "plots, swatches and model errors of every compiled material -> out/report/index.html");
  report->add_option("--manifest", ro.manifest, "manifest.json written by nkc compile")->capture_default_str();
  report->add_option("--data-dir", ro.data_dir, "root of the datasets (for n, k and the spectral swatches)");
  report->add_option("--out", ro.out, "output folder")->capture_default_str();
  report->add_option("--swatch-size", ro.swatch_size, "swatch size in pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 2048));
  report->add_option("--swatch-spp", ro.swatch_spp, "samples per pixel of the swatches")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 16));

  FilmReportOptions fo;  // nkc film-report: tools/material_report.h
  auto* film = app.add_subcommand(
      "film-report", "coated metals: thickness ramps (LUT vs exact) and the cost of RGB thin-film shortcuts");
  film->add_option("--manifest", fo.manifest, "manifest.json written by nkc compile")->capture_default_str();
  film->add_option("--data-dir", fo.data_dir, "root of the datasets");
  film->add_option("--out", fo.out, "output folder")->capture_default_str();
  film->add_option("--d-max", fo.d_max_nm, "largest film thickness of the shortcut comparison, nm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  film->add_option("--d-step", fo.d_step_nm, "thickness step of the shortcut comparison, nm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  film->add_option("--ramp-width", fo.ramp_width, "samples along each thickness ramp")
      ->capture_default_str()
      ->check(CLI::Range(2, 1 << 16));
  film->add_option("--threads", fo.threads, "worker threads (0: all cores); outputs do not depend on it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*film) {
      fo.manifest = nk::locate_default(fo.manifest);
      return run_film_report(fo);
    }
    ro.manifest = nk::locate_default(ro.manifest);
    return run_report(ro);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkc: error: %s\n", e.what());
    return 1;
  }
}
