#include "compile_catalog.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "data_path.h"
#include "dataset.h"
#include "material_cache.h"
#include "parallel.h"
#include "sha256.h"
#include "text_format.h"

namespace nk {

namespace {

// Every part of one catalog entry, or an exception: the material exists only once all of them have.
CompiledMaterial compile_entry(const CatalogEntry& e, const std::string& path, const std::string& film_path,
                               const Colorimetry& c, const Recipe& s, const LutNodes& nodes, const AlbedoTables& albedo,
                               int threads) {
  MaterialLut lut = compile_material(e, path, c, s);
  std::optional<FilmTables> film;
  if (e.film) film = compile_film(*e.film, film_path, lut.nk, c, s, lut.times, threads);
  StageTimer t(lut.times, "rough");
  RoughTables rough = compile_rough(media_on_grid(lut.nk, s.ambient_ior), lut.rgb, s, c, nodes, albedo);
  t.stop();
  return CompiledMaterial(std::move(lut), std::move(rough), std::move(film));
}

// What a compiled material's inputs warn about, each message led by the material's name.
void add_warnings(const CompiledMaterial& m, std::vector<std::string>& out) {
  const CatalogEntry& e = m.entry;
  for (const std::string& w : m.table.warnings) out.push_back(e.name + ": " + w);
  if (!m.r0.warned_lines.empty())
    out.push_back(fmt::format(
        "{}: {}: computed R(0) differs from the R(th=0) column by more than {:.3f} (max {:.4f} at line {}) on lines "
        "{}{}",
        e.name, e.dataset, kR0WarnThreshold, m.r0.max_abs_dr, m.r0.max_line, join(m.r0.warned_lines),
        m.r0.inconsistent ? "; most rows disagree: the file is INCONSISTENT (its n, k are not those of its R column)"
                          : ""));
  if (m.film) {
    for (const std::string& w : m.film->table.warnings) out.push_back(e.name + ": film: " + w);
    if (!m.film->met)
      out.push_back(
          fmt::format("{}: film table {} x {} is within ΔE00 {:.2f} of the exact integral, above the target {} "
                      "(worst at mu {:.3f}, d {:.1f} nm): "
                      "the entry caps ({} angles, {} thicknesses) were reached",
                      e.name, m.film->axes.mu_count, m.film->axes.d_count, m.film->error.worst, kFilmDeltaE,
                      m.film->error.worst_mu, m.film->error.worst_d_nm, kFilmMaxMu, kFilmMaxD));
  }
  if (m.nk.clamped > 0)
    out.push_back(e.name + ": " + std::to_string(m.nk.clamped) + " grid wavelengths outside " + e.dataset +
                  " were filled by clamping");
}

// About what a compile's tables hold at their largest (each material's LUT and rough tables in double, float
// and half copies, a coated one's film table at its caps): no input may ask for more than kMaxTableBytes.
constexpr double kMaxTableBytes = 4e9;
void check_size(const Catalog& c, const Recipe& s) {
  double bytes = 0;
  for (const CatalogEntry& e : c.materials)
    bytes += 48.0 * s.angles + 48.0 * s.rough_mu * s.rough_r + (e.film ? 48.0 * kFilmMaxMu * kFilmMaxD : 0);
  if (bytes > kMaxTableBytes)
    throw std::invalid_argument(fmt::format(
        "{}: {} materials at --angles {} and --rough-size {},{} would need about {:.1f} GB of tables, above the {:.0f} "
        "GB nkc allows: lower --angles or --rough-size, or split the catalog",
        c.path, c.materials.size(), s.angles, s.rough_mu, s.rough_r, bytes / 1e9, kMaxTableBytes / 1e9));
}

}  // namespace

CompiledMaterial::CompiledMaterial(MaterialLut lut, RoughTables r, std::optional<FilmTables> f)
    : MaterialLut(std::move(lut)), rough(std::move(r)), film(std::move(f)) {
  if (entry.film.has_value() != film.has_value())
    throw std::logic_error(entry.name + ": a coated material needs its film tables, a bare one has none");
  if (rough.e_f.empty() || rough.f_ms.empty()) throw std::logic_error(entry.name + ": no rough tables");
}

MaterialLut compile_material(const CatalogEntry& e, const std::string& path, const Colorimetry& c, const Recipe& s,
                             int threads) {
  MaterialLut m;
  m.entry = e;
  StageTimer parse(m.times, "parse");
  m.table = load_dataset(path);
  m.sha256 = sha256_file(path);
  parse.stop();
  StageTimer res(m.times, "resample");
  m.nk = resample(m.table, s.grid, s.interpolation, s.extrapolation);  // an error names the file as found
  relabel_dataset(m.table, path, e.dataset);
  res.stop();
  StageTimer lut(m.times, "lut");
  const auto media = media_on_grid(m.nk, s.ambient_ior);
  m.rgb = compile_lut(media, c, s.param, s.angles, threads);
  m.f0 = spectral_rgb(media, c, 1.0);
  m.f82 = spectral_rgb(media, c, std::cos(82 * M_PI / 180));
  // 1e-6 of slack keeps the rounding of white at grazing incidence (1 ± 1e-16) from counting as out of gamut.
  for (const Vec3& v : m.rgb)
    for (double x : v) m.negative += x<-1e-6, m.above_one += x> 1 + 1e-6;
  lut.stop();
  StageTimer check(m.times, "validate");  // R(0) against the file's column, the cheap models' fits
  m.r0 = validate_r0(m.table, s.grid);
  m.models = evaluate_cheap_models(media, m.nk, c, s.grid, s.ambient_ior);
  return m;
}

CompileResult compile_catalog(const CompileSettings& s, const std::function<void(const std::string&)>& progress) {
  validate(s);
  const double setup = thread_cpu_seconds();
  const auto roots = data_search_path(s.data_dir);
  const Catalog catalog = load_catalog(s.catalog);
  check_size(catalog, s);
  CompileResult r;
  r.recipe = s;
  r.colorimetry = load_colorimetry(s.cie_catalog, roots, s.grid, s.illuminant, color_space(s.space));
  r.recipe.observer = r.colorimetry.observer.name;
  r.times.add("parse", thread_cpu_seconds() - setup);  // the catalog and the colorimetry tables
  // The cache (material_cache.h), if asked for and usable: what it holds costs no numerical work.
  const std::optional<MaterialCache> cache = open_cache_if(s.cache_dir, r.recipe, r.colorimetry, r.cache.disabled);
  // The quadrature nodes shared by every metal, made only when the albedo tables or a material need them.
  std::once_flag grid_once, nodes_once;
  AlbedoGrid grid;
  LutNodes nodes;
  auto shared_grid = [&]() -> const AlbedoGrid& {
    std::call_once(grid_once, [&] {
      StageTimer t(r.times, "rough nodes");
      grid = make_albedo_grid(s.rough_mu, s.rough_r, s.threads);
    });
    return grid;
  };
  auto shared_nodes = [&]() -> const LutNodes& {  // the grid's nodes placed in the LUT: the same for every metal
    const AlbedoGrid& g = shared_grid();
    std::call_once(nodes_once, [&] {
      StageTimer t(r.times, "rough nodes");
      nodes = lut_nodes(g, s.param, static_cast<size_t>(s.angles));
    });
    return nodes;
  };
  const auto albedo = [&] {
    const AlbedoGrid& g = shared_grid();
    StageTimer t(r.times, "rough nodes");
    return albedo_tables(g, s.threads);
  };
  std::string albedo_note;
  r.albedo = cache ? cached_albedo(*cache, albedo, albedo_note) : albedo();
  if (!albedo_note.empty()) r.cache.notes.push_back(albedo_note);
  // Materials are compiled in parallel, one per worker (each LUT on one thread), then gathered in
  // catalog order: the outputs are the same whatever the number of workers. The coated ones, many times the
  // work of a bare one, are handed out first and their film search has workers of its own, so that no core
  // idles at the end waiting for one film.
  const size_t n = catalog.materials.size();
  std::vector<size_t> order;
  for (int coated = 1; coated >= 0; --coated)
    for (size_t i = 0; i < n; ++i)
      if (catalog.materials[i].film.has_value() == (coated == 1)) order.push_back(i);
  std::vector<std::optional<CompiledMaterial>> done(n);
  std::vector<std::string> errors(n), paths(n), film_paths(n);
  std::vector<CacheOutcome> outcomes(n);
  parallel_for(n, s.threads, [&](size_t k) {
    const size_t i = order[k];
    const CatalogEntry& e = catalog.materials[i];
    try {
      paths[i] = resolve_catalog_file(s.catalog, e.dataset, roots);
      if (e.film) film_paths[i] = resolve_catalog_file(s.catalog, e.film->dataset, roots);
      auto compile = [&] {
        return compile_entry(e, paths[i], film_paths[i], r.colorimetry, r.recipe, shared_nodes(), r.albedo, s.threads);
      };
      if (cache)
        done[i].emplace(cached_material(*cache, e, {paths[i], film_paths[i]}, compile, outcomes[i]));
      else
        done[i].emplace(compile());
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
    if (!done[i]) {
      r.failures.push_back(errors[i]);
      continue;
    }
    if (progress) progress(done[i]->entry.name);
    const CacheOutcome& o = outcomes[i];
    r.cache.cached.push_back(o.cached);
    r.cache.computed += !o.cached;
    if (!o.note.empty()) r.cache.notes.push_back(catalog.materials[i].name + ": " + o.note);
    add_warnings(*done[i], r.warnings);
    r.times.add(done[i]->times);
    r.materials.push_back(std::move(*done[i]));
  }
  std::vector<std::string> keys;
  for (const CacheOutcome& o : outcomes) keys.push_back(o.key);
  if (cache && r.failures.empty() && std::count(keys.begin(), keys.end(), "") == 0)
    r.cache.compile_key = compile_key(*cache, keys);
  return r;
}

}  // namespace nk
