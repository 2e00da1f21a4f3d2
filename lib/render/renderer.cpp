#include "renderer.h"

#include <stdexcept>

namespace nkr {
namespace {

// A dispersive refraction keeps only the hero wavelength of its sample (lanes.h); vcm's iteration shares one
// wavelength set among every subpath it joins and merges, so that one subpath's termination would have to be
// weighed against the others' (docs/nkrender.md, "Spectral transport"). Not done: refused.
void check_dispersion(const Scene& scene, const IntegratorSettings& i) {
  if (scene.spectral && !scene.dielectrics.empty() && shares_wavelengths(i.name))
    throw std::invalid_argument("--integrator " + i.name + ": a dispersive dielectric (" + scene.dielectrics[0].file +
                                ") in spectral transport needs path, bdpt or path+light");
}

}  // namespace

Image render(const Scene& scene, const RenderSettings& settings, RenderStats& stats, const ProgressFn& progress,
             const std::atomic<bool>* cancel) {
  check_dispersion(scene, settings.integrator);
  Image img = make_integrator(settings.integrator)->render(scene, settings, stats, progress, cancel);
  stats.spp = settings.spp;
  return img;
}

Image render_for(double seconds, const Scene& scene, const RenderSettings& settings, RenderStats& stats,
                 const ProgressFn& progress, const PassFn& on_pass, const std::atomic<bool>* cancel) {
  check_dispersion(scene, settings.integrator);
  return make_integrator(settings.integrator)->render_for(seconds, scene, settings, stats, progress, on_pass, cancel);
}

}  // namespace nkr
