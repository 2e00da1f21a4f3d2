#include "integrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>

#include "bdpt.h"
#include "path_tracer.h"
#include "vcm.h"

namespace nkr {
namespace {

struct Entry {
  std::string name;
  IntegratorFactory make;
};

// Made on first use, so registrars in other files may run in any order of static initialisation.
std::vector<Entry>& registry() {
  static std::vector<Entry> entries{
      {"path", make_path_tracer},
      {"bdpt", [](const IntegratorSettings& s) { return make_bdpt(s, Strategies::all); }},
      {"path+light", [](const IntegratorSettings& s) { return make_bdpt(s, Strategies::path_and_light); }},
      {"vcm", [](const IntegratorSettings& s) { return make_vcm(s, VcmMode::vcm); }},
      {"vm", [](const IntegratorSettings& s) { return make_vcm(s, VcmMode::vm); }},
      {"bpt", [](const IntegratorSettings& s) { return make_vcm(s, VcmMode::bpt); }},
  };
  return entries;
}

}  // namespace

Image Integrator::render_for(double seconds, const Scene& scene, const RenderSettings& settings, RenderStats& stats,
                             const ProgressFn& progress, const PassFn& on_pass, const std::atomic<bool>* cancel) const {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto left = [&] { return seconds - std::chrono::duration<double>(Clock::now() - start).count(); };
  // Stops the pass running at the end of the budget (not pass 1) or on the caller's cancel.
  std::atomic<bool> stop{false}, done{false}, first{true};
  std::thread watch([&] {
    while (!done.load()) {
      if ((cancel && cancel->load()) || (!first.load() && left() <= 0)) stop.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  Image best;
  stats = RenderStats{};
  // The time of a pass as a + b spp (a: what does not grow with the spp, threads and tables), from the last
  // two passes' wall times, b at least half the last pass's time per spp (small passes time noisily on a
  // loaded machine); pass 1 (1 spp) alone bounds b by its whole time, so pass 2 is at most 16 spp.
  double a = 0, b = 0, last_time = 0;
  int last_spp = 0;
  for (int pass = 1;; ++pass) {
    int spp = 1;
    if (pass > 1) {
      const double fill = std::floor((0.9 * left() - a) / b);
      if (!(fill > stats.spp)) break;  // no better image fits in the time left
      spp = static_cast<int>(std::min({fill, pass == 2 ? 16.0 : fill, double{1 << 20}}));
    }
    if (on_pass) on_pass(pass, spp, left());
    RenderSettings rs = settings;
    rs.spp = spp;
    RenderStats ps;
    Image img = render(scene, rs, ps, progress, &stop);
    first.store(false);
    stats.passes = pass, stats.cpu_seconds += ps.cpu_seconds;
    if (ps.interrupted) {                    // the budget is spent (or the caller cancelled): the pass is dropped
      if (pass == 1) best = std::move(img);  // cancelled: what pass 1 finished
      break;
    }
    best = std::move(img), stats.spp = spp, stats.paths += ps.paths;
    if (pass == 1) {
      b = std::max(ps.seconds, 1e-6);
    } else {
      b = std::max((ps.seconds - last_time) / (spp - last_spp), 0.5 * ps.seconds / spp);
      a = std::max(0.0, ps.seconds - b * spp);
    }
    last_time = ps.seconds, last_spp = spp;
  }
  done.store(true);
  watch.join();
  stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  stats.interrupted = stats.spp == 0 && cancel && cancel->load();  // a finished pass is a complete image
  return best;
}

void register_integrator(const std::string& name, IntegratorFactory factory) {
  for (const Entry& e : registry())
    if (e.name == name) throw std::logic_error("integrator '" + name + "' registered twice");
  registry().push_back({name, std::move(factory)});
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings) {
  for (const Entry& e : registry())
    if (e.name == settings.name) return e.make(settings);
  std::string expected;
  const std::vector<std::string> names = integrator_names();
  for (size_t i = 0; i < names.size(); ++i)
    expected += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  throw std::invalid_argument("unknown integrator '" + settings.name + "': expected " + expected);
}

}  // namespace nkr
