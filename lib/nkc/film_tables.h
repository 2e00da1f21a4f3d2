// A coated material's film tables: the film's dataset over the substrate, on the recipe's grid, as the 2D
// (angle × thickness) RGB table of lib/film/film_lut.h, with its entry counts searched for kFilmDeltaE.
#pragma once
#include <string>
#include <vector>

#include "catalog.h"
#include "film_lut.h"
#include "nk_table.h"
#include "recipe.h"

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
FilmTables compile_film(const FilmSpec& f, const std::string& path, const Resampled& substrate, const Colorimetry& c,
                        const Recipe& s);

}  // namespace nk
