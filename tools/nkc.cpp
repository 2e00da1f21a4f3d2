// nkc: compiles measured n + ik tables into RGB reflectance-versus-angle LUTs (C++ headers, CSV,
// OpenEXR, JSON manifest). See docs/nkc.md.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <map>

#include "cli_checks.h"
#include "color_space.h"
#include "compile_catalog.h"
#include "outputs.h"
#include "data_path.h"
#include "dataset.h"
#include "material_cache.h"
#include "input_error.h"
#include "recipe.h"
#include "reports/compensation_report.h"
#include "reports/rgb_cost_report.h"

namespace {

// The CPU seconds of every stage, summed over the materials and threads, and the process's CPU and wall time.
void print_stages(const nk::StageTimes& t, double wall_s) {
  for (const auto& [name, sec] : t.stages) std::fprintf(stderr, "nkc: cpu %-20s %8.1f ms\n", name.c_str(), 1e3 * sec);
  std::fprintf(stderr, "nkc: cpu %-20s %8.1f ms (process %.1f ms, wall %.1f ms)\n", "stages", 1e3 * t.total(),
               1e3 * nk::process_cpu_seconds(), 1e3 * wall_s);
}

// The cache's default place: beside the output folder, never in it (the folder is staged and swapped whole).
std::string default_cache_dir(const std::string& out_dir) {
  std::filesystem::path out = std::filesystem::absolute(out_dir).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();  // "out/" is "out"
  return out.string() + ".nkc-cache";
}

// Whether `path` is `folder` or lies under it (both as they would be once made).
bool inside(const std::string& path, const std::string& folder) {
  const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path));
  const auto f = std::filesystem::weakly_canonical(std::filesystem::absolute(folder));
  return std::mismatch(f.begin(), f.end(), p.begin(), p.end()).first == f.end();
}

// What the compile took from the cache: per material with --verbose, and why a cache asked for was not used.
void report_cache(const nk::CompileResult& r, const nk::CompileSettings& s, bool verbose) {
  if (!r.cache.disabled.empty())
    std::fprintf(stderr, "nkc: warning: %s; compiling without the cache\n", r.cache.disabled.c_str());
  if (!verbose) return;
  for (size_t i = 0; i < r.materials.size(); ++i)
    std::fprintf(stderr, "nkc: %s %s\n", r.cache.cached[i] ? "cached" : "compiled", r.materials[i].entry.name.c_str());
  for (const auto& n : r.cache.notes) std::fprintf(stderr, "nkc: cache: %s\n", n.c_str());
  const size_t n = r.materials.size(), computed = static_cast<size_t>(r.cache.computed);
  std::fprintf(stderr, "nkc: %zu cached, %zu compiled (cache: %s)\n", n - computed, computed,
               s.cache_dir.empty()        ? "none"
               : r.cache.disabled.empty() ? s.cache_dir.c_str()
                                          : "unusable");
}

// The outputs, unless every material came from the cache and the folder still holds, byte for byte, what the
// same compile wrote there last time (material_cache.h, the outputs stamp): then they are only touched.
nk::StageTimes write_or_keep_outputs(const nk::CompileResult& r, const nk::CompileSettings& s, bool verbose) {
  if (nk::outputs_current(s.cache_dir, r.cache.compile_key, s.out_dir, s.threads)) {
    if (!s.depfile.empty())
      nk::write_text_atomically(
          s.depfile, nk::depfile_text((std::filesystem::path(s.out_dir) / "manifest.json").string(), r.inputs));
    if (verbose) std::fprintf(stderr, "nkc: %s/ already holds these outputs: kept\n", s.out_dir.c_str());
    return {};
  }
  nk::StageTimes times = nk::write_outputs(r, s);
  try {
    nk::stamp_outputs(s.cache_dir, r.cache.compile_key, s.out_dir);
  } catch (const std::exception& e) {
    if (verbose) std::fprintf(stderr, "nkc: cache: outputs not stamped: %s\n", e.what());
  }
  return times;
}

