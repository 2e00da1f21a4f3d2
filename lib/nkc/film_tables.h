// A coated material's film tables: the film's dataset over the substrate, on the recipe's grid, as the 2D
// (angle × thickness) RGB table of lib/film/film_lut.h, with its entry counts searched for kFilmDeltaE.
#pragma once
#include <string>
#include <vector>

#include "catalog.h"
#include "film_lut.h"
#include "nk_table.h"
#include "recipe.h"
#include "stage_times.h"

namespace nk {

constexpr double kFilmDeltaE = 0.5;
constexpr int kFilmMaxMu = 256, kFilmMaxD = 2049;  // caps on the entry counts: at most 256 × 2049 values

struct FilmTables {
  NkTable table;  // the film's dataset
  std::string sha256;
  FilmAxes axes;          // chosen so that bilinear interpolation stays within kFilmDeltaE of the integral
  std::vector<Vec3> rgb;  // d-major: rgb[j * axes.mu_count + i]
  FilmLutError error;     // bilinear against exact, ΔE00
  bool met = false;       // error.worst ≤ kFilmDeltaE
};

// The film of `f`, read from `path` (found for f.dataset, which the outputs name it by), over `substrate`.
// Throws naming the file for a dataset that cannot be read or resampled.
// `times` gets the CPU of "film parse" (the film's dataset read and resampled) and "film search" (the entry-count
// search, whose last grid is the table), which runs on `threads` workers (0: all cores; the table does not depend
// on it).
FilmTables compile_film(const FilmSpec& f, const std::string& path, const Resampled& substrate, const Colorimetry& c,
                        const Recipe& s, StageTimes& times, int threads = 1);

}  // namespace nk
