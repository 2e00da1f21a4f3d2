// `nkrender compare` end to end: every integrator asked for, with every sampler, against one reference, and
// the efficiency figures recomputed here from the times and errors it reports.
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfDoubleAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <array>
#include <filesystem>
#include <set>
#include <nlohmann/json.hpp>

#include "ciede2000.h"
#include "image_io.h"
#include "metal_library.h"
#include "recipe.h"
#include "periscope.h"
#include "sampler.h"
#include "spectral_fresnel.h"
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

// Several --env-scene-fraction values: every integrator but path once with each, named by it, each render's
// EXR recording the fraction it had.
TEST(Compare, EnvSceneFractionsRenderEachIntegratorOncePerFraction) {
  ScratchDir dir("compare_env");
  std::string out;
  ASSERT_EQ(run(std::string(NKRENDER_EXE) + " compare --width 16 --height 16 --spp 4 --grid-spp 4 --reference-spp 64 " +
                    "--crop 4,4,8,8 --threads 1 --integrator path,bdpt --sampler sobol --env-scene-fraction 1,0.5 " +
                    "--out " + dir.path,
                dir, out),
            0)
      << out;
  const nlohmann::json r = nlohmann::json::parse(nk::test::read_file(dir / "results.json"));
  const auto& at = r["results"]["4"];
  std::set<std::string> keys;
  for (const auto& [k, v] : at.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"random", "sobol", "bdpt@1:random", "bdpt@1:sobol", "bdpt@0.5:random",
                                         "bdpt@0.5:sobol"}));
  EXPECT_EQ(at["bdpt@0.5:sobol"]["integrator"], "bdpt@0.5");
  Imf::InputFile exr((dir / "sobol_bdpt@0.5_4spp.exr").c_str());
  EXPECT_EQ(exr.header().typedAttribute<Imf::StringAttribute>("nkrender_integrator").value(), "bdpt");
  EXPECT_EQ(exr.header().typedAttribute<Imf::DoubleAttribute>("nkrender_env_scene_fraction").value(), 0.5);
  EXPECT_NE(run(std::string(NKRENDER_EXE) + " compare --env-scene-fraction 0 --out " + dir.path, dir, out), 0);
  EXPECT_NE(out.find("--env-scene-fraction"), std::string::npos) << out;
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

// The mean of channel c over an EXR that compare wrote.
double exr_mean(const std::string& path, int c) {
  int w = 0, h = 0;
  const std::vector<float> rgb = nk::read_exr_rgb(path, w, h);
  double sum = 0;
  for (size_t i = c; i < rgb.size(); i += 3) sum += rgb[i];
  return sum / (static_cast<double>(w) * h);
}

// --transport reaches the renders and the references: two smooth gold mirrors at 45° (the periscope of
// spectral_test.cpp) give LUT(45°)² in RGB transport and Σ_λ w(λ) R(λ, 45°)² in spectral transport, so the
// spectral renders' means move from the RGB ones in the direction of the closed form, and the distance between
// the two references is the closed-form ΔE00 (≈ 3.1 in sRGB).
TEST(Compare, TransportReachesTheRendersAndTheReferences) {
  REQUIRE_DATA();
  const nkr::MetalLibrary lib = nkr::compiled_metals();
  const int gold = lib.find("gold");
  ASSERT_GE(gold, 0);
  const auto [lut2, spectral2] = nk::test::periscope_closed_form(lib, gold);
  const double closed_form = nk::delta_e_rgb(lut2, spectral2, nk::color_space(lib.color_space()));

  ScratchDir dir("compare_transport");
  const std::string scene = nk::test::write_file(dir.path, "periscope.json", nk::test::kPeriscope);
  std::string out;
  ASSERT_EQ(run(std::string(NKRENDER_EXE) + " compare " + scene +
                    " --width 8 --height 8 --spp 8,32 --grid-spp 32 --reference-spp 256 --crop 0,0,4,4 --threads 1 "
                    "--transport rgb,spectral --sampler sobol --data-dir " +
                    nk::test::data_root() + " --out " + dir.path,
                dir, out),
            0)
      << out;
  int references = 0;
  for (const auto& e : fs::directory_iterator(dir.path))
    references += e.path().filename().string().rfind("reference_", 0) == 0;
  EXPECT_EQ(references, 2);  // one per transport
  for (const std::string f : {"grid_32spp.png", "grid_32spp_spectral.png", "delta_e_references_spectral.png",
                              "delta_e_references_spectral.exr", "random_spectral_8spp.exr"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const nlohmann::json r = nlohmann::json::parse(nk::test::read_file(dir / "results.json"));
  EXPECT_EQ(r["transports"], nlohmann::json({"rgb", "spectral"}));
  EXPECT_EQ(r["samplers"], nlohmann::json({"random", "sobol"}));
  const auto& at = r["results"]["32"];
  EXPECT_EQ(at.size(), 4u);
  EXPECT_EQ(at["spectral:sobol"]["transport"], "spectral");
  EXPECT_EQ(at["sobol"]["transport"], "rgb");
  {
    Imf::InputFile exr((dir / "sobol_spectral_32spp.exr").c_str());
    EXPECT_EQ(exr.header().typedAttribute<Imf::StringAttribute>("nkrender_transport").value(), "spectral");
  }
  for (int c = 0; c < 3; ++c) {
    const double rgb = exr_mean(dir / "sobol_32spp.exr", c), spectral = exr_mean(dir / "sobol_spectral_32spp.exr", c);
    EXPECT_NEAR(rgb, lut2[c], 1e-4) << "channel " << c;
    EXPECT_NEAR(spectral, spectral2[c], 0.01) << "channel " << c;
    if (std::abs(spectral2[c] - lut2[c]) > 0.02) {  // the direction the closed form says
      EXPECT_GT((spectral - rgb) * (spectral2[c] - lut2[c]), 0) << "channel " << c;
    }
  }
  const auto& d = r["reference_distance"]["spectral"];
  EXPECT_EQ(d["from"], "rgb");
  EXPECT_NEAR(d["all_pixels"]["mean"].get<double>(), closed_form, 0.3);
  EXPECT_GT(d["all_pixels"]["fraction_above_2"].get<double>(), 0.9);
  // The transport table's time ratio, recomputed from the times and path counts compare reports.
  const auto per_path = [](const nlohmann::json& e) {
    return e["cpu_seconds"].get<double>() / e["paths"].get<double>();
  };
  EXPECT_NEAR(at["spectral:sobol"]["vs_rgb"]["cpu_time_per_path_ratio"].get<double>(),
              per_path(at["spectral:sobol"]) / per_path(at["sobol"]), 1e-9);
  EXPECT_NE(nk::test::read_file(dir / "efficiency.md").find("\npath (spectral):\n"), std::string::npos);
}

TEST(Compare, RepeatedTransportIsAClearError) {
  ScratchDir dir("compare_bad_transport");
  std::string out;
  EXPECT_NE(
      run(std::string(NKRENDER_EXE) + " compare --width 8 --height 8 --transport rgb,rgb --out " + dir.path, dir, out),
      0);
  EXPECT_NE(out.find("--transport: 'rgb' is listed twice"), std::string::npos) << out;
  EXPECT_NE(
      run(std::string(NKRENDER_EXE) + " compare --width 8 --height 8 --transport rgb,hsv --out " + dir.path, dir, out),
      0);
  EXPECT_NE(out.find("hsv"), std::string::npos) << out;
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