int run_compile(nk::CompileSettings s, bool verbose) {
  s.catalog = nk::locate_default(s.catalog);
  s.cie_catalog = nk::locate_default(s.cie_catalog);
  nk::remove_stale_staging(s.out_dir);  // what a killed earlier run left, whether this one succeeds or not
  const auto start = std::chrono::steady_clock::now();
  const nk::CompileResult r = nk::compile_catalog(s);
  report_cache(r, s, verbose);
  for (const auto& w : r.warnings) std::fprintf(stderr, "nkc: warning: %s\n", w.c_str());
  if (!r.failures.empty()) {
    for (const auto& f : r.failures) std::fprintf(stderr, "nkc: error: %s\n", f.c_str());
    std::fprintf(stderr,
                 "nkc: %zu of %zu materials failed; nothing was written, the previous outputs in %s are intact\n",
                 r.failures.size(), r.failures.size() + r.materials.size(), s.out_dir.c_str());
    return 1;
  }
  nk::StageTimes times = r.times;
  times.add(write_or_keep_outputs(r, s, verbose));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (verbose) print_stages(times, ms / 1e3);
  std::printf("%-12s %-36s %-26s %-26s %s\n", "material", "dataset", "F0 (linear RGB)", "F82", "max|dR0|");
  for (const auto& m : r.materials)
    std::printf("%-12s %-36s %.3f %.3f %.3f        %.3f %.3f %.3f        %s\n", m.entry.name.c_str(),
                m.table.source.c_str(), m.f0[0], m.f0[1], m.f0[2], m.f82[0], m.f82[1], m.f82[2],
                m.r0.rows_checked ? std::to_string(m.r0.max_abs_dr).substr(0, 6).c_str() : "-");
  std::printf("nkc: %zu materials, %d angles, %s, %s, linear %s -> %s/ in %.0f ms\n", r.materials.size(), s.angles,
              nk::to_string(s.param).c_str(), s.illuminant.c_str(), s.space.c_str(), s.out_dir.c_str(), ms);
  return 0;
}

int run_info(const std::string& file, const std::string& data_dir) {
  std::string path = file;
  if (!std::filesystem::exists(path)) path = nk::resolve_data_file(file, nk::data_search_path(data_dir));
  const nk::NkTable t = nk::load_dataset(path);
  std::printf("file:        %s\nformat:      %s\nunit:        %s\nrows:        %zu\nrange:       %.2f - %.2f nm\n",
              path.c_str(), t.format.c_str(), t.unit.c_str(), t.rows.size(), t.min_nm(), t.max_nm());
  std::printf("covers 360-830 nm: %s\ncitation:    %s\ndescription: %s\n",
              t.min_nm() <= 360 && t.max_nm() >= 830 ? "yes" : "no", t.citation.c_str(), t.description.c_str());
  for (const auto& w : t.warnings) std::printf("warning:     %s\n", w.c_str());
  std::printf("\n%12s %10s %10s %10s  line\n", "lambda_nm", "n", "k", "R(th=0)");
  for (size_t i = 0; i < t.rows.size(); i += std::max<size_t>(1, t.rows.size() / 8)) {
    const auto& r = t.rows[i];
    std::printf("%12.3f %10.4f %10.4f %10s  %d\n", r.wavelength_nm, r.n, r.k,
                r.r0 ? std::to_string(*r.r0).substr(0, 6).c_str() : "-", r.line);
  }
  return 0;
}

// `nkc report` and `nkc film-report` render swatches and read manifests with the renderer, which nkc does not
// link: they are the program nkreport beside nkc, run in nkc's place with the same arguments.
int forward_to_nkreport(char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string tool = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "nkreport";
  argv[0] = const_cast<char*>(tool.c_str());
  execv(tool.c_str(), argv);
  std::fprintf(stderr, "nkc: error: %s needs nkreport beside nkc (%s): %s\n", argv[1], tool.c_str(),
               std::strerror(errno));
  return 1;
}

