#include "compile_catalog.h"

#include <cmath>
#include <optional>
#include <filesystem>

#include "atomic_file.h"
#include "data_path.h"
#include "dataset.h"
#include "gpu_outputs.h"
#include "input_error.h"
#include "parallel.h"
#include "rough_tables.h"
#include "sha256.h"
#include "text_format.h"

namespace nk {

namespace {

// The outputs name a dataset by its catalog path, never by this machine's absolute one (warnings included).
void relabel(NkTable& t, const std::string& path, const std::string& as) {
  t.source = as;
  for (std::string& w : t.warnings)
    if (w.compare(0, path.size(), path) == 0) w = as + w.substr(path.size());
}

// The film over the substrate, on the recipe's grid, with entry counts searched for kFilmDeltaE.
FilmTables compile_film(const FilmSpec& f, const std::string& path, const Resampled& substrate, const Colorimetry& c,
                        const Recipe& s) {
  FilmTables t;
  t.table = load_dataset(path);
  t.sha256 = sha256_file(path);
  const Resampled film = resample(t.table, s.grid, s.interpolation, s.extrapolation);
  relabel(t.table, path, f.dataset);
  FilmSearch search;
  search.max_delta_e = kFilmDeltaE, search.max_mu_count = kFilmMaxMu, search.max_d_count = kFilmMaxD;
  FilmThicknessChoice choice = film_thickness_count(film_spectrum(substrate, film, s.grid, s.ambient_ior), c,
                                                    FilmAxes{33, f.d_min_nm, f.d_max_nm, 0}, 1, search);
  t.axes = choice.axes, t.rgb = std::move(choice.table), t.error = choice.error, t.met = choice.met;
  return t;
}

}  // namespace

MaterialLut compile_material(const CatalogEntry& e, const std::string& path, const Colorimetry& c, const Recipe& s,
                             int threads) {
  MaterialLut m;
  m.entry = e;
  m.table = load_dataset(path);
  m.sha256 = sha256_file(path);
  m.nk = resample(m.table, s.grid, s.interpolation, s.extrapolation);  // an error names the file as found
  relabel(m.table, path, e.dataset);
  const auto media = media_on_grid(m.nk, s.ambient_ior);
  m.rgb = compile_lut(media, c, s.param, s.angles, threads);
  m.f0 = spectral_rgb(media, c, 1.0);
  m.f82 = spectral_rgb(media, c, std::cos(82 * M_PI / 180));
  // 1e-6 of slack keeps the rounding of white at grazing incidence (1 ± 1e-16) from counting as out of gamut.
  for (const Vec3& v : m.rgb)
    for (double x : v) m.negative += x<-1e-6, m.above_one += x> 1 + 1e-6;
  m.r0 = validate_r0(m.table, s.grid);
  m.models = evaluate_cheap_models(media, m.nk, c, s.grid, s.ambient_ior);
  return m;
}

CompileResult compile_catalog(const CompileSettings& s, const std::function<void(const std::string&)>& progress) {
  validate(s);
  const auto roots = data_search_path(s.data_dir);
  const Catalog catalog = load_catalog(s.catalog);
  CompileResult r{s, load_colorimetry(s.cie_catalog, roots, s.grid, s.illuminant, color_space(s.space)), {}, {}, {}, {},
                  {}};
  r.recipe.observer = r.colorimetry.observer.name;
  r.albedo = albedo_tables(s);
  const AlbedoGrid grid = make_albedo_grid(s.rough_mu, s.rough_r);  // the quadrature nodes, shared by every metal
  // Materials are compiled in parallel, one per worker (each LUT on one thread), then gathered in
  // catalog order: the outputs are the same whatever the number of workers.
  const size_t n = catalog.materials.size();
  std::vector<std::optional<MaterialLut>> done(n);
  std::vector<std::string> errors(n), paths(n), film_paths(n);
  parallel_for(n, s.threads, [&](size_t i) {
    const CatalogEntry& e = catalog.materials[i];
    try {
      paths[i] = resolve_catalog_file(s.catalog, e.dataset, roots);
      done[i] = compile_material(e, paths[i], r.colorimetry, r.recipe);
      if (e.film) {
        film_paths[i] = resolve_catalog_file(s.catalog, e.film->dataset, roots);
        done[i]->film = compile_film(*e.film, film_paths[i], done[i]->nk, r.colorimetry, r.recipe);
      }
      done[i]->rough = compile_rough(media_on_grid(done[i]->nk, s.ambient_ior), done[i]->rgb, r.recipe, r.colorimetry,
                                     grid, r.albedo);
    } catch (const std::exception& ex) {
      errors[i] = e.name + ": " + ex.what();
    }
  });

  r.inputs = r.colorimetry.files;
  r.inputs.insert(r.inputs.begin(), s.catalog);
  for (size_t i = 0; i < n; ++i)
    for (const std::string& p : {paths[i], film_paths[i]})
      if (!p.empty()) r.inputs.push_back(p);
  for (size_t i = 0; i < n; ++i) {
    const CatalogEntry& e = catalog.materials[i];
    if (progress) progress(e.name);
    if (!done[i]) {
      r.failures.push_back(errors[i]);
      continue;
    }
    MaterialLut& m = *done[i];
    for (const std::string& w : m.table.warnings) r.warnings.push_back(e.name + ": " + w);
    if (!m.r0.warned_lines.empty())
      r.warnings.push_back(fmt::format(
          "{}: {}: computed R(0) differs from the R(th=0) column by more than {:.3f} (max {:.4f} at line {}) on lines "
          "{}{}",
          e.name, e.dataset, kR0WarnThreshold, m.r0.max_abs_dr, m.r0.max_line, join(m.r0.warned_lines),
          m.r0.inconsistent ? "; most rows disagree: the file is INCONSISTENT (its n, k are not those of its R column)"
                            : ""));
    if (m.film) {
      for (const std::string& w : m.film->table.warnings) r.warnings.push_back(e.name + ": film: " + w);
      if (!m.film->met)
        r.warnings.push_back(
            fmt::format("{}: film table {} x {} is within ΔE00 {:.2f} of the exact integral, above the target {} "
                        "(worst at mu {:.3f}, d {:.1f} nm): "
                        "the entry caps ({} angles, {} thicknesses) were reached",
                        e.name, m.film->axes.mu_count, m.film->axes.d_count, m.film->error.worst, kFilmDeltaE,
                        m.film->error.worst_mu, m.film->error.worst_d_nm, kFilmMaxMu, kFilmMaxD));
    }
    if (m.nk.clamped > 0)
      r.warnings.push_back(e.name + ": " + std::to_string(m.nk.clamped) + " grid wavelengths outside " + e.dataset +
                           " were filled by clamping");
    r.materials.push_back(std::move(m));
  }
  return r;
}

std::string depfile_text(const std::string& target, const std::vector<std::string>& inputs) {
  auto escape = [](const std::string& p) {
    std::string out;
    for (char c : p) {
      if (c == ' ' || c == '#') out += '\\';
      if (c == '$') out += '$';
      out += c;
    }
    return out;
  };
  std::string text = escape(target) + ":";
  for (const std::string& p : inputs)
    text += " \\\n  " + escape(std::filesystem::absolute(p).lexically_normal().string());
  return text + "\n";
}

void write_outputs(const CompileResult& r, const CompileSettings& s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(s.out_dir, ec);
  if (!fs::is_directory(s.out_dir)) throw std::runtime_error(s.out_dir + ": cannot create the output folder");
  auto out = [&](const std::string& name) { return (fs::path(s.out_dir) / name).string(); };
  StagedWrites files;
  files.write_text(out("nk_lut.h"), kLookupHeader);
  for (const MaterialLut& m : r.materials) {
    files.write_text(out(m.entry.name + ".h"), cpp_header(m, r.recipe));
    files.write_text(out(m.entry.name + ".csv"), lut_csv(m, r.recipe));
  }
  files.write_text(out("metals.h"), catalog_header(r));
  files.write_text(out("nk_ggx_albedo.h"), albedo_header(r));
  for (const MaterialLut& m : r.materials) {
    files.write_text(out(m.entry.name + "_rough.csv"), rough_csv(m, r));
    if (!m.film) continue;
    files.write_text(out(m.entry.name + "_film.csv"), film_csv(m));
    files.write(out(m.entry.name + "_film.exr"),
                [&](const std::string& tmp) { write_film_exr(tmp, out(m.entry.name + "_film.exr"), m, r); });
  }
  files.write(out("metals_rough.exr"),
              [&](const std::string& tmp) { write_rough_exr(tmp, out("metals_rough.exr"), r); });
  files.write_text(out("example_lookup.cpp"), example_program());
  files.write(out("metals.exr"), [&](const std::string& tmp) { write_exr_atlas(tmp, out("metals.exr"), r); });
  gpu::write_gpu_outputs(files, s.out_dir,
                         r);  // lib/gpu: half textures (EXR, KTX2), GLSL/HLSL includes, MaterialX presets
  files.write_text(out("manifest.json"), manifest_json(r, s.out_dir));
  if (!s.depfile.empty()) files.write_text(s.depfile, depfile_text(out("manifest.json"), r.inputs));
  files.commit();
}

}  // namespace nk
