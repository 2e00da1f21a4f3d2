#include "pixel_integrator.h"

#include <chrono>
#include <ctime>
#include <thread>

#include "spectral.h"

namespace nkr {
namespace {

struct CpuClock {
  static long long now_ns() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1000000000LL + t.tv_nsec;
  }
  long long start = now_ns();
  long long elapsed_ns() const { return now_ns() - start; }
};

constexpr int kTile = 16;

struct Tiles {
  int x, y, count;
  Tiles(int width, int height) : x((width + kTile - 1) / kTile), y((height + kTile - 1) / kTile), count(x * y) {}
};

// Spectral transport's estimate: the path's wavelengths from Dim::wavelength, set as the thread's current
// ones while li runs (lanes.h), then its lanes and those of the splats it made turned into RGB (with the
// densities li left: a dispersive refraction may have terminated the secondary lanes of the whole sample).
Color spectral_li(const SpectralTransport& t, const Ray& ray, Sampler& sampler, const CameraRayEstimator& li,
                  std::vector<Splat>& splats) {
  PathSpectrum p = t.path(sampler.get1d(Dim::wavelength));
  const size_t first = splats.size();
  Color l;
  {
    const PathSpectrumScope scope(&p);
    l = li(ray, sampler, splats);
  }
  for (size_t k = first; k < splats.size(); ++k) splats[k].l = t.to_rgb(splats[k].l, p);
  return t.to_rgb(l, p);
}

// Renders tile t into img and its splats; false if cancelled part way (the tile is then not counted done).
bool render_tile(const Scene& scene, const RenderSettings& rs, const Tiles& tiles, int t, Sampler& sampler,
                 const std::atomic<bool>* cancel, const CameraRayEstimator& li, Image& img,
                 std::vector<Splat>& splats) {
  const int x0 = (t % tiles.x) * kTile, y0 = (t / tiles.x) * kTile;
  const float aspect = static_cast<float>(rs.width) / rs.height;
  for (int y = y0; y < std::min(y0 + kTile, rs.height); ++y)
    for (int x = x0; x < std::min(x0 + kTile, rs.width); ++x) {
      if (cancel && cancel->load()) return false;  // checked per pixel: a stop takes effect within one pixel
      Color sum{0, 0, 0};
      for (int i = 0; i < rs.spp; ++i) {
        sampler.start(x, y, i, rs.spp);
        const P2 pixel = sampler.get2d(Dim::pixel), lens = sampler.get2d(Dim::lens);
        const Ray ray = scene.camera.ray((x + pixel.x) / rs.width, (y + pixel.y) / rs.height, aspect, lens);
        sum += scene.spectral ? spectral_li(*scene.spectral, ray, sampler, li, splats) : li(ray, sampler, splats);
      }
      float* p = &img.rgb[(static_cast<size_t>(y) * rs.width + x) * 3];
      p[0] = sum.r / rs.spp, p[1] = sum.g / rs.spp, p[2] = sum.b / rs.spp;
    }
  return true;
}

}  // namespace

Image render_tiles(const Scene& scene, const RenderSettings& rs, const SampleLayout& layout, RenderStats& stats,
                   const ProgressFn& progress, const std::atomic<bool>* cancel, const CameraRayEstimator& li) {
  Image img{rs.width, rs.height, std::vector<float>(static_cast<size_t>(rs.width) * rs.height * 3, 0.0f)};
  const Tiles tiles(rs.width, rs.height);
  std::atomic<int> next{0}, done{0};
  const auto start = std::chrono::steady_clock::now();
  SplatFilm splat_film(rs.width, rs.height);
  std::atomic<long long> cpu_ns{0};
  const bool spectral = scene.spectral != nullptr;
  const SampleLayout used = spectral ? with_wavelength(layout) : layout;
  auto worker = [&] {
    auto sampler =
        make_sampler(rs.sampler, rs.seed, spectral ? with_wavelength(rs.sampler_options) : rs.sampler_options);
    sampler->set_layout(used);
    const CpuClock cpu;  // this thread's CPU time: unlike wall time, not inflated by other processes' load
    for (int t; (t = next.fetch_add(1)) < tiles.count;) {
      if (cancel && cancel->load()) break;
      std::vector<Splat> splats;
      const bool finished = render_tile(scene, rs, tiles, t, *sampler, cancel, li, img, splats);
      splat_film.submit(t, std::move(splats));
      if (!finished) break;
      done.fetch_add(1);
    }
    cpu_ns.fetch_add(cpu.elapsed_ns());
  };
  const int threads = rs.threads > 0 ? rs.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (int tick = 0; done.load() < tiles.count && !(cancel && cancel->load()); ++tick) {
    if (progress && tick % 10 == 0) progress(done.load(), tiles.count);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& th : pool) th.join();
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] += static_cast<float>(splat_film.sum()[i] / rs.spp);
  if (progress) progress(done.load(), tiles.count);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.cpu_seconds = static_cast<double>(cpu_ns.load()) * 1e-9;
  stats.interrupted = done.load() < tiles.count;
  stats.paths = static_cast<long long>(done.load()) * kTile * kTile * rs.spp;  // approximate at the image border
  if (!stats.interrupted) stats.paths = static_cast<long long>(rs.width) * rs.height * rs.spp;
  return img;
}

Image PixelIntegrator::render(const Scene& scene, const RenderSettings& rs, RenderStats& stats,
                              const ProgressFn& progress, const std::atomic<bool>* cancel) const {
  return render_tiles(scene, rs, layout_, stats, progress, cancel,
                      [&](const Ray& ray, Sampler& sampler, std::vector<Splat>& splats) {
                        return li(scene, rs, ray, sampler, splats);
                      });
}

void SplatFilm::submit(int tile, std::vector<Splat> splats) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.emplace(tile, std::move(splats));
  for (auto it = pending_.begin(); it != pending_.end() && it->first == next_; it = pending_.erase(it), ++next_)
    for (const Splat& sp : it->second) {
      double* p = &sum_[static_cast<size_t>(sp.pixel) * 3];
      p[0] += sp.l.r, p[1] += sp.l.g, p[2] += sp.l.b;
    }
}

}  // namespace nkr
