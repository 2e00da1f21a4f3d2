// Benchmarks (Google Benchmark): the LUT compiler's hot loop and stages, the cost of a LUT lookup
// against the spectral integral it replaces, and the renderer's throughput. Not part of the tests:
// run `scripts/bench.sh`, which writes bench/results.json.
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <thread>

#include "compile_catalog.h"
#include "data_path.h"
#include "dataset.h"
#include "metals.h"
#include "outputs.h"
#include "rough_tables.h"
#include "renderer.h"
#include "environment_generators.h"
#include "image_io.h"
#include "scene_file.h"
#include "spectral.h"

namespace {

nk::CompileSettings settings() {
  nk::CompileSettings s;
  s.catalog = std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json";
  s.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
  return s;
}

const nk::Colorimetry& colorimetry() {
  static const nk::Colorimetry c = nk::load_colorimetry(settings().cie_catalog, nk::data_search_path(""),
                                                        nk::WavelengthGrid{}, "D65", nk::color_space("srgb"));
  return c;
}

std::string gold_path() { return nk::resolve_data_file("nk/freesnell/au.nk", nk::data_search_path("")); }

const std::vector<nk::FresnelMedium>& gold_media() {
  static const auto m = nk::media_on_grid(nk::resample(nk::load_dataset(gold_path()), nk::WavelengthGrid{},
                                                       nk::Interpolation::wavelength, nk::Extrapolation::error),
                                          1.0);
  return m;
}

// The whole catalog at N = 1024, computation only (parse, resample, integrate, validate, and the 32 × 32
// rough-metal tables: target under 1 s on 2 cores), with 1 and 2 threads.
void BM_CompileCatalog(benchmark::State& state) {
  nk::CompileSettings s = settings();
  s.threads = static_cast<int>(state.range(0));
  size_t evaluations = 0;
  for (auto _ : state) {
    const nk::CompileResult r = nk::compile_catalog(s);
    evaluations += r.materials.size() * static_cast<size_t>(s.angles) * static_cast<size_t>(s.grid.size());
    benchmark::DoNotOptimize(r.materials.data());
  }
  state.counters["fresnel_evals_per_s"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CompileCatalog)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The shipped catalog end to end as `nkc compile` runs it (bare + rough + film tables, every writer), on 1 and 2
// threads (issue #21's goal: under 0.25 s wall on 2 cores), with the CPU milliseconds of every stage as counters
// (cpu_parse, cpu_lut, cpu_film_search, cpu_write_csv_tables, ...; `nkc compile --verbose` prints the same).
void BM_CompileCatalogEndToEnd(benchmark::State& state) {
  nk::CompileSettings s = settings();
  s.threads = static_cast<int>(state.range(0));
  s.out_dir = "/tmp/nk_bench_end_to_end";
  nk::StageTimes sum;
  for (auto _ : state) {
    const nk::CompileResult r = nk::compile_catalog(s);
    sum.add(r.times);
    sum.add(nk::write_outputs(r, s));
  }
  for (const auto& [name, sec] : sum.stages) {
    std::string key = "cpu_" + name;
    for (char& c : key) c = c == ' ' ? '_' : c;
    state.counters[key] = benchmark::Counter(1e3 * sec, benchmark::Counter::kAvgIterations);
  }
}
BENCHMARK(BM_CompileCatalogEndToEnd)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// The whole catalog again with every material in the cache (material_cache.h): reading and checking the
// entries, no numerical work. The cache is filled before the timing.
void BM_CompileCatalogCached(benchmark::State& state) {
  nk::CompileSettings s = settings();
  s.cache_dir = "/tmp/nk_bench_cache/api.nkc-cache";
  s.threads = static_cast<int>(state.range(0));
  nk::compile_catalog(s);  // fills the cache
  int computed = 0;
  for (auto _ : state) {
    const nk::CompileResult r = nk::compile_catalog(s);
    computed += r.cache.computed;
    benchmark::DoNotOptimize(r.materials.data());
  }
  if (computed != 0) state.SkipWithError("the cache did not hold every material");
}
BENCHMARK(BM_CompileCatalogCached)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The rough-metal tables alone: the shared quadrature nodes (once per compile), then one metal's E_F, F_avg, F_ms.
void BM_RoughNodes(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(nk::make_albedo_grid(32, 32).cells.data());
}
BENCHMARK(BM_RoughNodes)->Unit(benchmark::kMillisecond);

void BM_RoughTablesOneMetal(benchmark::State& state) {
  const nk::CompileSettings s = settings();
  const nk::AlbedoGrid grid = nk::make_albedo_grid(32, 32);
  const nk::AlbedoTables albedo = nk::albedo_tables(s);
  const auto lut = nk::compile_lut(gold_media(), colorimetry(), nk::AngleParam::cos_theta, 1024, 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(nk::compile_rough(gold_media(), lut, s, colorimetry(), grid, albedo).e_f.data());
}
BENCHMARK(BM_RoughTablesOneMetal)->Unit(benchmark::kMillisecond);

// The stages of one material.
void BM_StageParse(benchmark::State& state) {
  const std::string p = gold_path();
  for (auto _ : state) benchmark::DoNotOptimize(nk::load_dataset(p).rows.data());
}
BENCHMARK(BM_StageParse)->Unit(benchmark::kMicrosecond);

void BM_StageResample(benchmark::State& state) {
  const nk::NkTable t = nk::load_dataset(gold_path());
  for (auto _ : state)
    benchmark::DoNotOptimize(
        nk::resample(t, nk::WavelengthGrid{}, nk::Interpolation::wavelength, nk::Extrapolation::error).n.data());
}
BENCHMARK(BM_StageResample)->Unit(benchmark::kMicrosecond);

void BM_StageIntegrate(benchmark::State& state) {
  const auto& media = gold_media();
  for (auto _ : state)
    benchmark::DoNotOptimize(nk::compile_lut(media, colorimetry(), nk::AngleParam::cos_theta, 1024, 1).data());
  state.counters["fresnel_evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1024 * media.size(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StageIntegrate)->Unit(benchmark::kMillisecond);

void BM_StageWrite(benchmark::State& state) {
  nk::CompileSettings s = settings();
  const nk::CompileResult r = nk::compile_catalog(s);
  s.out_dir = "/tmp/nk_bench_out";
  for (auto _ : state) benchmark::DoNotOptimize(nk::write_outputs(r, s).stages.data());
}
BENCHMARK(BM_StageWrite)->Unit(benchmark::kMillisecond);

// At a shading point: one LUT fetch against the full spectral integral (471 Fresnel evaluations).
void BM_LutLookup(benchmark::State& state) {
  float c = 0.3f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nklut::lookup(nklut::gold, c));
    c = c > 0.99f ? 0.01f : c + 0.0137f;
  }
}
BENCHMARK(BM_LutLookup);

void BM_SpectralFresnelPerHit(benchmark::State& state) {
  const auto& media = gold_media();
  double c = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nk::spectral_rgb(media, colorimetry(), c));
    c = c > 0.99 ? 0.01 : c + 0.0137;
  }
}
BENCHMARK(BM_SpectralFresnelPerHit);

// The default scene at 256 × 256, 64 spp, next-event estimation on; 1 and 2 threads.
void BM_RenderDefaultScene(benchmark::State& state) {
  const nkr::Scene scene = nkr::default_scene(nkr::compiled_metals());
  nkr::RenderSettings rs;
  rs.width = 256, rs.height = 256, rs.spp = 64, rs.threads = static_cast<int>(state.range(0));
  long long paths = 0;
  for (auto _ : state) {
    nkr::RenderStats stats;
    benchmark::DoNotOptimize(nkr::render(scene, rs, stats).rgb.data());
    paths += stats.paths;
  }
  state.counters["paths_per_s"] = benchmark::Counter(static_cast<double>(paths), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderDefaultScene)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// The cost of spectral transport (issue #23): time per camera path of scenes/rings_and_coins.json at 96 × 54,
// 8 spp, one thread, path tracing, in RGB and in spectral transport (goal: spectral ≤ 1.3× RGB). The studio
// environment is written where the scene expects it, as tests/rings_and_coins_test.cpp does.
void BM_TransportRingsAndCoins(benchmark::State& state, bool spectral) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "nk_bench_rings";
  fs::create_directories(dir / "scenes"), fs::create_directories(dir / "out/env");
  fs::copy_file(std::string(NKC_SOURCE_DIR) + "/scenes/rings_and_coins.json", dir / "scenes/rings_and_coins.json",
                fs::copy_options::overwrite_existing);
  const nk::WavelengthGrid grid;
  const nkr::LatLongImage studio = nkr::make_studio(nkr::StudioSettings{}, nkr::analytic_observer(grid), grid);
  nk::write_exr_rgb((dir / "out/env/studio.exr").string(), Imf::Header(studio.width, studio.height), studio.rgb);
  nkr::Scene scene = nkr::load_scene_file((dir / "scenes/rings_and_coins.json").string(), nkr::compiled_metals());
  if (spectral) nkr::enable_spectral_transport(scene, "");
  nkr::RenderSettings rs;
  rs.width = 96, rs.height = 54, rs.spp = 8, rs.threads = 1;
  double cpu = 0;
  long long paths = 0;
  for (auto _ : state) {
    nkr::RenderStats stats;
    benchmark::DoNotOptimize(nkr::render(scene, rs, stats).rgb.data());
    cpu += stats.cpu_seconds, paths += stats.paths;
  }
  state.counters["ns_per_path"] = cpu / static_cast<double>(paths) * 1e9;
}
BENCHMARK_CAPTURE(BM_TransportRingsAndCoins, rgb, false)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(BM_TransportRingsAndCoins, spectral, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// One 2D sample as the renderer draws it: a pixel's 64 samples, each taking 8 2D dimensions (pixel, lens,
// light and BSDF for three bounces), all structured, so per-pixel set-up is counted, spread over its
// samples. ns_per_sample is the time per next2 call, set-up and start() included.
void BM_SamplerNext2(benchmark::State& state, const char* name) {
  constexpr int kSpp = 64, kDims = 8;
  nkr::SamplerOptions all_structured;
  all_structured.structured_2d = kDims;
  auto s = nkr::make_sampler(name, 1, all_structured);
  int pixel = 0;
  for (auto _ : state) {
    for (int i = 0; i < kSpp; ++i) {
      s->start(pixel, 0, i, kSpp);
      for (int d = 0; d < kDims; ++d) benchmark::DoNotOptimize(s->next2());
    }
    ++pixel;
  }
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(state.iterations()) * kSpp * kDims * 1e-9,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_SamplerNext2, random, "random");
BENCHMARK_CAPTURE(BM_SamplerNext2, stratified, "stratified");
BENCHMARK_CAPTURE(BM_SamplerNext2, sobol, "sobol");
BENCHMARK_CAPTURE(BM_SamplerNext2, halton, "halton");
BENCHMARK_CAPTURE(BM_SamplerNext2, capitulum, "capitulum");
BENCHMARK_CAPTURE(BM_SamplerNext2, capitulum_sobol, "capitulum-sobol");

// Render time per integrator and sampler: the built-in box at 128 × 128, 16 spp, one thread. cpu_s is the
// render thread's CPU time (the wall time on a shared machine also counts the other processes);
// paths_per_cpu_s counts camera paths (BDPT's also make a light path each).
void BM_RenderSampler(benchmark::State& state, const char* integrator, const char* sampler) {
  const nkr::Scene scene = nkr::default_scene(nkr::compiled_metals());
  nkr::RenderSettings rs;
  rs.width = 128, rs.height = 128, rs.spp = 16, rs.threads = 1, rs.sampler = sampler;
  rs.integrator.name = integrator;
  double cpu = 0;
  long long paths = 0;
  for (auto _ : state) {
    nkr::RenderStats stats;
    benchmark::DoNotOptimize(nkr::render(scene, rs, stats).rgb.data());
    cpu += stats.cpu_seconds, paths += stats.paths;
  }
  state.counters["cpu_s"] = cpu / static_cast<double>(state.iterations());
  state.counters["paths_per_cpu_s"] = static_cast<double>(paths) / cpu;
}
#define NK_RENDER_BENCH(integrator, sampler, name)               \
  BENCHMARK_CAPTURE(BM_RenderSampler, name, integrator, sampler) \
      ->Unit(benchmark::kMillisecond)                            \
      ->UseRealTime()                                            \
      ->Iterations(3)
NK_RENDER_BENCH("path", "random", random);
NK_RENDER_BENCH("path", "stratified", stratified);
NK_RENDER_BENCH("path", "sobol", sobol);
NK_RENDER_BENCH("path", "halton", halton);
NK_RENDER_BENCH("path", "capitulum", capitulum);
NK_RENDER_BENCH("path", "capitulum-sobol", capitulum_sobol);
NK_RENDER_BENCH("bdpt", "random", bdpt_random);
NK_RENDER_BENCH("bdpt", "stratified", bdpt_stratified);
NK_RENDER_BENCH("bdpt", "sobol", bdpt_sobol);
NK_RENDER_BENCH("bdpt", "halton", bdpt_halton);
NK_RENDER_BENCH("bdpt", "capitulum", bdpt_capitulum);
NK_RENDER_BENCH("bdpt", "capitulum-sobol", bdpt_capitulum_sobol);
NK_RENDER_BENCH("path+light", "random", path_light_random);
NK_RENDER_BENCH("path+light", "sobol", path_light_sobol);
NK_RENDER_BENCH("path+light", "capitulum", path_light_capitulum);

// Peak resident memory of a whole tool run, from the kernel's accounting of the child (wait4).
void BM_PeakMemory(benchmark::State& state, std::vector<std::string> argv) {
  double peak_mib = 0;
  for (auto _ : state) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
      execv(args[0], args.data());
      _exit(127);
    }
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) state.SkipWithError("the tool failed");
    peak_mib = static_cast<double>(ru.ru_maxrss) / 1024;
  }
  state.counters["peak_rss_MiB"] = peak_mib;
}
// `nkc compile` of the shipped catalog, unchanged since the last run (issue #21: under 50 ms end to end):
// process start to exit, every material from the cache, the outputs checked against the cache's stamp and kept.
// cpu_ms is the child's user + system time (the wall time on a shared machine also counts the others).
void BM_NkcUnchangedCatalog(benchmark::State& state) {
  const std::vector<std::string> argv{NKC_EXE,     "compile",
                                      "--catalog", NKC_SOURCE_DIR "/nk_data/catalog.json",
                                      "--cie",     NKC_SOURCE_DIR "/cie/catalog.json",
                                      "--out",     "/tmp/nk_bench_cache/out"};
  auto run = [&](rusage& ru) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
      execv(args[0], args.data());
      _exit(127);
    }
    int status = 0;
    wait4(pid, &status, 0, &ru);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  };
  rusage ru{};
  if (!run(ru)) state.SkipWithError("nkc failed");  // fills the cache and the outputs
  double cpu = 0;
  for (auto _ : state) {
    if (!run(ru)) state.SkipWithError("nkc failed");
    cpu += ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  }
  state.counters["cpu_ms"] = 1e3 * cpu / static_cast<double>(state.iterations());
}
BENCHMARK(BM_NkcUnchangedCatalog)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_CAPTURE(BM_PeakMemory, nkc_catalog,
                  {NKC_EXE, "compile", "--catalog", NKC_SOURCE_DIR "/nk_data/catalog.json", "--cie",
                   NKC_SOURCE_DIR "/cie/catalog.json", "--out", "/tmp/nk_bench_mem"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PeakMemory, nkrender_default_256,
                  {NKRENDER_EXE, "--width", "256", "--height", "256", "--spp", "64", "-q", "-o",
                   "/tmp/nk_bench_mem/render"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
