// The machinery `nkrender fresnel-maps` and `nkrender transport-maps` share: per-pixel CIEDE2000 maps of two
// renders, their statistics, the map as EXR and false-colour PNG, and one render written as the main command does.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "color_space.h"
#include "renderer.h"

// Per pixel, ΔE00 (CIE 142-2001) between two renders whose linear RGB is in `space`, through XYZ and CIELAB
// relative to the space's white chromaticity scaled to Y = white_y.
std::vector<float> delta_e_map(const nkr::Image& a, const nkr::Image& b, const nk::ColorSpace& space, double white_y);

struct DeltaEStats {
  size_t pixels = 0;
  double above1 = 0, above2 = 0;      // fractions of the pixels with ΔE00 > 1 and > 2
  double mean = 0, p99 = 0, max = 0;  // p99: nearest rank, the smallest value ≥ 99% of the pixels
};
// Over the pixels where mask is non-zero (every pixel if mask is empty).
DeltaEStats delta_e_stats(const std::vector<float>& map, const std::vector<unsigned char>& mask = {});
nlohmann::json to_json(const DeltaEStats& s);

// 1 where the ray through the pixel's centre first hits a metal: the pixels a metal colours directly.
std::vector<unsigned char> metal_mask(const nkr::Scene& s, int w, int h);
bool has_metal(const nkr::Scene& s);

// A single-channel ("Y") float EXR whose header says what the values are (`what`) and the CIELAB white.
void write_map_exr(const std::string& path, int w, int h, const std::vector<float>& map, const std::string& what,
                   const std::string& white);
// The map in false colour (inferno, 0 to scale_max ΔE00) with a labelled scale bar below it.
void write_map_png(const std::string& path, int w, int h, const std::vector<float>& map, double scale_max);

// The false-colour scale at t in [0, 1], linear sRGB.
nkr::V3 false_colour(double t);

// An RGB canvas that the maps, renders, scale bars and (through gnuplot) labels are put on.
struct Canvas {
  nkr::Image img;
  struct Text {
    double x, y;  // pixels, y down
    std::string text;
    bool centre;
  };
  std::vector<Text> texts;
  Canvas(int w, int h);
  void set(int x, int y, nkr::V3 c);
  void paste(int x0, int y0, int w, int h, const std::vector<float>& rgb);
  void paste_map(int x0, int y0, int w, int h, const std::vector<float>& map, double scale_max);
  // A horizontal colour bar from x0 to x1 with a tick and a number at every whole ΔE00 (every other beyond 10).
  void scale_bar(int x0, int x1, int y0, double scale_max);
  // Writes the PNG; the labels are drawn by gnuplot. Without gnuplot the image stays, unlabelled, with a warning.
  void write(const std::string& path) const;
};
constexpr int kLegend = 40;  // pixels below a map for its scale bar

std::string percent(double f);            // "12.3%" (three decimals below 0.1%)
std::string fixed(double v, int digits);  // v with `digits` decimals

// The CIELAB white, in words, for the maps' headers and the tables.
std::string lab_white(const nk::ColorSpace& space, double white_y);

// One render of `scene` into <out>/<file>.exr/png with a progress bar (unless quiet), as nkrender writes it;
// false if `cancel` stopped it (then written as <file>.partial.exr/png, with a message naming `command`).
bool render_to_files(const nkr::Scene& scene, const nkr::RenderSettings& rs, const std::string& out,
                     const std::string& file, bool quiet, const std::atomic<bool>* cancel, const std::string& command,
                     nkr::Image& img, double& seconds);
