#include "film_tables.h"

#include "dataset.h"
#include "sha256.h"

namespace nk {

FilmTables compile_film(const FilmSpec& f, const std::string& path, const Resampled& substrate, const Colorimetry& c,
                        const Recipe& s, StageTimes& times, int threads) {
  FilmTables t;
  StageTimer parse(times, "film parse");
  t.table = load_dataset(path);
  t.sha256 = sha256_file(path);
  const Resampled film = resample(t.table, s.grid, s.interpolation, s.extrapolation);
  relabel_dataset(t.table, path, f.dataset);
  parse.stop();
  StageTimer search_time(times, "film search");
  FilmSearch search;
  search.max_delta_e = kFilmDeltaE;
  search.max_mu_count = kFilmMaxMu;
  search.max_d_count = kFilmMaxD;
  FilmThicknessChoice choice = film_thickness_count(film_spectrum(substrate, film, s.grid, s.ambient_ior), c,
                                                    FilmAxes{33, f.d_min_nm, f.d_max_nm, 0}, threads, search);
  t.axes = choice.axes;
  t.rgb = std::move(choice.table);
  t.error = choice.error;
  t.met = choice.met;
  return t;
}

}  // namespace nk
