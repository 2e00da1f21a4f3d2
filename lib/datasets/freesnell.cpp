#include "freesnell.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "input_error.h"
#include "row_order.h"
#include "text_fields.h"
#include "text_format.h"

namespace nk {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Wavelength in nm of a spectral coordinate in the named unit.
double to_nm(const std::string& unit, double v) {
  if (unit == "eV") return kHcEvNm / v;
  if (unit == "um") return v * 1e3;
  if (unit == "nm") return v;
  return 1e7 / v;  // 1/cm
}

std::optional<std::string> canonical_unit(const std::string& head) {
  const std::string h = lower(head);
  if (h == "ev") return "eV";
  if (h == "um" || h == "\xc2\xb5m" || h == "micron" || h == "microns") return "um";
  if (h == "nm") return "nm";
  if (h == "1/cm" || h == "cm-1" || h == "cm^-1") return "1/cm";
  return std::nullopt;
}

double number(const std::string& path, int line, const std::string& field, const char* what) {
  auto v = parse_number(field);
  if (!v) throw InputError(path, line, "expected a finite number for " + std::string(what) + ", got '" + field + "'");
  return *v;
}

// What is physically wrong with a row's n, k, or nothing.
std::string nk_defect(double n, double k) {
  if (n <= 0) return fmt::format("n must be positive, got {}", n);
  if (k < 0) return fmt::format("k must be non-negative (absorption), got {}", k);
  return {};
}

// Rows are stored ascending in wavelength; the file may list them either way (row_order.h).
void finish(NkTable& t) {
  std::vector<RowKey> keys;
  for (const NkRow& r : t.rows) keys.push_back({r.wavelength_nm, r.line, nk_defect(r.n, r.k)});
  auto same = [&](size_t a, size_t b) { return t.rows[a].n == t.rows[b].n && t.rows[a].k == t.rows[b].k; };
  std::vector<NkRow> rows;
  for (size_t i : monotonic_rows(t.source, keys, same, t.warnings)) rows.push_back(t.rows[i]);
  t.rows = std::move(rows);
  if (t.rows.size() < 2)
    throw InputError(t.source, 0, "fewer than two distinct rows: expected at least two to interpolate between");
}

NkTable parse_sopra(NkTable t, const std::vector<std::string>& lines, size_t first,
                    const std::vector<std::string>& head) {
  const int header_line = static_cast<int>(first) + 1;
  const double code = number(t.source, header_line, head[0], "the SOPRA unit code");
  static const char* units[] = {"eV", "um", "1/cm", "nm"};
  if (code != std::floor(code) || code < 1 || code > 4)
    throw InputError(t.source, header_line,
                     "unknown SOPRA unit code '" + head[0] + "', expected 1 (eV), 2 (um), 3 (1/cm) or 4 (nm)");
  t.unit = units[static_cast<int>(code) - 1];
  const double start = number(t.source, header_line, head[1], "the SOPRA start");
  const double end = number(t.source, header_line, head[2], "the SOPRA end");
  const double count = number(t.source, header_line, head[3], "the SOPRA count");
  if (count != std::floor(count) || count < 2 || count > 1e8 || !(start > 0) || !(end > start))
    throw InputError(t.source, header_line,
                     "expected 'unit start end count' with 0 < start < end and 2 <= count <= 1e8");
  std::vector<std::array<double, 2>> values;
  std::vector<int> line_numbers;
  for (size_t i = first + 1; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    auto f = split_fields(lines[i]);
    if (f.empty()) continue;
    if (f.size() != 2) throw InputError(t.source, ln, "expected two fields 'n k', got " + std::to_string(f.size()));
    double n = number(t.source, ln, f[0], "n"), k = number(t.source, ln, f[1], "k");
    values.push_back({n, k});
    line_numbers.push_back(ln);
  }
  const size_t rows = values.size(), c = static_cast<size_t>(count);
  if (rows == 0)
    throw InputError(t.source, header_line, "header only: expected " + std::to_string(c) + " rows of 'n k'");
  // count rows from start to end inclusive (FreeSnell's mgo.nk), or count intervals (the SOPRA manual).
  if (rows != c && rows != c + 1)
    throw InputError(t.source, line_numbers.back(),
                     "SOPRA header announces count " + std::to_string(c) + " but the file has " + std::to_string(rows) +
                         " rows (expected " + std::to_string(c) + " or " + std::to_string(c + 1) + ")");
  const double step = (end - start) / static_cast<double>(rows - 1);
  for (size_t i = 0; i < rows; ++i) {
    const double x = i + 1 == rows ? end : start + step * static_cast<double>(i);
    t.rows.push_back({to_nm(t.unit, x), values[i][0], values[i][1], std::nullopt, line_numbers[i]});
  }
  t.format = "sopra";
  t.description = "SOPRA table";
  finish(t);
  return t;
}

}  // namespace

