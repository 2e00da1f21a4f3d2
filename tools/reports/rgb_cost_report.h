// `nkc rgb-cost`: what an RGB renderer pays even with exact LUTs (rgb_cost.h), for every bare metal of the
// catalog, bounce counts 1 to N, angles 0 to 85°, in every space lib/color has and in the optimised rendering
// space for metals. Writes <out>/rgb_cost.csv, <out>/rgb_cost.md and <out>/rgb_cost.png (ΔE00 against the
// bounce count per space) and prints the markdown. Outputs are deterministic (one thread, fixed search).
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace nk {

struct RgbCostOptions {
  std::string manifest = "generated/manifest.json";  // its recipe: grid, illuminant, catalogs
  std::string data_dir;
  std::string out = "out/rgb_cost";
  double angle_step = 5;  // degrees, from 0 to 85 (45° is on the default grid)
  int max_bounces = 4;
  int evaluations = 20000;        // the primaries search's budget (0: no search)
  std::string scenes = "scenes";  // their diffuse albedos, measured against each space's [0, 1] cube
};

int run_rgb_cost(const RgbCostOptions& o);
CLI::App* add_rgb_cost_command(CLI::App& app, RgbCostOptions& o);

}  // namespace nk
