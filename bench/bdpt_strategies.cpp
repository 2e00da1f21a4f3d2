// Where BDPT's noise comes from: the variance of each connection strategy (s light vertices, t camera vertices)
// in the pixel estimate, summed over the image, and its share of the total (docs/studies/integrators.md). One thread:
//   (built with the project)
//   build/bdpt_strategies <scene.json | box> <width> <height> <spp> [bdpt | path+light] [env_scene_fraction]
// e.g. `build/bdpt_strategies tests/scenes/smallpt_quad_light.json 128 96 64`. A strategy's variance is that of its
// MIS-weighted contribution per camera sample, luminance (channel mean); light tracing's (t = 1) lands in other
// pixels, so it is counted per camera sample as well. Cross terms between strategies are left out: the shares
// say which strategies are noisy, not an exact split of the image's variance. The variance is also split by what
// the pixel's centre sees first: a diffuse surface, a smooth metal or glass (delta), a rough metal, or nothing.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bdpt.h"
#include "renderer.h"
#include "scene_file.h"

int main(int argc, char** argv) {
  using namespace nkr;
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s <scene.json|box> <width> <height> <spp> [bdpt|path+light] [env_scene_fraction]\n",
                 argv[0]);
    return 2;
  }
  try {
    const std::string file = argv[1];
    const int w = std::atoi(argv[2]), h = std::atoi(argv[3]), spp = std::atoi(argv[4]);
    if (w <= 0 || h <= 0 || spp < 2) throw std::runtime_error("width and height must be positive, spp ≥ 2");
    const Scene s = file == "box" ? default_scene(compiled_metals()) : load_scene_file(file, compiled_metals());
    IntegratorSettings is;
    is.name = argc > 5 ? argv[5] : "bdpt";
    if (is.name != "bdpt" && is.name != "path+light") throw std::runtime_error("expected bdpt or path+light");
    if (argc > 6) is.env_scene_fraction = std::strtof(argv[6], nullptr);
    const Strategies strategies = is.name == "bdpt" ? Strategies::all : Strategies::path_and_light;
    auto sampler = make_sampler("random", 1);
    std::map<std::pair<int, int>, double> variance, mean;
    double by_surface[4] = {0, 0, 0, 0};  // the pixel centre sees: diffuse, delta, rough metal, nothing
    std::vector<Splat> splats;
    std::vector<StrategyRecord> record;
    const float aspect = static_cast<float>(w) / h;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        std::map<std::pair<int, int>, std::pair<double, double>> sums;  // per strategy: Σ l, Σ l²
        for (int i = 0; i < spp; ++i) {
          sampler->start(x, y, i, spp);
          const P2 pixel = sampler->next2(), lens = sampler->next2();
          const Ray ray = s.camera.ray((x + pixel.x) / w, (y + pixel.y) / h, aspect, lens);
          record.clear(), splats.clear();
          bdpt_radiance(s, ray, *sampler, is, w, h, splats, &record, strategies);
          for (const StrategyRecord& r : record) {
            const double l = (r.l.r + r.l.g + r.l.b) / 3;
            auto& sum = sums[{r.s, r.t}];
            sum.first += l, sum.second += l * l;
          }
        }
        Hit hit;
        const bool seen = s.intersect(s.camera.ray((x + 0.5f) / w, (y + 0.5f) / h, aspect, {0.5f, 0.5f}), 1e30f, hit);
        auto kind = [&](const Material& m) {
          if (m.type == MaterialType::diffuse) return 0;
          return m.type == MaterialType::dielectric || m.roughness == 0 ? 1 : 2;
        };
        const int surface = seen ? kind(s.materials[hit.material]) : 3;
        for (const auto& [st, sum] : sums) {
          const double m = sum.first / spp, v = (sum.second / spp - m * m) / spp;  // of the pixel's mean
          variance[st] += v;
          mean[st] += m;
          by_surface[surface] += v;
        }
      }
    double total = 0;
    for (const auto& [st, v] : variance) total += v;
    std::vector<std::pair<double, std::pair<int, int>>> order;
    for (const auto& [st, v] : variance) order.push_back({v, st});
    std::sort(order.rbegin(), order.rend());
    std::printf("%s, %d × %d, %d spp, %s: variance of the pixel mean per strategy (luminance, summed over pixels)\n",
                file.c_str(), w, h, spp, is.name.c_str());
    std::printf("%8s %8s %12s %12s %8s\n", "s", "t", "mean", "variance", "share");
    double shown = 0;
    for (const auto& [v, st] : order) {
      if (shown > 0.99 * total) break;
      shown += v;
      std::printf("%8d %8d %12.4g %12.4g %7.1f%%\n", st.first, st.second, mean[st] / (w * h), v / (w * h),
                  100 * v / total);
    }
    double by_kind[4] = {0, 0, 0, 0};  // s = 0 with t = 2, s = 0 with t > 2, t = 1, the rest
    for (const auto& [st, v] : variance)
      by_kind[st.first == 0 ? (st.second == 2 ? 0 : 1) : st.second == 1 ? 2 : 3] += v;
    std::printf(
        "camera sees an emitter directly (s = 0, t = 2): %.1f%%; camera paths hitting an emitter after bounces (s = "
        "0, t > 2): %.1f%%; light tracing (t = 1): %.1f%%; the other joins: %.1f%%\n",
        100 * by_kind[0] / total, 100 * by_kind[1] / total, 100 * by_kind[2] / total, 100 * by_kind[3] / total);
    std::printf(
        "pixels whose centre sees a diffuse surface: %.1f%%, a smooth metal or glass: %.1f%%, a rough metal: %.1f%%, "
        "nothing: %.1f%%\n",
        100 * by_surface[0] / total, 100 * by_surface[1] / total, 100 * by_surface[2] / total,
        100 * by_surface[3] / total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bdpt_strategies: %s\n", e.what());
    return 1;
  }
  return 0;
}
