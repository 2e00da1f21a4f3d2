// The CSV tables: per material its LUT (<name>.csv), its rough-metal E_F (<name>_rough.csv) and, when
// coated, its film table (<name>_film.csv).
#include <cmath>
#include <filesystem>

#include "outputs.h"
#include "text_support.h"

namespace nk {
namespace {

std::string lut_csv(const CompiledMaterial& m, const Recipe& s) {
  std::string out = "theta_deg,cos_theta,r,g,b\n";
  for (int i = 0; i < s.angles; ++i) {
    const double c = lut_cos_theta(s.param, i, s.angles);
    const Vec3& v = m.rgb[i];
    append_num(out, "%.10g", std::acos(c) * 180 / M_PI), out += ',', append_num(out, "%.10g", c), out += ',';
    append_floats(out, v, ","), out += '\n';
  }
  return out;
}

std::string rough_csv(const CompiledMaterial& m, const CompileResult& r) {
  const AlbedoTables& a = r.albedo;
  std::string out = "r,alpha,mu,e,e_f_r,e_f_g,e_f_b\n";
  for (int i = 0; i < a.r_count; ++i)
    for (int j = 0; j < a.mu_count; ++j) {
      const double rr = static_cast<double>(i) / (a.r_count - 1), mu = static_cast<double>(j) / (a.mu_count - 1);
      const Vec3& v = m.rough.e_f[i * a.mu_count + j];
      for (double x : {rr, rr * rr, mu}) append_num(out, "%.10g", x), out += ',';
      append_num(out, "%.9g", static_cast<float>(a.e[i * a.mu_count + j])), out += ',';
      append_floats(out, v, ","), out += '\n';
    }
  return out;
}

std::string film_csv(const CompiledMaterial& m) {
  const FilmTables& f = *m.film;
  std::string out = "thickness_nm,theta_deg,cos_theta,r,g,b\n";
  for (int j = 0; j < f.axes.d_count; ++j)
    for (int i = 0; i < f.axes.mu_count; ++i) {
      const double mu = film_axis_mu(f.axes, i);
      for (double x : {film_axis_d(f.axes, j), std::acos(mu) * 180 / M_PI, mu}) append_num(out, "%.10g", x), out += ',';
      append_floats(out, f.rgb[static_cast<size_t>(j) * f.axes.mu_count + i], ","), out += '\n';
    }
  return out;
}

}  // namespace

void write_csv_tables(StagedWrites& files, const std::string& dir, const CompileResult& r) {
  auto out = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  for (const CompiledMaterial& m : r.materials) {
    files.write_text(out(m.entry.name + ".csv"), lut_csv(m, r.recipe));
    files.write_text(out(m.entry.name + "_rough.csv"), rough_csv(m, r));
    if (m.film) files.write_text(out(m.entry.name + "_film.csv"), film_csv(m));
  }
}

}  // namespace nk
