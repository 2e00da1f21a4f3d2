// --fresnel schlick|f82: the metals' tables replaced by the cheap models, parameters from each LUT.
#include <gtest/gtest.h>

#include "cheap_fresnel.h"
#include "cheap_models.h"
#include "metals.h"
#include "pcg.h"
#include "renderer.h"
#include "scene_file.h"

namespace nkr {
namespace {

nk::Vec3 vec(Color c) { return {c.r, c.g, c.b}; }

TEST(CheapFresnel, TablesAreTheFormulasWithTheLutsOwnParameters) {
  const MetalLibrary exact = compiled_metals();
  for (CheapFresnel model : {CheapFresnel::schlick, CheapFresnel::f82_tint}) {
    MetalLibrary cheap = compiled_metals();
    use_cheap_fresnel(cheap, model);
    for (const char* name : {"gold", "copper", "aluminium"}) {
      const int m = exact.find(name);
      ASSERT_GE(m, 0) << name;
      const nk::Vec3 f0 = vec(exact.fresnel(m, 1)), f82 = vec(exact.fresnel(m, static_cast<float>(nk::kF82Mu)));
      const nk::F82Tint fit = nk::fit_f82_tint(f0, f82);
      Pcg32 rng(3, 4);
      for (int i = 0; i < 2000; ++i) {
        const float mu = i == 0 ? 1.0f : i == 1 ? 0.0f : rng.uniform();
        const nk::Vec3 want = model == CheapFresnel::schlick ? nk::schlick(f0, mu) : nk::f82_tint(fit, mu);
        const Color got = cheap.fresnel(m, mu);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], want[c], 2e-6) << name << " mu " << mu;
      }
      // Both start at the LUT's F0 and end at 1; F82-tint also meets the LUT at μ̄ = 1/7.
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(cheap.fresnel(m, 1)[c], f0[c], 1e-6) << name;
        EXPECT_NEAR(cheap.fresnel(m, 0)[c], 1, 1e-6) << name;
      }
      if (model == CheapFresnel::f82_tint) {
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(cheap.fresnel(m, static_cast<float>(nk::kF82Mu))[c], f82[c], 2e-6) << name;
      }
    }
  }
}

TEST(CheapFresnel, MirrorGoldSphereRendersTheModel) {
  // Each pixel of a mirror sphere in a white environment is F at its angle: the centre is F0 under every
  // mode; towards the rim they part.
  auto render_mode = [](bool cheap) {
    MetalLibrary metals = compiled_metals();
    if (cheap) use_cheap_fresnel(metals, CheapFresnel::schlick);
    const Scene s = load_scene_file(std::string(TESTS_DIR) + "/scenes/mirror_gold.json", std::move(metals));
    RenderSettings rs;
    rs.width = rs.height = 33, rs.spp = 4;
    RenderStats stats;
    return render(s, rs, stats);
  };
  const Image lut = render_mode(false), schlick = render_mode(true);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(lut.at(16, 16)[c], schlick.at(16, 16)[c], 2e-4);
  float worst = 0;
  for (size_t i = 0; i < lut.rgb.size(); ++i) worst = std::max(worst, std::abs(lut.rgb[i] - schlick.rgb[i]));
  EXPECT_GT(worst, 0.02f);
}

}  // namespace
}  // namespace nkr
