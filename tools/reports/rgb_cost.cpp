#include "rgb_cost.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "ciede2000.h"

namespace nk {

Vec3 bounce_xyz(const std::vector<double>& r, const TristimulusWeights& w, int n) {
  Vec3 xyz{0, 0, 0};
  for (size_t l = 0; l < r.size(); ++l) {
    const double t = std::pow(r[l], n);
    xyz[0] += t * w.x[l], xyz[1] += t * w.y[l], xyz[2] += t * w.z[l];
  }
  return xyz;
}

std::vector<BounceCase> bounce_cases(const std::string& metal, const std::vector<double>& angles_deg,
                                     const std::vector<std::vector<double>>& spectra, const TristimulusWeights& w,
                                     int max_bounces) {
  std::vector<BounceCase> cases;
  for (size_t a = 0; a < angles_deg.size(); ++a) {
    BounceCase c{metal, angles_deg[a], {}};
    for (int n = 1; n <= max_bounces; ++n) c.xyz.push_back(bounce_xyz(spectra[a], w, n));
    cases.push_back(std::move(c));
  }
  return cases;
}

ProductCost product_cost(const BounceCase& c, int n, const Colorimetry& space) {
  ProductCost p;
  p.exact = mul(space.xyz_to_rgb, c.xyz[n - 1]);
  const Vec3 one = mul(space.xyz_to_rgb, c.xyz[0]);  // what the LUT holds
  for (int ch = 0; ch < 3; ++ch) p.product[ch] = std::pow(one[ch], n);
  p.de00 = delta_e_rgb(p.product, p.exact, space.space);
  return p;
}

CostSummary summarise_cost(const std::vector<BounceCase>& cases, const Colorimetry& space) {
  const int bounces = cases.empty() ? 0 : static_cast<int>(cases[0].xyz.size());
  CostSummary s{space.space.name,
                std::vector<double>(bounces, 0),
                std::vector<double>(bounces, -1),
                std::vector<std::string>(bounces),
                0,
                0};
  int counted = 0;
  for (const auto& c : cases)
    for (int n = 1; n <= bounces; ++n) {
      const double de = product_cost(c, n, space).de00;
      s.mean[n - 1] += de / cases.size();
      if (de > s.max[n - 1]) s.max[n - 1] = de, s.worst[n - 1] = fmt::format("{} at {:g} deg", c.metal, c.angle_deg);
      if (n >= 2 && n <= 4) s.mean_2_to_4 += de, s.max_2_to_4 = std::max(s.max_2_to_4, de), ++counted;
    }
  if (counted) s.mean_2_to_4 /= counted;
  return s;
}

namespace {

using Point = std::array<double, 6>;  // red x, y, green x, y, blue x, y

ColorSpace space_at(const Point& p, const ColorSpace& start) {
  return {"nk-metals", {p[0], p[1]}, {p[2], p[3]}, {p[4], p[5]}, start.white};
}

// A usable space: every primary at y > 0 (xyz_from_chromaticity divides by y) and the white strictly inside the
// triangle, i.e. every primary's scale (the Y row of RGB → XYZ, since each primary's XYZ has Y = 1) positive.
bool valid_space(const ColorSpace& cs) {
  for (const Chromaticity& c : {cs.red, cs.green, cs.blue})
    if (!(c.y > 1e-3)) return false;
  const Mat3 m = rgb_to_xyz(cs);
  for (int j = 0; j < 3; ++j)
    if (!(m[1][j] > 1e-3) || !std::isfinite(m[1][j])) return false;
  return true;
}

// Nelder-Mead on f from x0 with initial steps `step`; returns the best point, adds to `evaluations`.
Point nelder_mead(const std::function<double(const Point&)>& f, const Point& x0, double step, int budget,
                  int& evaluations) {
  constexpr int d = 6;
  std::array<Point, d + 1> x;
  std::array<double, d + 1> fx;
  for (int i = 0; i <= d; ++i) {
    x[i] = x0;
    if (i) x[i][i - 1] += step;
    fx[i] = f(x[i]), ++evaluations;
  }
  auto toward = [](const Point& c, const Point& p, double t) {  // c + t (p − c)
    Point r;
    for (int k = 0; k < d; ++k) r[k] = c[k] + t * (p[k] - c[k]);
    return r;
  };
  for (int it = 0; evaluations < budget; ++it) {
    std::array<int, d + 1> order;
    for (int i = 0; i <= d; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[d], second = order[d - 1];
    if (fx[worst] - fx[best] < 1e-9 * (1 + std::abs(fx[best]))) break;
    Point c{};
    for (int i = 0; i <= d; ++i)
      if (i != worst)
        for (int k = 0; k < d; ++k) c[k] += x[i][k] / d;
    const Point xr = toward(c, x[worst], -1);
    const double fr = f(xr);
    ++evaluations;
    if (fr < fx[best]) {
      const Point xe = toward(c, x[worst], -2);
      const double fe = f(xe);
      ++evaluations;
      fe < fr ? (x[worst] = xe, fx[worst] = fe) : (x[worst] = xr, fx[worst] = fr);
    } else if (fr < fx[second]) {
      x[worst] = xr, fx[worst] = fr;
    } else {
      const Point xc = fr < fx[worst] ? toward(c, xr, 0.5) : toward(c, x[worst], 0.5);
      const double fc = f(xc);
      ++evaluations;
      if (fc < std::min(fr, fx[worst])) {
        x[worst] = xc, fx[worst] = fc;
      } else {  // shrink towards the best
        for (int i = 0; i <= d; ++i)
          if (i != best) x[i] = toward(x[best], x[i], 0.5), fx[i] = f(x[i]), ++evaluations;
      }
    }
  }
  return x[std::min_element(fx.begin(), fx.end()) - fx.begin()];
}

}  // namespace

PrimaryFit optimise_primaries(const std::vector<BounceCase>& cases, const Observer& obs, const Illuminant& ill,
                              const Chromaticity& white, PrimaryNorm norm, int max_evaluations) {
  const ColorSpace named{"nk-metals", {}, {}, {}, white};
  auto objective = [&](const Point& p) {
    const ColorSpace cs = space_at(p, named);
    if (!valid_space(cs)) return std::numeric_limits<double>::infinity();
    const CostSummary s = summarise_cost(cases, make_colorimetry(obs, ill, cs));
    return norm == PrimaryNorm::mean ? s.mean_2_to_4 : s.max_2_to_4;
  };
  PrimaryFit fit;
  Point x{};
  double fx = std::numeric_limits<double>::infinity();
  // Three starts (each with a third of the budget), the best kept: on the shipped catalog all three reach the
  // same minimum, which says it is not an accident of the start.
  const char* starts[] = {"srgb", "rec2020", "acescg"};
  for (int k = 0; k < 3; ++k) {
    const ColorSpace c = color_space(starts[k]);
    Point p{c.red.x, c.red.y, c.green.x, c.green.y, c.blue.x, c.blue.y};
    double fp = objective(p);
    const int budget = max_evaluations * (k + 1) / 3;
    ++fit.evaluations;
    // Restarts with a fresh simplex: Nelder-Mead's simplex can collapse short of a minimum in 6 dimensions.
    for (double step = 0.05; fit.evaluations < budget; step = 0.02) {
      const Point y = nelder_mead(objective, p, step, budget, fit.evaluations);
      const double fy = objective(y);
      ++fit.evaluations;
      if (!(fy < fp - 1e-6)) break;
      p = y, fp = fy;
    }
    fit.from_start.push_back(fp);
    if (fp < fx) x = p, fx = fp;
  }
  fit.space = space_at(x, named);
  const CostSummary s = summarise_cost(cases, make_colorimetry(obs, ill, fit.space));
  fit.mean = s.mean_2_to_4, fit.max = s.max_2_to_4;
  return fit;
}

}  // namespace nk
