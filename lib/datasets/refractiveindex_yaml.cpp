#include "refractiveindex_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "input_error.h"
#include "interpolate.h"
#include "row_order.h"
#include "text_fields.h"

namespace nk {
namespace {

struct Tabulation {
  std::vector<double> um;
  std::vector<std::vector<double>> values;  // one vector per value column
  int line = 0;
  std::vector<int> lines;  // of each row
};

Tabulation read_tabulation(const std::string& path, const YAML::Node& entry, size_t columns,
                           std::vector<std::string>& warnings) {
  const YAML::Node data = entry["data"];
  if (!data || !data.IsScalar()) throw InputError(path, entry.Mark().line + 1, "expected a 'data' block of rows");
  Tabulation t;
  t.line = data.Mark().line + 1;
  t.values.resize(columns);
  std::istringstream in(data.as<std::string>());
  std::string line;
  int ln = t.line;  // block scalars start on the line after the key
  std::vector<RowKey> keys;
  while (std::getline(in, line)) {
    ++ln;
    auto f = split_fields(line);
    if (f.empty()) continue;
    if (f.size() != columns + 1)
      throw InputError(path, ln,
                       "expected " + std::to_string(columns + 1) + " numbers per row, got " + std::to_string(f.size()));
    std::vector<double> row;
    for (auto& field : f) {
      auto v = parse_number(field);
      if (!v) throw InputError(path, ln, "expected a finite number, got '" + field + "'");
      row.push_back(*v);
    }
    if (row[0] <= 0) throw InputError(path, ln, "wavelength must be positive");
    // A negative k (the last column of a k tabulation) is judged with the ordering defects: fatal only where used.
    keys.push_back({row[0] * 1e3, ln, row.back() < 0 ? "k must be non-negative, got " + f.back() : std::string()});
    t.um.push_back(row[0]);
    for (size_t c = 0; c < columns; ++c) t.values[c].push_back(row[c + 1]);
  }
  // Either direction is valid; rows out of order or repeated are dropped or refused (row_order.h).
  auto same = [&](size_t a, size_t b) {
    for (const auto& v : t.values)
      if (v[a] != v[b]) return false;
    return true;
  };
  Tabulation sorted{{}, std::vector<std::vector<double>>(columns), t.line, {}};
  for (size_t i : monotonic_rows(path, keys, same, warnings)) {
    sorted.um.push_back(t.um[i]);
    sorted.lines.push_back(keys[i].line);
    for (size_t c = 0; c < columns; ++c) sorted.values[c].push_back(t.values[c][i]);
  }
  if (sorted.um.size() < 2) throw InputError(path, t.line, "expected at least two distinct rows of data");
  return sorted;
}

double lerp_at(const std::vector<double>& x, const std::vector<double>& y, double at) {
  return lerp(y, bracket(x, at));
}

std::vector<double> numbers(const std::string& path, const YAML::Node& node, const char* what) {
  if (!node || !node.IsScalar()) throw InputError(path, 0, std::string("expected '") + what + "'");
  std::vector<double> out;
  for (auto& f : split_fields(node.as<std::string>())) {
    auto v = parse_number(f);
    if (!v)
      throw InputError(path, node.Mark().line + 1, std::string("expected numbers in '") + what + "', got '" + f + "'");
    out.push_back(*v);
  }
  return out;
}

// The database's REFERENCES are HTML fragments; a citation is wanted as one plain line.
std::string plain_text(const std::string& html) {
  std::string out;
  bool in_tag = false, space = false;
  for (char c : html) {
    if (c == '<')
      in_tag = true;
    else if (c == '>')
      in_tag = false;
    else if (!in_tag) {
      if (c == '\n' || c == ' ' || c == '\t')
        space = !out.empty();
      else {
        if (space) out += ' ';
        out += c, space = false;
      }
    }
  }
  return out;
}

}  // namespace

// Formulas as the refractiveindex.info database documents them ("Dispersion formulas.pdf"), λ in µm.
double dispersion_formula(int formula, const std::vector<double>& c, double l) {
  auto C = [&](size_t i) { return i <= c.size() ? c[i - 1] : 0.0; };  // 1-based, missing terms are zero
  const double l2 = l * l;
  double s = 0;
  switch (formula) {
    case 1:  // Sellmeier: n² − 1 = C1 + Σ C(2i) λ² / (λ² − C(2i+1)²)
      s = C(1);
      for (size_t i = 2; i + 1 <= c.size(); i += 2) s += C(i) * l2 / (l2 - C(i + 1) * C(i + 1));
      return std::sqrt(1 + s);
    case 2:  // Sellmeier-2: n² − 1 = C1 + Σ C(2i) λ² / (λ² − C(2i+1))
      s = C(1);
      for (size_t i = 2; i + 1 <= c.size(); i += 2) s += C(i) * l2 / (l2 - C(i + 1));
      return std::sqrt(1 + s);
    case 3:  // Polynomial: n² = C1 + Σ C(2i) λ^C(2i+1)
      s = C(1);
      for (size_t i = 2; i + 1 <= c.size(); i += 2) s += C(i) * std::pow(l, C(i + 1));
      return std::sqrt(s);
    case 4:  // RefractiveIndex.INFO: n² = C1 + C2 λ^C3/(λ² − C4^C5) + C6 λ^C7/(λ² − C8^C9) + Σ C(i) λ^C(i+1)
      s = C(1) + C(2) * std::pow(l, C(3)) / (l2 - std::pow(C(4), C(5))) +
          C(6) * std::pow(l, C(7)) / (l2 - std::pow(C(8), C(9)));
      for (size_t i = 10; i + 1 <= c.size(); i += 2) s += C(i) * std::pow(l, C(i + 1));
      return std::sqrt(s);
    case 5:  // Cauchy: n = C1 + Σ C(2i) λ^C(2i+1)
      s = C(1);
      for (size_t i = 2; i + 1 <= c.size(); i += 2) s += C(i) * std::pow(l, C(i + 1));
      return s;
    case 6:  // Gases: n − 1 = C1 + Σ C(2i) / (C(2i+1) − λ⁻²)
      s = C(1);
      for (size_t i = 2; i + 1 <= c.size(); i += 2) s += C(i) / (C(i + 1) - 1 / l2);
      return 1 + s;
    case 7: {  // Herzberger: n = C1 + C2/(λ² − 0.028) + C3 (1/(λ² − 0.028))² + C4 λ² + C5 λ⁴ + C6 λ⁶
      const double d = 1 / (l2 - 0.028);
      return C(1) + C(2) * d + C(3) * d * d + C(4) * l2 + C(5) * l2 * l2 + C(6) * l2 * l2 * l2;
    }
    case 8: {  // Retro: (n² − 1)/(n² + 2) = C1 + C2 λ²/(λ² − C3) + C4 λ²
      const double a = C(1) + C(2) * l2 / (l2 - C(3)) + C(4) * l2;
      return std::sqrt((1 + 2 * a) / (1 - a));
    }
    case 9:  // Exotic: n² = C1 + C2/(λ² − C3) + C4 (λ − C5)/((λ − C5)² + C6)
      return std::sqrt(C(1) + C(2) / (l2 - C(3)) + C(4) * (l - C(5)) / ((l - C(5)) * (l - C(5)) + C(6)));
  }
  return NAN;
}

NkTable parse_refractiveindex_yaml(const std::string& path) {
  return parse_refractiveindex_yaml_text(path, read_file_text(path));
}

NkTable parse_refractiveindex_yaml_text(const std::string& path, const std::string& text) {
  split_text_lines(path, text);  // rejects binary files with a clear message before yaml-cpp sees them
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  NkTable t;
  t.source = path;
  t.format = "refractiveindex-yaml";
  t.unit = "um";
  try {
    if (!root.IsMap()) throw InputError(path, 0, "expected a refractiveindex.info YAML map with a DATA list");
    if (root["REFERENCES"]) t.citation = root["REFERENCES"].as<std::string>();
    if (root["COMMENTS"]) t.description = root["COMMENTS"].as<std::string>();
    const YAML::Node data = root["DATA"];
    if (!data || !data.IsSequence() || data.size() == 0) throw InputError(path, 0, "expected a non-empty DATA list");

    std::optional<Tabulation> nk, n_tab, k_tab;
    int formula = 0;
    std::vector<double> coefficients, range;
    for (const auto& entry : data) {
      const int ln = entry.Mark().line + 1;
      if (!entry.IsMap() || !entry["type"]) throw InputError(path, ln, "expected a DATA entry with a 'type'");
      const std::string type = entry["type"].as<std::string>();
      if (type == "tabulated nk")
        nk = read_tabulation(path, entry, 2, t.warnings);
      else if (type == "tabulated n")
        n_tab = read_tabulation(path, entry, 1, t.warnings);
      else if (type == "tabulated k")
        k_tab = read_tabulation(path, entry, 1, t.warnings);
      else if (type.rfind("formula ", 0) == 0 && type.size() == 9 && type[8] >= '1' && type[8] <= '9') {
        formula = type[8] - '0';
        coefficients = numbers(path, entry["coefficients"], "coefficients");
        range = numbers(path, entry["wavelength_range"], "wavelength_range");
        if (range.size() != 2 || !(range[0] > 0) || !(range[1] > range[0]))
          throw InputError(path, ln, "expected 'wavelength_range: min max' in µm with 0 < min < max");
      } else {
        throw InputError(path, ln,
                         "unknown DATA type '" + type +
                             "': expected 'tabulated nk', 'tabulated n', 'tabulated k' or 'formula 1'..'formula 9'");
      }
    }

    auto add = [&](double um, double n, double k, int line) {
      if (!(n > 0) || !std::isfinite(n))
        throw InputError(
            path, line,
            "n evaluates to " + std::to_string(n) + " at " + std::to_string(um) + " µm; expected a positive number");
      t.rows.push_back({um * 1e3, n, k, std::nullopt, line});
    };
    if (nk) {
      for (size_t i = 0; i < nk->um.size(); ++i) add(nk->um[i], nk->values[0][i], nk->values[1][i], nk->lines[i]);
    } else if (n_tab || formula) {
      double lo = n_tab ? n_tab->um.front() : range[0], hi = n_tab ? n_tab->um.back() : range[1];
      if (k_tab) lo = std::max(lo, k_tab->um.front()), hi = std::min(hi, k_tab->um.back());
      if (!(hi > lo)) throw InputError(path, 0, "the n and k data do not overlap in wavelength");
      std::vector<double> grid;
      if (n_tab) {  // the union of both tabulations' wavelengths, inside their overlap
        grid = n_tab->um;
        if (k_tab) grid.insert(grid.end(), k_tab->um.begin(), k_tab->um.end());
        std::sort(grid.begin(), grid.end());
        grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
        grid.erase(std::remove_if(grid.begin(), grid.end(), [&](double x) { return x < lo || x > hi; }), grid.end());
      } else {
        // Every 1 nm, but never more than a million rows however wide the formula's stated range.
        const long steps = static_cast<long>(std::ceil(std::min((hi - lo) / 1e-3, 1e6)));
        for (long i = 0; i <= steps; ++i)
          grid.push_back(i == steps ? hi : lo + (hi - lo) * static_cast<double>(i) / steps);
      }
      for (double um : grid) {
        const double n =
            n_tab ? lerp_at(n_tab->um, n_tab->values[0], um) : dispersion_formula(formula, coefficients, um);
        const double k = k_tab ? lerp_at(k_tab->um, k_tab->values[0], um) : 0.0;
        add(um, n, k, n_tab ? n_tab->line : 0);
      }
      if (formula)
        t.description += (t.description.empty() ? "" : "; ") + std::string("n from formula ") + std::to_string(formula);
    } else {
      throw InputError(path, 0, "DATA has no n: expected 'tabulated nk', 'tabulated n' or a formula");
    }
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "unexpected YAML structure: " + e.msg);
  }
  t.citation = plain_text(t.citation);
  t.description = plain_text(t.description);
  return t;
}

}  // namespace nk
