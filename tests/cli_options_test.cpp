// Every numeric or named option of nkc, nkrender, nkenv, nkreport and nksampling is checked on the command
// line: a value out of range ends the program before any work with exit code 105 (CLI11's for a failed
// check) and a message naming the option and what it allows.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.h"

namespace {

using nk::test::ScratchDir;

struct Case {
  std::string command;  // the program and its arguments
  std::string message;  // what stderr must contain
};

// Each command is run with its output option pointed into a scratch folder ("{out}" in the command), so that
// a check that failed to fire writes nothing outside it.
void expect_rejected(const std::vector<Case>& cases, const std::string& name) {
  ScratchDir dir(name);
  for (const Case& c : cases) {
    std::string command = c.command;
    const auto at = command.find("{out}");
    if (at != std::string::npos) command.replace(at, 5, dir / "out");
    std::string out;
    EXPECT_EQ(nk::test::run_capturing(command, dir, out), 105) << command << "\n" << out;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.command << "\n" << out;
  }
}

TEST(CliOptions, NkrenderRejectsOutOfRangeValues) {
  const std::string r = std::string(NKRENDER_EXE) + " -q -o {out}";
  expect_rejected(
      {{r + " --spp 0", "--spp: expected an integer from 1 to 1048576, got 0"},
       {r + " --time 0", "--time: expected a number from 0.01 to 31536000, got 0"},
       {r + " --width 0", "--width: expected an integer from 1 to 16384, got 0"},
       {r + " --height 20000", "--height: expected an integer from 1 to 16384, got 20000"},
       {r + " --threads -1", "--threads: expected an integer from 0 to 4096, got -1"},
       {r + " --max-depth 1001", "--max-depth: expected an integer from 0 to 1000, got 1001"},
       {r + " --vcm-radius -0.5", "--vcm-radius: expected a non-negative number, got -0.5"},
       {r + " --vcm-alpha 0", "--vcm-alpha: expected a number in (0, 1], got 0"},
       {r + " --vcm-alpha 1.5", "--vcm-alpha: expected a number in (0, 1], got 1.5"},
       {r + " --fresnel exact", "--fresnel: unknown Fresnel mode 'exact': expected lut, spectral, schlick or f82"},
       {r + " --multiscatter all",
        "--multiscatter: unknown multiple-scattering mode 'all': expected none, tables or random-walk"}},
      "cli_nkrender");
}

TEST(CliOptions, NkrenderSubcommandsRejectOutOfRangeValues) {
  const std::string c = std::string(NKRENDER_EXE) + " compare --out {out}";
  const std::string m = std::string(NKRENDER_EXE) + " fresnel-maps -q --out {out}";
  expect_rejected({{c + " --spp 16,0", "--spp: expected an integer from 1 to 1048576, got 0"},
                   {c + " --grid-spp 0", "--grid-spp: expected an integer from 1 to 1048576, got 0"},
                   {c + " --reference-spp -5", "--reference-spp: expected an integer from 1 to 16777216, got -5"},
                   {c + " --zoom 0", "--zoom: expected an integer from 1 to 64, got 0"},
                   {c + " --crop 1,2,-3,4", "--crop: expected an integer from 0 to 16384, got -3"},
                   {c + " --threads -2", "--threads: expected an integer from 0 to 4096, got -2"},
                   {c + " --fresnel none", "--fresnel: unknown Fresnel mode 'none'"},
                   {m + " --width 0", "--width: expected an integer from 1 to 16384, got 0"},
                   {m + " --white-y -1", "--white-y: expected a positive number, got -1"},
                   {m + " --scale-max 0", "--scale-max: expected a number from 0.01 to 1000, got 0"},
                   {m + " --max-depth -1", "--max-depth: expected an integer from 0 to 1000, got -1"}},
                  "cli_nkrender_sub");
}

TEST(CliOptions, NkcNkreportNkenvNksamplingRejectOutOfRangeValues) {
  const std::string nkc = NKC_EXE, env = NKENV_EXE;
  expect_rejected(
      {{nkc + " compile --out {out} --angles 1", "--angles: expected an integer from 2 to 1048576, got 1"},
       {nkc + " compile --out {out} --rough-size 1,8", "--rough-size: expected an integer from 2 to 512, got 1"},
       {nkc + " compile --out {out} --threads -1", "--threads: expected an integer from 0 to 4096, got -1"},
       {nkc + " compile --out {out} --ambient-ior 0", "--ambient-ior: expected a positive number, got 0"},
       {nkc + " compile --out {out} --param sin",
        "--param: unknown angle parametrisation 'sin': expected uniform-cos-theta (cos) or uniform-theta (theta)"},
       {nkc + " compile --out {out} --space p3", "--space: p3 not in {srgb,rec2020,acescg}"},
       {nkc + " compensation --out {out} --roughness 0.5,1.5", "--roughness: expected a number from 0 to 1, got 1.5"},
       {nkc + " compensation --out {out} --walks 1", "--walks: expected an integer from 2 to 1073741824, got 1"},
       {nkc + " rgb-cost --out {out} --angle-step 0", "--angle-step: expected a number from 0.1 to 85, got 0"},
       {nkc + " rgb-cost --out {out} --max-bounces 17", "--max-bounces: expected an integer from 1 to 16, got 17"},
       {nkc + " rgb-cost --out {out} --evaluations -1", "--evaluations: expected an integer from 0 to 1000000, got -1"},
       {nkc + " report --out {out} --swatch-size 8", "--swatch-size: expected an integer from 16 to 2048, got 8"},
       {nkc + " report --out {out} --swatch-spp 0", "--swatch-spp: expected an integer from 1 to 65536, got 0"},
       {nkc + " film-report --out {out} --d-step 0", "--d-step: expected a number from 0.001 to 100000, got 0"},
       {nkc + " film-report --out {out} --ramp-width 1", "--ramp-width: expected an integer from 2 to 65536, got 1"},
       {nkc + " film-report --out {out} --threads -3", "--threads: expected an integer from 0 to 4096, got -3"},
       {env + " studio -o {out} --width 1", "--width: expected an integer from 2 to 32768, got 1"},
       {env + " studio -o {out} --zenith -0.5", "--zenith: expected a non-negative number, got -0.5"},
       {env + " studio -o {out} --feather 91", "--feather: expected a number from 0 to 90, got 91"},
       {env + " sky -o {out} --turbidity 12", "--turbidity: expected a number from 1.7 to 10, got 12"},
       {env + " sky -o {out} --sun-elevation 0", "--sun-elevation: expected a number from 1 to 90, got 0"},
       {env + " sky -o {out} --ground-albedo 1.2", "--ground-albedo: expected a number from 0 to 1, got 1.2"},
       {env + " sky -o {out} --spectral-step 200", "--spectral-step: expected a number from 0 to 100, got 200"},
       {env + " studio -o {out} --spectral-step -1", "--spectral-step: expected a number from 0 to 100, got -1"},
       {std::string(NKSAMPLING_EXE) + " --out {out} --trials 1",
        "--trials: expected an integer from 2 to 1000000, got 1"}},
      "cli_others");
}

// Checks that need the other options (the crop against the size, a soft box's six numbers) are run-time
// errors: exit code 1 and the option named.
TEST(CliOptions, CrossOptionChecksNameTheOption) {
  ScratchDir dir("cli_cross");
  std::string out;
  EXPECT_EQ(
      nk::test::run_capturing(
          std::string(NKRENDER_EXE) + " compare --width 16 --height 16 --crop 8,8,16,16 --out " + dir.path, dir, out),
      1);
  EXPECT_NE(out.find("--crop: expected x,y,w,h with w, h >= 1 inside the 16x16 image, got 8,8,16,16"),
            std::string::npos)
      << out;
  EXPECT_EQ(nk::test::run_capturing(std::string(NKENV_EXE) + " studio --box 0,30,40,30,100,1 -o " + dir.path + "/s.exr",
                                    dir, out),
            1);
  EXPECT_NE(out.find("--box '0,30,40,30,100,1': expected a temperature from 500 to 100000 K"), std::string::npos)
      << out;
}

// The help text's defaults and lists come from the library's tables, not from copies in the CLI.
TEST(CliOptions, HelpShowsTheLibrarysDefaultsAndNames) {
  ScratchDir dir("cli_help");
  std::string out;
  ASSERT_EQ(nk::test::run_capturing(std::string(NKC_EXE) + " compile --help", dir, out), 0);
  EXPECT_NE(out.find("=uniform-cos-theta"), std::string::npos) << out;
  EXPECT_NE(out.find("=linear-in-wavelength"), std::string::npos) << out;
  EXPECT_NE(out.find("must divide 470, the 360-830 nm range"), std::string::npos) << out;
  EXPECT_NE(out.find("{srgb,rec2020,acescg}"), std::string::npos) << out;
  ASSERT_EQ(nk::test::run_capturing(std::string(NKRENDER_EXE) + " --help", dir, out), 0);
  EXPECT_NE(out.find("{lut,spectral,schlick,f82}=lut"), std::string::npos) << out;
  EXPECT_NE(out.find("{none,tables,random-walk}=tables"), std::string::npos) << out;
}

}  // namespace
