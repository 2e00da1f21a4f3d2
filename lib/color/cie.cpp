#include "cie.h"

#include <cmath>

#include "input_error.h"
#include "interpolate.h"
#include "text_fields.h"

namespace nk {

std::vector<std::vector<double>> read_spectral_csv(const std::string& path, const WavelengthGrid& grid,
                                                   size_t columns) {
  const auto lines = read_text_lines(path);
  std::vector<double> wl;
  std::vector<std::vector<double>> col(columns);
  for (size_t i = 1; i < lines.size(); ++i) {  // line 1 is the header
    const int ln = static_cast<int>(i) + 1;
    auto f = split_fields(lines[i]);
    if (f.empty()) continue;
    if (f.size() != columns + 1)
      throw InputError(path, ln, "expected " + std::to_string(columns + 1) + " comma-separated numbers");
    std::vector<double> v;
    for (auto& s : f) {
      auto x = parse_number(s);
      if (!x) throw InputError(path, ln, "expected a finite number, got '" + s + "'");
      v.push_back(*x);
    }
    if (!wl.empty() && v[0] <= wl.back()) throw InputError(path, ln, "wavelengths must ascend strictly");
    wl.push_back(v[0]);
    for (size_t c = 0; c < columns; ++c) col[c].push_back(v[c + 1]);
  }
  if (wl.size() < 2 || wl.front() > grid.start_nm || wl.back() < grid.end_nm)
    throw InputError(
        path, 0,
        "expected a table covering " + std::to_string(grid.start_nm) + "-" + std::to_string(grid.end_nm) + " nm");
  std::vector<std::vector<double>> out(columns, std::vector<double>(grid.size()));
  for (int i = 0; i < grid.size(); ++i) {
    const Bracket b = bracket(wl, grid.at(i));
    for (size_t c = 0; c < columns; ++c) out[c][i] = lerp(col[c], b);
  }
  return out;
}

double cie_a(double l) {
  const double c2 = 1.435e7;
  return 100 * std::pow(560 / l, 5) * std::expm1(c2 / (2848 * 560)) / std::expm1(c2 / (2848 * l));
}

std::array<double, 3> TristimulusWeights::white() const {
  std::array<double, 3> w{0, 0, 0};
  for (size_t i = 0; i < x.size(); ++i) w[0] += x[i], w[1] += y[i], w[2] += z[i];
  return w;
}

TristimulusWeights tristimulus_weights(const Observer& obs, const Illuminant& ill) {
  double norm = 0;
  for (size_t i = 0; i < obs.y.size(); ++i) norm += ill.s[i] * obs.y[i];
  TristimulusWeights w;
  for (size_t i = 0; i < obs.y.size(); ++i) {
    w.x.push_back(ill.s[i] * obs.x[i] / norm);
    w.y.push_back(ill.s[i] * obs.y[i] / norm);
    w.z.push_back(ill.s[i] * obs.z[i] / norm);
  }
  return w;
}

}  // namespace nk
