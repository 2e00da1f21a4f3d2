#include "renderer.h"

#include <chrono>
#include <ctime>
#include <stdexcept>
#include <thread>

#include "bdpt.h"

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
}  // namespace

Image render(const Scene& scene, const RenderSettings& rs, RenderStats& stats,
             const std::function<void(int, int)>& progress, const std::atomic<bool>* cancel) {
  Image img{rs.width, rs.height, std::vector<float>(static_cast<size_t>(rs.width) * rs.height * 3, 0.0f)};
  constexpr int kTile = 16;
  const int tiles_x = (rs.width + kTile - 1) / kTile, tiles_y = (rs.height + kTile - 1) / kTile,
            tiles = tiles_x * tiles_y;
  std::atomic<int> next{0}, done{0};
  const float aspect = static_cast<float>(rs.width) / rs.height;
  const auto start = std::chrono::steady_clock::now();
  const bool bdpt = rs.integrator.method != IntegratorSettings::Method::path;  // bdpt or path_light
  SplatFilm splat_film(rs.width, rs.height);  // bdpt's light-tracing contributions, summed in tile order

  std::atomic<long long> cpu_ns{0};
  auto worker = [&] {
    auto sampler = make_sampler(rs.sampler, rs.seed, rs.sampler_options);
    const CpuClock cpu;  // this thread's CPU time: unlike wall time, not inflated by other processes' load
    for (int t; (t = next.fetch_add(1)) < tiles;) {
      if (cancel && cancel->load()) break;
      const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
      std::vector<Splat> splats;
      bool stopped = false;
      for (int y = y0; y < std::min(y0 + kTile, rs.height) && !stopped; ++y)
        for (int x = x0; x < std::min(x0 + kTile, rs.width); ++x) {
          if (cancel && cancel->load()) {  // checked per pixel, so a stop takes effect within one pixel's samples
            stopped = true;
            break;
          }
          V3 sum{0, 0, 0};
          for (int i = 0; i < rs.spp; ++i) {
            sampler->start(x, y, i, rs.spp);
            const P2 pixel = sampler->next2(), lens = sampler->next2();
            const Ray ray = scene.camera.ray((x + pixel.x) / rs.width, (y + pixel.y) / rs.height, aspect, lens);
            sum += bdpt ? bdpt_radiance(scene, ray, *sampler, rs.integrator, rs.width, rs.height, splats)
                        : radiance(scene, ray, *sampler, rs.integrator);
          }
          float* p = &img.rgb[(static_cast<size_t>(y) * rs.width + x) * 3];
          p[0] = sum.x / rs.spp, p[1] = sum.y / rs.spp, p[2] = sum.z / rs.spp;
        }
      if (bdpt) splat_film.submit(t, std::move(splats));
      if (stopped) break;
      done.fetch_add(1);
    }
    cpu_ns.fetch_add(cpu.elapsed_ns());
  };
  const int threads = rs.threads > 0 ? rs.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (int tick = 0; done.load() < tiles && !(cancel && cancel->load()); ++tick) {
    if (progress && tick % 10 == 0) progress(done.load(), tiles);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& th : pool) th.join();
  if (bdpt)  // light tracing made spp light paths per pixel, like the camera side (pbrt-v3 §16.3.4)
    for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] += static_cast<float>(splat_film.sum()[i] / rs.spp);
  if (progress) progress(done.load(), tiles);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.cpu_seconds = static_cast<double>(cpu_ns.load()) * 1e-9;
  stats.interrupted = done.load() < tiles;
  stats.paths = static_cast<long long>(done.load()) * kTile * kTile * rs.spp;  // approximate at the image border
  if (!stats.interrupted) stats.paths = static_cast<long long>(rs.width) * rs.height * rs.spp;
  return img;
}

}  // namespace nkr
