// The integrator seam: an Integrator renders a whole image, so one that works in iterations (a light pass
// into a photon grid, then a camera pass) fits as well as a per-pixel one (pixel_integrator.h: the shared
// tile loop). Integrators are made by name from one registry: the built-in ones are listed in integrator.cpp,
// and any other file can add one with an IntegratorRegistrar (a test does: tests/extra_integrator_test.cpp).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "image.h"
#include "sampler.h"
#include "scene.h"

namespace nkr {

struct IntegratorSettings {
  std::string name = "path";    // a registered integrator: path, bdpt, path+light, ... (integrator_names())
  int max_depth = 8;            // bounces
  int rr_depth = 3;             // Russian roulette starts after this many bounces
  float vcm_radius = 0;         // vcm, vm: the first iteration's merge radius (0: vcm_radius_pixels, vcm.h)
  float vcm_radius_pixels = 1;  // vcm, vm: with vcm_radius = 0, the radius in pixel footprints at the first hit
  float vcm_alpha = 0.75f;      // vcm, vm: the radius shrinks as iteration^((alpha - 1) / 2)
  // Light subpaths from an environment map (bdpt, path+light, vcm, vm, bpt): the fraction started on the disk
  // covering the whole scene; the rest aim at the non-diffuse shapes (path_vertex.h, EmitterChoice). 1 by
  // measurement: on the shipped map-lit scenes aiming costs more time than it saves error (docs/nkrender.md).
  float env_scene_fraction = 1;
};

struct RenderSettings {
  int width = 512, height = 512, spp = 64;
  uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  std::string sampler = "random";
  SamplerOptions sampler_options;
  IntegratorSettings integrator;
};

struct RenderStats {
  double seconds = 0;
  double cpu_seconds = 0;  // summed over the worker threads
  long long paths = 0;
  bool interrupted = false;
  int spp = 0;     // samples per pixel of the image returned (render_for: the spp it reached)
  int passes = 0;  // render_for: the passes run, the dropped last one included
};

// `progress(done, total)` is called from the calling thread a few times a second; `cancel` stops the render
// (the image then holds what was finished so far, the rest black).
using ProgressFn = std::function<void(int, int)>;
// render_for calls it as each pass starts: its number (from 1), its spp, and the seconds left of the budget.
using PassFn = std::function<void(int pass, int spp, double seconds_left)>;

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Deterministic: the image is a function of the scene and the settings (the seed included), whatever the
  // thread count.
  virtual Image render(const Scene& scene, const RenderSettings& settings, RenderStats& stats,
                       const ProgressFn& progress, const std::atomic<bool>* cancel) const = 0;
  // Renders for `seconds` of wall time and returns the last image finished, of stats.spp samples per pixel;
  // settings.spp is ignored. Not deterministic: the spp reached depends on the machine and its load. But the
  // image equals render() with spp = stats.spp exactly. This default runs passes, each a whole render(): the
  // samplers' point sets depend on the spp, so passes cannot be summed. Pass 1 is 1 spp (always finished, even
  // past the budget), pass 2 at most 16 spp; each next pass has the spp that fills 90% of the time left (the
  // time of a pass fitted as a + b spp to the last two), if that is more than the last; a pass still running
  // at the end of the budget is stopped and dropped. An integrator whose iterations add up (one sample per
  // pixel each) can override it.
  virtual Image render_for(double seconds, const Scene& scene, const RenderSettings& settings, RenderStats& stats,
                           const ProgressFn& progress, const PassFn& on_pass, const std::atomic<bool>* cancel) const;
};

// Veach 1997 §9.2.4: the weight of a sample drawn with density a against another strategy's density b.
inline float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

// The registry. A factory gets the integrator settings (its name included).
using IntegratorFactory = std::function<std::unique_ptr<Integrator>(const IntegratorSettings&)>;
// Throws std::logic_error if the name is taken.
void register_integrator(const std::string& name, IntegratorFactory factory);
// Registers at static initialisation: `static const IntegratorRegistrar kMine("mine", make_mine);` in the
// integrator's own file (linked into the program, not only into a static library nothing references).
struct IntegratorRegistrar {
  IntegratorRegistrar(const std::string& name, IntegratorFactory factory) {
    register_integrator(name, std::move(factory));
  }
};
// Throws std::invalid_argument naming the registered integrators ("unknown integrator 'x': expected path, ...").
std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings);
std::vector<std::string> integrator_names();  // in registration order, the built-in ones first

}  // namespace nkr