struct CompileCommand {
  nk::CompileSettings s;
  std::string param = nk::to_string(nk::Recipe{}.param), interp = nk::to_string(nk::Recipe{}.interpolation),
              extrap = nk::to_string(nk::Recipe{}.extrapolation);
  std::vector<int> rough_size{nk::Recipe{}.rough_mu, nk::Recipe{}.rough_r};
  bool no_cache = false, verbose = false;
};

CLI::App* add_compile_command(CLI::App& app, CompileCommand& c) {
  using namespace nk::cli;
  nk::CompileSettings& s = c.s;
  auto* cmd = app.add_subcommand("compile", "compile every material of the catalog into LUTs");
  cmd->add_option("--catalog", s.catalog, "material catalog (JSON)")->capture_default_str();
  cmd->add_option("--cie", s.cie_catalog, "colorimetry catalog (JSON): observer and illuminants")
      ->capture_default_str();
  cmd->add_option("--data-dir", s.data_dir, "root of the datasets (first in the search path)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", s.out_dir, "output folder")->capture_default_str();
  cmd->add_option("--angles", s.angles, "LUT entries from normal to grazing")
      ->capture_default_str()
      ->check(range(2, nk::kMaxAngles));
  cmd->add_option("--param", c.param, "LUT spacing: uniform in cos theta, or in theta")
      ->capture_default_str()
      ->check(one_of(nk::angle_param_names()));
  cmd->add_option("--illuminant", s.illuminant, "illuminant from the colorimetry catalog (D65, E, A)")
      ->capture_default_str();
  cmd->add_option("--space", s.space, "linear RGB output space")
      ->capture_default_str()
      ->check(CLI::IsMember(nk::color_space_names()));
  cmd->add_option("--ambient-ior", s.ambient_ior, "real index of the medium light arrives from (1.33: water)")
      ->capture_default_str()
      ->check(positive())
      ->check(range(0.0, nk::kMaxAmbientIor));
  const nk::WavelengthGrid g;
  cmd->add_option("--step", s.grid.step_nm,
                  fmt::format("wavelength step of the integral in nm (must divide {:g}, the {:g}-{:g} nm range)",
                              g.end_nm - g.start_nm, g.start_nm, g.end_nm))
      ->capture_default_str()
      ->check(range(nk::kMinStepNm, g.end_nm - g.start_nm));
  cmd->add_option("--interpolate", c.interp, "resample n, k linearly in wavelength or in photon energy")
      ->capture_default_str()
      ->check(one_of(nk::interpolation_names()));
  cmd->add_option("--extrapolate", c.extrap, "outside a dataset's range: none (error) or clamp (hold end values)")
      ->capture_default_str()
      ->check(one_of(nk::extrapolation_names()));
  cmd->add_option("--depfile", s.depfile, "also write a Make/Ninja depfile: the manifest depends on every file read")
      ->check(CLI::Validator(
          [](const std::string& p) {
            const auto dir = std::filesystem::absolute(p).parent_path();
            return std::filesystem::is_directory(dir) ? std::string() : "folder " + dir.string() + " does not exist";
          },
          "FILE in an existing folder"));
  cmd->add_option("--rough-size", c.rough_size,
                  "rough-metal tables: entries along mu and along r = sqrt(alpha) (GGX alpha = r^2)")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str()
      ->check(range(2, nk::kMaxRoughEntries));
  cmd->add_option("--threads", s.threads, "worker threads (0: all cores); outputs do not depend on it")
      ->capture_default_str()
      ->check(threads());
  auto* cache = cmd->add_option("--cache", s.cache_dir,
                                "per-material cache folder: unchanged materials are read, not computed (default: "
                                "<out>.nkc-cache beside the output folder)");
  cmd->add_flag("--no-cache", c.no_cache, "compute every material; read and write no cache")->excludes(cache);
  cmd->add_flag("--verbose", c.verbose, "say per material whether it was cached or compiled, and the CPU time of every stage (parse, resample, LUT, ...), on stderr");
  return cmd;
}

