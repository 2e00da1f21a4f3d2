#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dataset.h"
#include "input_error.h"
#include "refractiveindex_yaml.h"
#include "test_support.h"

namespace nk {
namespace {

using test::data;

TEST(Datasets, EveryShippedDatasetParses) {
  REQUIRE_DATA();
  int count = 0;
  for (const char* dir : {"nk/freesnell", "nk/refractiveindex"})
    for (const auto& f : std::filesystem::directory_iterator(data(dir))) {
      const std::string p = f.path().string();
      if (f.path().extension() != ".nk" && f.path().extension() != ".yml") continue;
      NkTable t;
      ASSERT_NO_THROW(t = load_dataset(p)) << p;
      EXPECT_GE(t.rows.size(), 2u) << p;
      for (size_t i = 1; i < t.rows.size(); ++i) ASSERT_LT(t.rows[i - 1].wavelength_nm, t.rows[i].wavelength_nm) << p;
      ++count;
    }
  EXPECT_EQ(count, 24 + 51);
}

TEST(FreeSnell, GoldInElectronVolts) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/freesnell/au.nk"));
  EXPECT_EQ(t.unit, "eV");
  EXPECT_EQ(t.citation, "Olson, C. G., Lynch, D. W., and Weaver, J. H., unpublished.");
  EXPECT_EQ(t.description, "Gold, electropolished, Au (110)");
  EXPECT_EQ(t.rows.size(), 124u);
  // The last row, 30.00 eV, is the shortest wavelength: hc / 30 eV = 41.328 nm.
  EXPECT_NEAR(t.rows.front().wavelength_nm, kHcEvNm / 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.rows.front().n, 0.86);
  EXPECT_DOUBLE_EQ(t.rows.front().k, 0.48);
  EXPECT_DOUBLE_EQ(*t.rows.front().r0, 0.064);
  EXPECT_EQ(t.rows.front().line, 126);
  EXPECT_NEAR(t.rows.back().wavelength_nm, kHcEvNm / 0.10, 1e-6);
}

TEST(FreeSnell, MicrometreTableWithoutCitation) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/freesnell/hdpe.nk"));
  EXPECT_EQ(t.unit, "um");
  EXPECT_EQ(t.citation, "");
  EXPECT_EQ(t.description, "High Density Polyethylene");
  EXPECT_DOUBLE_EQ(t.rows.front().wavelength_nm, 2500.0);
  EXPECT_FALSE(t.rows.front().r0.has_value());
}

TEST(FreeSnell, RowsMayOmitTrailingColumns) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/freesnell/blackbody.nk"));  // heads name R(th=0); rows have three fields
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(t.rows[1].wavelength_nm, 25000.0);
  EXPECT_DOUBLE_EQ(t.rows[1].k, 0.038);
}

TEST(Sopra, FreeSnellMagnesiumOxideHasCountRowsInclusive) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/freesnell/mgo.nk"));
  EXPECT_EQ(t.format, "sopra");
  EXPECT_EQ(t.unit, "eV");
  EXPECT_EQ(t.rows.size(), 400u);
  EXPECT_NEAR(t.min_nm(), kHcEvNm / 10.0, 1e-9);
  EXPECT_NEAR(t.max_nm(), kHcEvNm / 0.65, 1e-9);
  EXPECT_DOUBLE_EQ(t.rows.back().n, 1.70969699);  // first row of the file, 0.65 eV
}

TEST(Sopra, CountIntervalsAlsoAccepted) {
  const test::ScratchDir dir("sopra");
  // 4 nm: 400 to 700 in 3 intervals, 4 rows
  const NkTable t = load_dataset(test::write_file(dir, "x.nk", "4 400 700 3\n1.5 0\n1.6 0\n1.7 0.1\n1.8 0.2\n"));
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_DOUBLE_EQ(t.rows[1].wavelength_nm, 500.0);
  EXPECT_DOUBLE_EQ(t.rows[3].k, 0.2);
}

TEST(RefractiveIndexYaml, TabulatedNk) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/refractiveindex/Pt-Rakic-LD.yml"));
  EXPECT_NE(t.citation.find("Rakić"), std::string::npos);
  EXPECT_EQ(t.citation.find('<'), std::string::npos);  // HTML stripped
  EXPECT_DOUBLE_EQ(t.rows.front().wavelength_nm, 247.97);
  EXPECT_DOUBLE_EQ(t.rows.front().n, 1.4745);
  EXPECT_DOUBLE_EQ(t.rows.front().k, 1.7540);
}

TEST(RefractiveIndexYaml, SellmeierFormulaGivesSapphireIndex) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/refractiveindex/Al2O3-Malitson-o.yml"));
  EXPECT_NEAR(t.min_nm(), 200.0, 1e-9);
  EXPECT_NEAR(t.max_nm(), 5000.0, 1e-9);
  // Sapphire's ordinary index at the sodium D line is 1.7682 (Malitson & Dodge 1972).
  const auto& r = *std::find_if(t.rows.begin(), t.rows.end(), [](auto& r) { return r.wavelength_nm >= 589; });
  EXPECT_NEAR(r.n, 1.7682, 2e-4);
  EXPECT_EQ(r.k, 0.0);
}

TEST(RefractiveIndexYaml, PolynomialFormulaWithTabulatedK) {
  REQUIRE_DATA();
  const NkTable t = load_dataset(data("nk/refractiveindex/J-BK7A-hikari.yml"));
  // n_d of a BK7-type glass at 587.56 nm is 1.5168.
  const auto& r = *std::find_if(t.rows.begin(), t.rows.end(), [](auto& r) { return r.wavelength_nm >= 587.56; });
  EXPECT_NEAR(r.n, 1.5168, 3e-4);
  EXPECT_GT(r.k, 0.0);
  EXPECT_LT(r.k, 1e-6);
}

