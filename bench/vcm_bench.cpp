// Vertex connection and merging's cost (lib/render/vcm.h): CPU time per camera sample of vcm, vm and bpt
// against bdpt's on the built-in box, and the memory of one iteration's light pass (its stored subpaths and
// hash grid) measured at 320 × 180 and scaled to 1920 × 1080. Part of nk_bench (scripts/bench.sh); alone:
// build/nk_bench --benchmark_filter=Vcm.
#include <benchmark/benchmark.h>

#include <string>

#include "renderer.h"
#include "scene_file.h"
#include "vcm.h"

namespace {

// The built-in box at 64 × 64, 8 spp (vcm: 8 iterations), one thread; cpu_ns_per_sample is the render
// thread's CPU time per camera sample (each also makes one light subpath).
void BM_VcmCostPerSample(benchmark::State& state, const char* integrator, const char* sampler) {
  const nkr::Scene scene = nkr::default_scene(nkr::compiled_metals());
  nkr::RenderSettings rs;
  rs.width = 64, rs.height = 64, rs.spp = 8, rs.threads = 1, rs.sampler = sampler;
  rs.integrator.name = integrator;
  double cpu = 0;
  long long paths = 0;
  for (auto _ : state) {
    nkr::RenderStats stats;
    benchmark::DoNotOptimize(nkr::render(scene, rs, stats).rgb.data());
    cpu += stats.cpu_seconds, paths += stats.paths;
  }
  state.counters["cpu_ns_per_sample"] = cpu * 1e9 / static_cast<double>(paths);
}
#define NK_VCM_BENCH(integrator, sampler, name)                     \
  BENCHMARK_CAPTURE(BM_VcmCostPerSample, name, integrator, sampler) \
      ->Unit(benchmark::kMillisecond)                               \
      ->UseRealTime()                                               \
      ->Iterations(3)
NK_VCM_BENCH("bdpt", "random", bdpt_random);
NK_VCM_BENCH("bpt", "random", bpt_random);
NK_VCM_BENCH("vm", "random", vm_random);
NK_VCM_BENCH("vcm", "random", vcm_random);
NK_VCM_BENCH("bdpt", "sobol", bdpt_sobol);
NK_VCM_BENCH("vcm", "sobol", vcm_sobol);

// One light pass of the built-in box and of smallpt_quad_light at 320 × 180: stored vertices per pixel,
// bytes per stored vertex, and the pass's memory scaled to 1920 × 1080 (×36: the vertex count grows with
// the pixel count; the bucket table too).
void BM_VcmLightPassMemory(benchmark::State& state, const char* scene_file) {
  const nkr::Scene scene =
      scene_file[0] ? nkr::load_scene_file(std::string(NKC_SOURCE_DIR) + "/" + scene_file, nkr::compiled_metals())
                    : nkr::default_scene(nkr::compiled_metals());
  nkr::RenderSettings rs;
  rs.width = 320, rs.height = 180, rs.threads = 1, rs.integrator.name = "vcm";
  nkr::VcmLightPassStats st;
  for (auto _ : state) st = nkr::vcm_light_pass_stats(scene, rs);
  const double pixels = static_cast<double>(rs.width) * rs.height;
  state.counters["vertices_per_pixel"] = static_cast<double>(st.vertices) / pixels;
  state.counters["grid_points_per_pixel"] = static_cast<double>(st.merge_points) / pixels;
  state.counters["bytes_per_vertex"] = static_cast<double>(st.vertex_bytes);
  state.counters["MB_1920x1080"] = static_cast<double>(st.total_bytes()) * (1920.0 * 1080 / pixels) / 1e6;
}
BENCHMARK_CAPTURE(BM_VcmLightPassMemory, box, "")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_VcmLightPassMemory, smallpt_quad, "tests/scenes/smallpt_quad_light.json")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
