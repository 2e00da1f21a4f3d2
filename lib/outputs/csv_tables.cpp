// The CSV tables: per material its LUT (<name>.csv), its rough-metal E_F (<name>_rough.csv) and, when
// coated, its film table (<name>_film.csv).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "outputs.h"
#include "text_support.h"

namespace nk {
namespace {

// The columns before a row's values are the same for every material (the LUT's angles, the rough grid's r, α,
// μ and E) or every row (a film's angles): printed once, copied per row.
std::vector<std::string> lut_axis(const Recipe& s) {
  std::vector<std::string> rows(static_cast<size_t>(s.angles));
  for (int i = 0; i < s.angles; ++i) {
    const double c = lut_cos_theta(s.param, i, s.angles);
    std::string& out = rows[static_cast<size_t>(i)];
    append_num(out, "%.10g", std::acos(c) * 180 / M_PI), out += ',', append_num(out, "%.10g", c), out += ',';
  }
  return rows;
}

std::vector<std::string> rough_axis(const AlbedoTables& a) {
  std::vector<std::string> rows;
  for (int i = 0; i < a.r_count; ++i)
    for (int j = 0; j < a.mu_count; ++j) {
      const double rr = static_cast<double>(i) / (a.r_count - 1), mu = static_cast<double>(j) / (a.mu_count - 1);
      std::string out;
      for (double x : {rr, rr * rr, mu}) append_num(out, "%.10g", x), out += ',';
      append_num(out, "%.9g", static_cast<float>(a.e[i * a.mu_count + j])), out += ',';
      rows.push_back(std::move(out));
    }
  return rows;
}

// A table's CSV: the header, then per row its axis columns and its three values.
std::string values_csv(const char* header, const std::vector<std::string>& axis, const std::vector<Vec3>& values) {
  std::string out = header;
  out.reserve(axis.size() * (axis.empty() ? 0 : axis[0].size() + 36));
  for (size_t i = 0; i < axis.size(); ++i) out += axis[i], append_floats(out, values[i], ","), out += '\n';
  return out;
}

std::string film_csv(const CompiledMaterial& m) {
  const FilmTables& f = *m.film;
  std::vector<std::string> angle(static_cast<size_t>(f.axes.mu_count));
  for (int i = 0; i < f.axes.mu_count; ++i) {
    const double mu = film_axis_mu(f.axes, i);
    for (double x : {std::acos(mu) * 180 / M_PI, mu})
      append_num(angle[static_cast<size_t>(i)], "%.10g", x), angle[static_cast<size_t>(i)] += ',';
  }
  std::string out = "thickness_nm,theta_deg,cos_theta,r,g,b\n", d;
  for (int j = 0; j < f.axes.d_count; ++j) {
    d.clear(), append_num(d, "%.10g", film_axis_d(f.axes, j)), d += ',';
    for (int i = 0; i < f.axes.mu_count; ++i) {
      out += d, out += angle[static_cast<size_t>(i)];
      append_floats(out, f.rgb[static_cast<size_t>(j) * f.axes.mu_count + i], ","), out += '\n';
    }
  }
  return out;
}

}  // namespace

void write_csv_tables(StagedWrites& files, const std::string& dir, const CompileResult& r) {
  auto out = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  const std::vector<std::string> lut = lut_axis(r.recipe), rough = rough_axis(r.albedo);
  for (const CompiledMaterial& m : r.materials) {
    files.write_text(out(m.entry.name + ".csv"), values_csv("theta_deg,cos_theta,r,g,b\n", lut, m.rgb));
    files.write_text(out(m.entry.name + "_rough.csv"),
                     values_csv("r,alpha,mu,e,e_f_r,e_f_g,e_f_b\n", rough, m.rough.e_f));
    if (m.film) files.write_text(out(m.entry.name + "_film.csv"), film_csv(m));
  }
}

}  // namespace nk