TEST(DispersionFormula, SchottNbk7Sellmeier) {
  // SCHOTT N-BK7: B = 1.03961212, 0.231792344, 1.01046945; C = 0.00600069867, 0.0200179144, 103.560653 µm².
  // Formula 1 takes sqrt(C) as its coefficients; n at 587.56 nm is 1.51680.
  const std::vector<double> c{
      0, 1.03961212, std::sqrt(0.00600069867), 0.231792344, std::sqrt(0.0200179144), 1.01046945, std::sqrt(103.560653)};
  EXPECT_NEAR(dispersion_formula(1, c, 0.58756), 1.51680, 1e-5);
  const std::vector<double> c2{0, 1.03961212, 0.00600069867, 0.231792344, 0.0200179144, 1.01046945, 103.560653};
  EXPECT_NEAR(dispersion_formula(2, c2, 0.58756), 1.51680, 1e-5);
  EXPECT_DOUBLE_EQ(dispersion_formula(5, {1.5, 0.01, -2}, 0.5), 1.54);  // Cauchy: 1.5 + 0.01 / 0.25
}

// Each malformed input is its own error, with the line and what was expected.
struct Malformed {
  const char* name;
  const char* file;
  const char* text;
  const char* expect;  // substring of the message, "file:line: ..." included
};

void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }

class MalformedInput : public testing::TestWithParam<Malformed> {};

TEST_P(MalformedInput, GivesItsOwnClearError) {
  const Malformed& m = GetParam();
  const test::ScratchDir dir(std::string("bad_") + m.name);
  const std::string path = test::write_file(dir, m.file, m.text);
  try {
    load_dataset(path);
    FAIL() << "accepted " << m.name;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;  // names the file first
    EXPECT_NE(what.find(m.expect), std::string::npos) << what;
  }
}

const std::string kHead = ";Someone, 2026.\n eV\tn\tk\tR(th=0) ; Test metal\n";

INSTANTIATE_TEST_SUITE_P(
    Nk, MalformedInput,
    testing::Values(
        Malformed{"empty", "e.nk", "", "e.nk: empty file"},
        Malformed{"comments_only", "c.nk", ";just a comment\n\n", "empty file"},
        Malformed{"header_only", "h.nk", ";Src\n eV n k ; metal\n", ":2: header only"},
        Malformed{"non_numeric", "nn.nk", ";S\n eV n k\n1.0 0.5 2.0\n1.5 abc 2.0\n",
                  ":4: expected a finite number for n, got 'abc'"},
        Malformed{"nan", "nan.nk", ";S\n eV n k\n1.0 0.5 2.0\n1.5 0.5 nan\n",
                  ":4: expected a finite number for k, got 'nan'"},
        Malformed{"negative_k", "negk.nk", ";S\n eV n k\n1.0 0.5 2.0\n1.5 0.5 -0.1\n", ":4: k must be non-negative"},
        Malformed{"unsorted", "uns.nk", ";S\n eV n k\n1.0 0.5 2.0\n2.0 0.5 2.0\n1.5 0.5 2.0\n",
                  ":4: wavelength 619.921 nm out of order after 826.561 nm on line 5"},
        Malformed{"duplicate", "dup.nk", ";S\n eV n k\n1.0 0.5 2.0\n1.0 0.6 2.0\n",
                  ":4: the same wavelength (1239.84 nm) as line 3 with other values"},
        Malformed{"unknown_unit", "unit.nk", ";S\n THz n k\n1.0 0.5 2.0\n", ":2: unknown spectral unit 'THz'"},
        Malformed{"missing_k_head", "nok.nk", ";S\n eV n\n1.0 0.5\n", "expected column heads 'n' and 'k'"},
        Malformed{"truncated", "trunc.nk", ";S\n eV n k R(th=0)\n1.0 0.5 2.0 0.9\n1.5 0.5",
                  ":4: expected 3 to 4 fields as the header names, got 2 (truncated row?)"},
        Malformed{"binary", "bin.nk",
                  ";S\n eV n k\n1.0 0.5 2.0\n\x7f"
                  "ELF\x02\x01\x01",
                  ":4: binary data"},
        Malformed{"sopra_count", "sopra.nk", "1 1.0 3.0 5\n1.5 0.1\n1.6 0.1\n1.7 0.1\n",
                  "announces count 5 but the file has 3 rows"},
        Malformed{"sopra_unit", "sopra_unit.nk", "7 1.0 3.0 2\n1.5 0.1\n1.6 0.1\n", ":1: unknown SOPRA unit code '7'"},
        Malformed{"yaml_type", "t.yml", "REFERENCES: x\nDATA:\n  - type: tabulated xyz\n    data: |\n        0.5 1 2\n",
                  ":3: unknown DATA type 'tabulated xyz'"},
        Malformed{"yaml_syntax", "s.yml", "DATA: [\n  - type: : :\n", "YAML syntax error"},
        Malformed{"yaml_row", "r.yml", "DATA:\n  - type: tabulated nk\n    data: |\n        0.5 1 2\n        0.6 1\n",
                  ":5: expected 3 numbers per row, got 2"},
        Malformed{"yaml_no_data", "nd.yml", "REFERENCES: x\n", "expected a non-empty DATA list"},
        Malformed{"extension", "x.txt", "eV n k\n", "unknown dataset format"}),
    [](const testing::TestParamInfo<Malformed>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace nk