NkTable parse_freesnell(const std::string& path) { return parse_freesnell_text(path, read_file_text(path)); }

NkTable parse_freesnell_text(const std::string& path, const std::string& text) {
  const std::vector<std::string> lines = split_text_lines(path, text);
  NkTable t;
  t.source = path;
  t.format = "freesnell";
  size_t i = 0;
  for (; i < lines.size(); ++i) {
    const std::string s = trim(lines[i]);
    if (s.empty()) continue;
    if (s[0] != ';') break;
    if (t.citation.empty()) t.citation = trim(s.substr(1));  // the first comment names the literature source
  }
  if (i == lines.size())
    throw InputError(
        path, 0,
        "empty file: expected a header of column heads (e.g. 'eV n k') or a SOPRA line 'unit start end count'");

  const std::string& header = lines[i];
  const auto semicolon = header.find(';');
  const auto head = split_fields(header.substr(0, semicolon));
  if (semicolon != std::string::npos) t.description = trim(header.substr(semicolon + 1));
  const bool sopra =
      head.size() == 4 && std::all_of(head.begin(), head.end(), [](auto& f) { return parse_number(f).has_value(); });
  if (sopra) return parse_sopra(std::move(t), lines, i, head);

  const int header_line = static_cast<int>(i) + 1;
  auto unit = head.empty() ? std::nullopt : canonical_unit(head[0]);
  if (!unit)
    throw InputError(path, header_line,
                     "unknown spectral unit '" + (head.empty() ? std::string() : head[0]) +
                         "': expected the first column head to be eV, um, nm or 1/cm");
  t.unit = *unit;
  int col_n = -1, col_k = -1, col_r = -1;
  for (size_t c = 1; c < head.size(); ++c) {
    const std::string h = lower(head[c]);
    if (h == "n" && col_n < 0)
      col_n = static_cast<int>(c);
    else if (h == "k" && col_k < 0)
      col_k = static_cast<int>(c);
    else if (h.rfind("r(th=0)", 0) == 0 && col_r < 0)
      col_r = static_cast<int>(c);
  }
  if (col_n < 0 || col_k < 0) throw InputError(path, header_line, "expected column heads 'n' and 'k' after the unit");
  const size_t needed = static_cast<size_t>(std::max(col_n, col_k)) + 1;

  std::vector<int> line_numbers;
  for (++i; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    std::string body = lines[i].substr(0, lines[i].find(';'));
    auto f = split_fields(body);
    if (f.empty()) continue;
    if (f.size() < needed || f.size() > head.size())
      throw InputError(path, ln,
                       "expected " + std::to_string(needed) + " to " + std::to_string(head.size()) +
                           " fields as the header names, got " + std::to_string(f.size()) +
                           (f.size() < needed ? " (truncated row?)" : ""));
    const double x = number(path, ln, f[0], t.unit.c_str());
    if (x <= 0) throw InputError(path, ln, "spectral value must be positive, got " + f[0]);
    const double n = number(path, ln, f[col_n], "n"), k = number(path, ln, f[col_k], "k");
    std::optional<double> r0;
    if (col_r >= 0 && static_cast<size_t>(col_r) < f.size()) r0 = number(path, ln, f[col_r], "R(th=0)");
    line_numbers.push_back(ln);
    t.rows.push_back({to_nm(t.unit, x), n, k, r0, ln});
  }
  if (t.rows.empty()) throw InputError(path, header_line, "header only: expected data rows of '" + t.unit + " n k'");
  if (t.rows.size() < 2)
    throw InputError(path, line_numbers[0], "only one data row: expected at least two to interpolate between");
  finish(t);
  return t;
}

}  // namespace nk
