// nksampling: the hemisphere-integration bench. Estimates cosine-weighted integrals with closed forms
// (a smooth polynomial in cos θ, spherical-cap lights of several sizes and elevations, a discontinuous
// half-space) with every sampler at N from 16 to 1024 over many randomisations; prints RMSE and the
// convergence slope per sampler, writes out/sampling/{results.csv,error_vs_n.png}, and measures what
// prefixes of a capitulum set cost (natural and bit-reversed order) against Sobol's prefixes.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "cli_checks.h"
#include "gnuplot.h"
#include "image_compare.h"
#include "sampler.h"
#include "warp.h"
#include "numbers.h"

namespace {

using nkr::P2;
using nkr::V3;

struct Integrand {
  std::string name;
  std::function<double(V3)> f;
  double exact;  // E[f] under the cosine-weighted density cos θ / π
};

// A cap of half-angle a centred at polar angle c, fully above the horizon: ∫cap cos θ dω / π = sin²a cos c.
Integrand cap(double a_deg, double c_deg) {
  const double a = a_deg * nk::kPi / 180, c = c_deg * nk::kPi / 180;
  const V3 axis{static_cast<float>(std::sin(c)), 0, static_cast<float>(std::cos(c))};
  const float cos_a = static_cast<float>(std::cos(a));
  return {fmt::format("cap {:g} deg at {:g} deg", a_deg, c_deg),
          [=](V3 w) { return nkr::dot(w, axis) >= cos_a ? 1.0 : 0.0; }, std::sin(a) * std::sin(a) * std::cos(c)};
}

std::vector<Integrand> integrands() {
  // Under cos θ / π, E[z^k] = 2/(k + 2). The cosine-weighted hemisphere projects to the uniform disk, so
  // E[x > 0.3] is the disk segment's area over π: (acos 0.3 − 0.3 √(1 − 0.09)) / π.
  return {{"polynomial z^3 + z/2", [](V3 w) { return double(w.z) * w.z * w.z + 0.5 * w.z; }, 2.0 / 5 + 1.0 / 3},
          cap(30, 45),
          cap(10, 30),
          cap(5, 80),
          {"half-space x > 0.3", [](V3 w) { return w.x > 0.3f ? 1.0 : 0.0; },
           (std::acos(0.3) - 0.3 * std::sqrt(0.91)) / nk::kPi}};
}

struct Variant {
  std::string label, sampler;
  nkr::SamplerOptions options;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  for (const auto& s : nkr::sampler_names())
    if (s != "capitulum-sobol") v.push_back({s, s, {}});  // its first dimension is Sobol's: a copy here
  nkr::SamplerOptions o;
  o.capitulum = nkr::CapitulumRandomisation::rotate;
  v.push_back({"capitulum-rotate", "capitulum", o});
  o.capitulum = nkr::CapitulumRandomisation::offset;
  v.push_back({"capitulum-offset", "capitulum", o});
  o.capitulum = nkr::CapitulumRandomisation::none;
  v.push_back({"capitulum-none", "capitulum", o});
  return v;
}

// RMSE and bias over `trials` randomisations of the first `m` points of an n-point set.
std::pair<double, double> error(const Variant& v, const Integrand& g, int n, int m, int trials) {
  auto s = nkr::make_sampler(v.sampler, 11, v.options);
  double se = 0, sum = 0;
  for (int t = 0; t < trials; ++t) {
    double est = 0;
    for (int i = 0; i < m; ++i) {
      s->start(t, 0, i, n);
      est += g.f(nkr::square_to_cosine_hemisphere(s->next2()));
    }
    est = est / m - g.exact;
    se += est * est, sum += est;
  }
  return {std::sqrt(se / trials), sum / trials};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nksampling: hemisphere integration with every sampler, against closed forms"};
  int trials = 400;
  std::string out = "out/sampling";
  app.add_option("--trials", trials, "randomisations per N")->capture_default_str()->check(nk::cli::range(2, 1000000));
  app.add_option("--out", out, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out);

  const std::vector<int> ns{16, 32, 50, 64, 100, 128, 256, 500, 512, 1000, 1024};
  const auto gs = integrands();
  const auto vs = variants();
  std::ofstream csv(out + "/results.csv");
  csv << "integrand,sampler,n,rmse,bias\n";
  std::map<std::string, std::map<std::string, std::vector<double>>> table;  // integrand → variant → RMSE per N
  for (const auto& g : gs) {
    std::printf("\n%s (exact %.6f): RMSE\n%-18s", g.name.c_str(), g.exact, "sampler");
    for (int n : ns) std::printf(" %9d", n);
    std::printf("   slope\n");
    for (const auto& v : vs) {
      std::printf("%-18s", v.label.c_str());
      std::vector<double> e;
      for (int n : ns) {
        const auto [rmse, bias] = error(v, g, n, n, trials);
        e.push_back(std::max(rmse, 1e-12));
        csv << '"' << g.name << "\"," << v.label << ',' << n << ',' << rmse << ',' << bias << '\n';
        std::printf(" %9.2e", rmse);
        std::fflush(stdout);
      }
      table[g.name][v.label] = e;
      std::printf("   %6.3f\n", nkr::loglog_slope(std::vector<double>(ns.begin(), ns.end()), e));
    }
  }
  csv.close();

  // Progressive use: the first m of an n-point set, against a set built for m.
  std::printf("\nPrefixes (n = 256 built, first m used), %s and %s: RMSE / bias\n", gs[0].name.c_str(),
              gs[1].name.c_str());
  nkr::SamplerOptions natural, reversed;
  natural.pad = false, reversed.pad = false, reversed.order = nkr::VisitOrder::bit_reversed;
  const std::vector<std::pair<std::string, Variant>> prefix{{"capitulum natural", {"", "capitulum", natural}},
                                                            {"capitulum bit-reversed", {"", "capitulum", reversed}},
                                                            {"sobol", {"", "sobol", natural}}};
  for (int m : {64, 128}) {
    for (const auto& g : {gs[0], gs[1]}) {
      const auto built = error({"", "capitulum", {}}, g, m, m, trials);
      std::printf("  m = %3d  %-22s built for m: %.2e / %+.1e", m, g.name.c_str(), built.first, built.second);
      for (const auto& [label, v] : prefix) {
        const auto [r, b] = error(v, g, 256, m, trials);
        std::printf(" | %s %.2e / %+.1e", label.c_str(), r, b);
      }
      std::printf("\n");
    }
  }

  // The plot: one panel per integrand, RMSE against N, log-log.
  std::string script = "set terminal pngcairo size 1500,900 font ',10'\nset output '" + out +
                       "/error_vs_n.png'\nset multiplot layout 2,3\n"
                       "set logscale xy\nset xrange [12:1400]\nset xlabel 'N (points)'\nset ylabel 'RMSE'\nset key "
                       "bottom left font ',8'\nset grid\n";
  for (const auto& g : gs) {
    script += "set title '" + g.name + "'\nplot ";
    int k = 0;
    for (const auto& v : vs) {
      script += std::string(k ? ", " : "") + "'-' using 1:2 with linespoints title '" + v.label + "'";
      ++k;
    }
    script += "\n";
    for (const auto& v : vs) {
      for (size_t i = 0; i < ns.size(); ++i)
        script += std::to_string(ns[i]) + " " + std::to_string(table[g.name][v.label][i]) + "\n";
      script += "e\n";
    }
  }
  script += "unset multiplot\n";
  try {
    nkr::run_gnuplot(script);
    std::printf("\nnksampling: wrote %s/results.csv and %s/error_vs_n.png\n", out.c_str(), out.c_str());
  } catch (const std::exception& e) {
    std::printf("\nnksampling: wrote %s/results.csv; no plot: %s\n", out.c_str(), e.what());
  }
  return 0;
}
