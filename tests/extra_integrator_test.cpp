// An integrator added from outside the renderer's files: this file alone defines and registers "albedo"
// (the first hit's albedo), and the renderer then makes it by name like the built-in ones.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "metal_library.h"
#include "pixel_integrator.h"
#include "renderer.h"
#include "surface_hit.h"

namespace nkr {
namespace {

class AlbedoIntegrator final : public PixelIntegrator {
  Color li(const Scene& s, const RenderSettings&, const Ray& ray, Sampler&, std::vector<Splat>&) const override {
    Hit h;
    if (!s.intersect(ray, 1e30f, h)) return {};
    return resolve_hit(s, h, -ray.d).m.albedo;
  }
};

const IntegratorRegistrar kAlbedo("albedo",
                                  [](const IntegratorSettings&) { return std::make_unique<AlbedoIntegrator>(); });

TEST(ExtraIntegrator, IsListedAfterTheBuiltInOnesAndInTheErrorText) {
  EXPECT_EQ(integrator_names(), (std::vector<std::string>{"path", "bdpt", "path+light", "vcm", "vm", "bpt", "albedo"}));
  IntegratorSettings unknown;
  unknown.name = "nope";
  try {
    make_integrator(unknown);
    FAIL() << "no error for an unknown integrator";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown integrator 'nope': expected path, bdpt, path+light, vcm, vm, bpt or albedo");
  }
  EXPECT_THROW(register_integrator("albedo", [](const IntegratorSettings&) { return nullptr; }), std::logic_error);
}

TEST(ExtraIntegrator, RendersTheFirstHitsAlbedo) {
  const Scene s = default_scene(compiled_metals());
  RenderSettings rs;
  rs.width = rs.height = 32, rs.spp = 4, rs.threads = 2, rs.integrator.name = "albedo";
  RenderStats stats;
  const Image img = render(s, rs, stats);
  ASSERT_EQ(img.rgb.size(), 32u * 32u * 3u);
  EXPECT_FALSE(stats.interrupted);
  auto expect_pixel = [&](int x, int y, Color albedo) {
    const float* p = &img.rgb[(static_cast<size_t>(y) * 32 + x) * 3];
    EXPECT_NEAR(p[0], albedo.r, 1e-6f) << x << "," << y;
    EXPECT_NEAR(p[1], albedo.g, 1e-6f) << x << "," << y;
    EXPECT_NEAR(p[2], albedo.b, 1e-6f) << x << "," << y;
  };
  // The default box's paints (scene.cpp): the image centre sees the white back wall, a pixel near the left
  // edge at mid height the red wall (its rays reach x = −1 at z ≈ 0.5, in front of the back wall).
  expect_pixel(16, 15, {0.725f, 0.71f, 0.68f});
  expect_pixel(2, 15, {0.63f, 0.065f, 0.05f});
  expect_pixel(29, 15, {0.14f, 0.45f, 0.091f});  // and the green one on the right
}

}  // namespace
}  // namespace nkr
