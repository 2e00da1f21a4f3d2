// `nkrender compare` end to end: every integrator asked for, with every sampler, against one reference, and
// the efficiency figures recomputed here from the times and errors it reports.
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "sampler.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using nk::test::ScratchDir;

const auto run = &nk::test::run_capturing;  // exit status, and what the command printed

TEST(Compare, SeveralIntegratorsInOneRunAgainstOneBaseline) {
  ScratchDir dir("compare");
  std::string out;
  ASSERT_EQ(
      run(std::string(NKRENDER_EXE) + " compare --width 16 --height 16 --spp 4,8 --grid-spp 8 --reference-spp 1024 " +
              "--crop 4,4,8,8 --threads 1 --integrator path,bdpt --capitulum-random rotate --out " + dir.path,
          dir, out),
      0)
      << out;
  for (const std::string f : {"results.json", "efficiency.md", "grid_8spp.png", "grid_8spp_bdpt.png",
                              "sobol_bdpt_8spp.exr", "sobol_8spp.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const nlohmann::json r = nlohmann::json::parse(nk::test::read_file(dir / "results.json"));
  EXPECT_EQ(r["baseline"], "random");
  EXPECT_EQ(r["integrators"], nlohmann::json({"path", "bdpt"}));
  EXPECT_EQ(r["capitulum_randomisation"], "rotate");
  // The reference's MSE as compare estimates it: the baseline's at the lowest spp, scaled to the reference's.
  const double mse_ref = std::pow(r["results"]["4"]["random"]["rmse"].get<double>(), 2) * 4 / 1024;
  EXPECT_NEAR(r["reference_rmse_estimate"].get<double>(), std::sqrt(mse_ref), 1e-12);
  for (const std::string spp : {"4", "8"}) {
    const auto& at = r["results"][spp];
    EXPECT_EQ(at.size(), 2 * nkr::sampler_names().size());
    const double base = std::pow(at["random"]["rmse"].get<double>(), 2) - mse_ref,
                 base_t = at["random"]["cpu_seconds"].get<double>();
    EXPECT_DOUBLE_EQ(at["random"]["efficiency_ratio_to_random"].get<double>(), 1.0);
    for (const auto& name : nkr::sampler_names()) {
      const auto& e = at["bdpt:" + name];
      EXPECT_EQ(e["integrator"], "bdpt");
      EXPECT_EQ(e["sampler"], name);
      const double mse = std::pow(e["rmse"].get<double>(), 2) - mse_ref;
      // (MSE_base × t_base) / (MSE × t), both corrected; relative to the path tracer's random sampling.
      EXPECT_NEAR(e["efficiency_ratio_to_random"].get<double>(), base * base_t / (mse * e["cpu_seconds"].get<double>()),
                  1e-9 * e["efficiency_ratio_to_random"].get<double>())
          << name << " at " << spp;
      EXPECT_GT(e["paths_per_cpu_second"].get<double>(), 0);
    }
  }
  // Each image says what it is: its integrator, sampler, spp and seed, and its colour space's chromaticities.
  {
    Imf::InputFile exr((dir / "sobol_bdpt_8spp.exr").c_str());
    const Imf::Header& h = exr.header();
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("nkrender_integrator").value(), "bdpt");
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("nkrender_sampler").value(), "sobol");
    EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("nkrender_capitulum_randomisation").value(), "rotate");
    EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("nkrender_spp").value(), 8);
    EXPECT_NE(h.findTypedAttribute<Imf::StringAttribute>("nkrender_color_space"), nullptr);
    EXPECT_NE(h.find("chromaticities"), h.end());
  }
  const std::string md = nk::test::read_file(dir / "efficiency.md");
  EXPECT_NE(md.find("\npath:\n"), std::string::npos) << md;
  EXPECT_NE(md.find("\nbdpt:\n"), std::string::npos) << md;
}

// --fresnel reaches every render and the reference: the cache key changes with it (a second reference file),
// results.json and each EXR record it, and the schlick renders differ from the LUT's.
TEST(Compare, FresnelModeReachesTheRendersAndTheReferenceCache) {
  ScratchDir dir("compare_fresnel");
  const std::string cmd = std::string(NKRENDER_EXE) + " compare " + TESTS_DIR +
                          "/scenes/mirror_gold.json --width 8 --height 8 --spp 2 --grid-spp 2 --reference-spp 8 "
                          "--crop 0,0,4,4 --threads 1 --out " +
                          dir.path;
  std::string out;
  ASSERT_EQ(run(cmd, dir, out), 0) << out;
  const std::string lut = nk::test::read_file(dir / "random_2spp.exr");
  ASSERT_EQ(run(cmd + " --fresnel schlick", dir, out), 0) << out;
  int references = 0;
  for (const auto& e : fs::directory_iterator(dir.path))
    references += e.path().filename().string().rfind("reference_", 0) == 0;
  EXPECT_EQ(references, 2);
  const nlohmann::json r = nlohmann::json::parse(nk::test::read_file(dir / "results.json"));
  EXPECT_EQ(r["fresnel"], "schlick");
  EXPECT_EQ(r["multiscatter"], "tables");
  Imf::InputFile exr((dir / "random_2spp.exr").c_str());
  EXPECT_EQ(exr.header().typedAttribute<Imf::StringAttribute>("nkrender_fresnel").value(), "schlick");
  EXPECT_NE(nk::test::read_file(dir / "random_2spp.exr"), lut);
}

TEST(Compare, UnknownIntegratorIsAClearError) {
  ScratchDir dir("compare_bad");
  std::string out;
  EXPECT_NE(run(std::string(NKRENDER_EXE) + " compare --integrator path,bpdt --out " + dir.path, dir, out), 0);
  EXPECT_NE(out.find("bpdt"), std::string::npos) << out;
  EXPECT_NE(out.find("path+light"), std::string::npos) << out;  // the choices are listed
  EXPECT_FALSE(fs::exists(dir / "results.json"));
}

}  // namespace
