// The documentation's numbers are the compiler's: the catalog table (F0 per metal, docs/catalog.md), the
// cheap-model table (CIEDE2000 of each model, docs/studies/cheap_models.md) and the coatings table
// (docs/nkc.md) are checked against generated/manifest.json, at the precision they print, so the
// documentation cannot drift from what `nkc compile` makes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.h"

namespace nk {
namespace {

using nlohmann::json;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t*"), b = s.find_last_not_of(" \t*");  // '*': bold cells
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The cells of a Markdown table row, "| a | b |" → {"a", "b"}.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line.substr(1));
  while (std::getline(in, cell, '|')) out.push_back(trim(cell));
  return out;
}

// The body rows of the table in `page` (relative to the source tree) whose header line starts with `header`.
std::vector<std::vector<std::string>> table(const std::string& page, const std::string& header) {
  std::istringstream in(test::read_file(std::string(NKC_SOURCE_DIR) + "/" + page));
  std::string line;
  while (std::getline(in, line) && line.rfind(header, 0) != 0) {
  }
  std::vector<std::vector<std::string>> rows;
  if (!std::getline(in, line)) return rows;  // the |---| line
  while (std::getline(in, line) && !line.empty() && line[0] == '|') rows.push_back(cells(line));
  return rows;
}

json manifest() { return json::parse(test::read_file(std::string(NKC_SOURCE_DIR) + "/generated/manifest.json")); }

// The manifest's bare metals by `key` ("name" or "display_name"); names a table leaves out are reported.
// Coated materials have a table of their own (checked below).
std::map<std::string, json> by(const json& m, const char* key) {
  std::map<std::string, json> out;
  for (const json& mat : m["materials"])
    if (!mat.contains("film") || mat["film"].is_null()) out[mat[key].get<std::string>()] = mat;
  return out;
}

void expect_every_material_has_a_row(const std::map<std::string, json>& materials,
                                     const std::vector<std::vector<std::string>>& rows) {
  std::string missing;
  for (const auto& [name, mat] : materials) {
    bool found = false;
    for (const auto& row : rows) found |= !row.empty() && row[0] == name;
    if (!found) missing += " " + name;
  }
  EXPECT_TRUE(missing.empty()) << "compiled but not in the table:" << missing;
}

// A number printed with `decimals` decimals stands for the value it rounds from.
void expect_printed(const std::string& printed, double value, int decimals, const std::string& where) {
  EXPECT_NEAR(std::stod(printed), value, 0.5 * std::pow(10.0, -decimals) + 1e-9)
      << where << ": the docs say " << printed << ", manifest " << value;
}

TEST(Readme, CatalogTableF0IsTheManifests) {
  const auto rows = table("docs/catalog.md", "| metal | dataset | F0 (linear sRGB) |");
  ASSERT_FALSE(rows.empty()) << "docs/catalog.md's catalog table is gone";
  const auto materials = by(manifest(), "name");
  expect_every_material_has_a_row(materials, rows);
  for (const auto& row : rows) {
    ASSERT_GE(row.size(), 3u);
    ASSERT_TRUE(materials.count(row[0])) << row[0] << " is in the table but not compiled";
    const json& mat = materials.at(row[0]);
    EXPECT_EQ("nk/" + row[1], mat["source"].get<std::string>()) << row[0];
    std::istringstream f0(row[2]);
    std::string v;
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(f0 >> v) << row[0] << ": " << row[2];
      expect_printed(v, mat["f0"][c].get<double>(), 3, row[0]);
    }
  }
}

// "2.66 at 83.5° (1.04)": the max ΔE00 over 0–90°, where it is, and the max over 0–60°. The angle may be
// left out ("0.03 (0.03)") where the error is too small for its place to matter.
void expect_model_cell(const std::string& cell, const json& error, const std::string& where) {
  const size_t at = cell.find(" at "), open = cell.find('('), close = cell.find(')');
  ASSERT_NE(open, std::string::npos) << where << ": " << cell;
  ASSERT_NE(close, std::string::npos) << where << ": " << cell;
  const std::string max = trim(cell.substr(0, std::min(at, open)));
  expect_printed(max, error["max_de00"].get<double>(), 2, where + " max");
  expect_printed(cell.substr(open + 1, close - open - 1), error["max_de00_0_to_60_deg"].get<double>(), 2,
                 where + " max 0-60");
  if (at != std::string::npos && at < open) {
    EXPECT_EQ(std::stod(cell.substr(at + 4)), error["angle_of_max_deg"].get<double>()) << where << ": " << cell;
  }
}

TEST(Readme, CheapModelTableIsTheManifests) {
  const auto rows = table("docs/studies/cheap_models.md", "| metal | Schlick (F0 from the LUT) |");
  ASSERT_FALSE(rows.empty()) << "docs/studies/cheap_models.md's cheap-model table is gone";
  const auto materials = by(manifest(), "display_name");
  expect_every_material_has_a_row(materials, rows);
  const char* models[4] = {"schlick", "f82_tint", "rgb_projected_ior", "rgb_sampled_ior"};
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 5u) << row[0];
    ASSERT_TRUE(materials.count(row[0])) << row[0] << " is in the table but not compiled";
    const json& mat = materials.at(row[0]);
    for (int k = 0; k < 4; ++k)
      expect_model_cell(row[k + 1], mat["models"][models[k]]["error"], row[0] + " " + models[k]);
  }
}

// "| anodised_titanium | TiO2 (Sarkar) over ti.nk | 0–300 nm | 33 × 129 | 0.332 |": the coatings table.
TEST(Readme, CoatingTableIsTheManifests) {
  const auto rows = table("docs/nkc.md", "| material | film over substrate | range | size (μ × d) | worst ΔE00 |");
  ASSERT_FALSE(rows.empty()) << "docs/nkc.md's coatings table is gone";
  int coated = 0;
  const json m = manifest();
  for (const json& mat : m["materials"]) {
    if (!mat.contains("film") || mat["film"].is_null()) continue;
    ++coated;
    const json& f = mat["film"];
    const std::string name = mat["name"].get<std::string>();
    const std::vector<std::string>* row = nullptr;
    for (const auto& r : rows)
      if (!r.empty() && r[0] == name) row = &r;
    ASSERT_NE(row, nullptr) << name << " is coated but not in docs/nkc.md's coatings table";
    ASSERT_EQ(row->size(), 5u) << name;
    EXPECT_EQ((*row)[3], std::to_string(f["mu_count"].get<int>()) + " × " + std::to_string(f["d_count"].get<int>()))
        << name;
    expect_printed((*row)[4], f["bilinear_max_de00"].get<double>(), 3, name + " worst");
    EXPECT_LE(f["bilinear_max_de00"].get<double>(), 0.5) << name;
  }
  EXPECT_EQ(static_cast<size_t>(coated), rows.size());
}

}  // namespace
}  // namespace nk
