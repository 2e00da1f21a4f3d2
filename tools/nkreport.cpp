// nkreport: what nkc's `report` and `film-report` run (nkc hands those subcommands to this program): the
// material report renders swatches with the renderer, which nkc itself does not link. See docs/studies/cheap_models.md.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "data_path.h"
#include "reports/film_report.h"
#include "reports/material_report.h"

int main(int argc, char** argv) {
  CLI::App app{
      "nkreport (run as nkc report / nkc film-report): plots, swatches and model errors of compiled materials"};
  app.require_subcommand(1);
  ReportOptions ro;
  add_report_command(app, ro);
  FilmReportOptions fo;
  CLI::App* film = add_film_report_command(app, fo);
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