int run_compile_command(CompileCommand c) {
  c.s.rough_mu = c.rough_size[0], c.s.rough_r = c.rough_size[1];
  c.s.param = nk::angle_param_from_string(c.param);
  c.s.interpolation = nk::interpolation_from_string(c.interp);
  c.s.extrapolation = nk::extrapolation_from_string(c.extrap);
  if (c.no_cache)
    c.s.cache_dir.clear();
  else if (c.s.cache_dir.empty())
    c.s.cache_dir = default_cache_dir(c.s.out_dir);
  if (!c.s.cache_dir.empty() && inside(c.s.cache_dir, c.s.out_dir))
    throw std::invalid_argument("--cache " + c.s.cache_dir + ": the cache cannot be in the output folder " +
                                c.s.out_dir + " (the folder is staged and swapped whole): put it beside it");
  return run_compile(c.s, c.verbose);
}

struct InfoCommand {
  std::string file, data_dir;
};

CLI::App* add_info_command(CLI::App& app, InfoCommand& c) {
  auto* cmd = app.add_subcommand("info", "describe a dataset: unit, range, rows, citation, a few rows");
  cmd->add_option("file", c.file, "dataset (.nk or .yml), a path or relative to the data root")->required();
  cmd->add_option("--data-dir", c.data_dir, "root of the datasets");
  return cmd;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "report" || std::string(argv[1]) == "film-report"))
    return forward_to_nkreport(argv);
  CLI::App app{"nkc: compile measured complex refractive indices (n + ik) into RGB Fresnel reflectance LUTs"};
  app.footer(
      "Examples:\n"
      "  nkc compile                                  # the catalog nk_data/catalog.json -> generated/\n"
      "  nkc compile --out /tmp/lut --angles 256 --param theta\n"
      "  nkc compile --illuminant A --space acescg --ambient-ior 1.33   # tungsten light, metals under water\n"
      "  nkc info nk/freesnell/au.nk                  # what a dataset holds\n"
      "  nkc report                                   # plots, swatches and model errors -> out/report/index.html\n"
      "  nkc film-report                              # coated metals: ramps and RGB thin-film shortcuts -> "
      "out/film_report/\n"
      "  nkc compensation --roughness 0.5,1           # multiple-scattering shortcuts against the random walk\n"
      "  nkc rgb-cost                                 # what RGB products cost at 2-4 bounces, per space\n"
      "Datasets are found through --data-dir, then $NKC_DATA_DIR, then ../shared/data beside the repository.");
  app.require_subcommand(1);
  CompileCommand compile;
  add_compile_command(app, compile);
  InfoCommand info;
  CLI::App* info_cmd = add_info_command(app, info);
  nk::CompensationReportOptions comp;  // nkc compensation: tools/reports/compensation_report.h
  CLI::App* comp_cmd = nk::add_compensation_command(app, comp);
  nk::RgbCostOptions rgb_cost;  // nkc rgb-cost: tools/reports/rgb_cost_report.h
  CLI::App* rgb_cost_cmd = nk::add_rgb_cost_command(app, rgb_cost);
  CLI11_PARSE(app, argc, argv);
  try {
    if (*info_cmd) return run_info(info.file, info.data_dir);
    if (*comp_cmd) {
      comp.manifest = nk::locate_default(comp.manifest);
      return nk::run_compensation(comp);
    }
    if (*rgb_cost_cmd) {
      rgb_cost.manifest = nk::locate_default(rgb_cost.manifest);
      rgb_cost.scenes = nk::locate_default(rgb_cost.scenes);
      return nk::run_rgb_cost(rgb_cost);
    }
    return run_compile_command(compile);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkc: error: %s\n", e.what());
    return 1;
  }
}
