// Plots and labelled images through gnuplot (Debian's gnuplot-nox), driven by a generated script.
#pragma once
#include <string>
#include <vector>

namespace nkr {

// Runs the script; throws std::runtime_error with gnuplot's complaint, or saying gnuplot is missing.
void run_gnuplot(const std::string& script);

// Writes `png_out`: the image `png_in` (width × height pixels) with a band of `band` pixels above it holding
// centred labels; labels[k] is centred over column k of `columns` equal columns. Lines split on '\n'.
void label_image(const std::string& png_in, const std::string& png_out, int width, int height, int band, int columns,
                 const std::vector<std::string>& labels);

}  // namespace nkr
