// Dispersive dielectrics ("ior_dataset", dispersion.h): Malitson's fused silica against his Sellmeier formula
// written here, a prism's exit directions against Snell's law applied twice, the secondary lanes' termination
// unbiased (a glass slab in a white furnace and over a coloured plane), RGB transport at n_d, the scene
// file's errors, determinism, and vcm's subpaths, each terminating its own lanes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "bdpt.h"
#include "bsdf.h"
#include "image_stats.h"
#include "path_vertex.h"
#include "renderer.h"
#include "scene_file.h"
#include "spectral.h"
#include "surface_hit.h"
#include "test_support.h"

namespace nkr {
namespace {

constexpr const char* kSilica = "nk/refractiveindex/SiO2-Malitson.yml";

// Malitson 1965, J. Opt. Soc. Am. 55, 1205, eq. (1): n² − 1 = Σ B_i λ² / (λ² − C_i), λ in µm.
double malitson(double nm) {
  const double b[3] = {0.6961663, 0.4079426, 0.8974794}, c[3] = {0.0684043, 0.1162414, 9.896161};
  const double l2 = (nm / 1000) * (nm / 1000);
  double s = 1;
  for (int i = 0; i < 3; ++i) s += b[i] * l2 / (l2 - c[i] * c[i]);
  return std::sqrt(s);
}

RenderSettings settings(int w, int h, int spp, const std::string& integrator, uint64_t seed = 1, int threads = 2) {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.spp = spp, rs.seed = seed, rs.threads = threads;
  rs.integrator.name = integrator;
  return rs;
}

Image render_scene(const Scene& s, const RenderSettings& rs) {
  RenderStats stats;
  return render(s, rs, stats);
}

Scene spectral(Scene s) {
  enable_spectral_transport(s, nk::test::data_root());
  return s;
}

TEST(Dispersion, SilicaDatasetIsMalitsonsSellmeier) {
  REQUIRE_DATA();
  const DielectricIor d = load_dielectric_ior(kSilica, {nk::test::data_root()});
  for (double nm : {365.01, 404.66, 486.13, 656.27, 826.5})
    EXPECT_NEAR(d.at(static_cast<float>(nm)), malitson(nm), 1e-6);
  EXPECT_NEAR(d.n_d, malitson(587.56), 1e-6);
  EXPECT_NEAR(d.n_d, 1.4585, 1e-4);  // fused silica's catalogue n_d
}

const char* kSlab = R"({
  "camera": { "position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 30 },
  "environment": [1, 1, 1],
  "materials": { "glass": { "type": "dielectric", %s }, "plane": { "type": "diffuse", "albedo": [0.2, 0.5, 0.8] } },
  "objects": [
    { "type": "quad", "corner": [-5, 1, 5], "u": [10, 0, 0], "v": [0, 0, -10], "material": "glass" },
    { "type": "quad", "corner": [-5, 0.5, -5], "u": [10, 0, 0], "v": [0, 0, 10], "material": "glass" }%s
  ]
})";

Scene slab(const std::string& ior, bool plane) {
  const std::string plane_quad =
      plane ? R"(, { "type": "quad", "corner": [-5, 0, 5], "u": [10, 0, 0], "v": [0, 0, -10], "material": "plane" })"
            : "";
  char text[2048];
  std::snprintf(text, sizeof text, kSlab, ior.c_str(), plane_quad.c_str());
  return load_scene_text("slab.json", text, compiled_metals(), nk::test::data_root());
}

std::string dataset_ior() { return std::string("\"ior_dataset\": \"") + kSilica + "\""; }
std::string d_line_ior() {
  const DielectricIor d = load_dielectric_ior(kSilica, {nk::test::data_root()});
  return fmt::format("\"ior\": {:.9g}", d.n_d);  // round-trips the float
}

TEST(Dispersion, SceneFileErrorsNameTheFieldAndTheRange) {
  REQUIRE_DATA();
  auto error = [](const std::string& ior) {
    try {
      slab(ior, false);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string both = error(dataset_ior() + ", \"ior\": 1.5");
  EXPECT_NE(both.find("materials.glass.ior_dataset"), std::string::npos) << both;
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  // Hikari's BK7 formula is valid from 365.015 nm: short of spectral transport's 360.
  const std::string range = error(R"("ior_dataset": "nk/refractiveindex/J-BK7A-hikari.yml")");
  EXPECT_NE(range.find("materials.glass.ior_dataset"), std::string::npos) << range;
  EXPECT_NE(range.find("J-BK7A-hikari.yml: covers 365.015-2058.09 nm"), std::string::npos) << range;
  const std::string missing = error(R"("ior_dataset": "nk/refractiveindex/none.yml")");
  EXPECT_NE(missing.find("none.yml: not found"), std::string::npos) << missing;
}

// RGB transport takes the dataset's n_d: the same image, bit for bit, as the constant index n_d.
TEST(Dispersion, RgbTransportUsesTheDLineIndex) {
  REQUIRE_DATA();
  const RenderSettings rs = settings(16, 16, 8, "path");
  const Image a = render_scene(slab(dataset_ior(), true), rs), b = render_scene(slab(d_line_ior(), true), rs);
  EXPECT_EQ(a.rgb, b.rgb);
}

// An equilateral prism (apex up, extruded along z: three quads, outward normals) and a ray hitting its left
// face at 50° in the xy plane.
const char* kPrism = R"({
  "materials": { "glass": { "type": "dielectric", "ior_dataset": "nk/refractiveindex/SiO2-Malitson.yml" } },
  "objects": [
    { "type": "quad", "corner": [-1, 0, -1], "u": [2, 0, 0], "v": [0, 0, 2], "material": "glass" },
    { "type": "quad", "corner": [1, 0, -1], "u": [-1, 1.7320508, 0], "v": [0, 0, 2], "material": "glass" },
    { "type": "quad", "corner": [0, 1.7320508, -1], "u": [-1, -1.7320508, 0], "v": [0, 0, 2], "material": "glass" }
  ]
})";

// The direction a ray leaves the scene in, refracting wherever it can (u1 just below 1), at the hero
// wavelength nm of `p`; counts the refractions.
V3 trace(const Scene& s, Ray ray, int& refractions) {
  refractions = 0;
  for (int bounce = 0; bounce < 16; ++bounce) {
    Hit h;
    if (!s.intersect(ray, 1e30f, h)) return ray.d;
    const SurfaceHit sh = resolve_hit(s, h, -ray.d);
    const Frame frame(sh.ns);
    BsdfSample bs;
    if (!sample_bsdf(sh.m, s.metals, frame.to_local(-ray.d), h.front, {0.5f, 0.5f}, 0.9999999f, bs)) break;
    EXPECT_EQ(bs.weight.g, 0) << "the secondary lanes end at a dispersive refraction";
    const V3 wi = frame.to_world(bs.wi);
    const bool below = dot(wi, h.n) < 0;
    refractions += below;
    ray = {below ? h.p - h.n * kRayEpsilon : h.p + h.n * kRayEpsilon, wi};
  }
  return {0, 0, 0};
}

TEST(Dispersion, PrismExitDirectionIsSnellsLawTwice) {
  REQUIRE_DATA();
  const Scene s = spectral(load_scene_text("prism.json", kPrism, compiled_metals(), nk::test::data_root()));
  const double pi = std::acos(-1.0), apex = pi / 3, theta1 = 50 * pi / 180;
  const double phi_in = -pi / 6 + theta1;  // the left face's inward normal is at −30°
  const V3 d{static_cast<float>(std::cos(phi_in)), static_cast<float>(std::sin(phi_in)), 0};
  const V3 mid{-0.5f, 0.8660254f, 0};  // the left face's middle
  double last_deviation = 0;
  for (double nm : {700.0, 633.0, 550.0, 480.0, 400.0}) {
    PathSpectrum p = s.spectral->path(0.3f);
    const float pdf0 = p.pdf[0];
    p.nm[0] = static_cast<float>(nm);  // the hero at nm (only its index matters at a dispersive hit)
    V3 out;
    int refractions;
    {
      const PathSpectrumScope scope(&p);
      out = trace(s, {mid - d * 3, d}, refractions);
    }
    EXPECT_EQ(refractions, 2);
    EXPECT_TRUE(p.hero_only);
    EXPECT_EQ(p.pdf[0], pdf0 / 4);
    EXPECT_EQ(p.pdf[1], 0);
    EXPECT_EQ(p.to_rgb[3][1], 0);
    // Snell at the left face, the inside ray at A − θ2 to the right face's normal, Snell again.
    const double n = malitson(nm), theta2 = std::asin(std::sin(theta1) / n);
    const double theta4 = std::asin(n * std::sin(apex - theta2)), deviation = theta1 + theta4 - apex;
    const double phi_out = phi_in - deviation;
    EXPECT_NEAR(std::atan2(out.y, out.x), phi_out, 1e-4) << nm << " nm";
    EXPECT_NEAR(out.z, 0, 1e-6);
    EXPECT_GT(deviation, last_deviation) << "blue is deviated more than red";  // red first: decreasing nm
    last_deviation = deviation;
  }
}

// A constant index is not dispersive: every lane goes on, the wavelengths' densities untouched.
TEST(Dispersion, ConstantIndexKeepsAllFourLanes) {
  REQUIRE_DATA();
  std::string text = kPrism;
  const std::string dataset = R"("ior_dataset": "nk/refractiveindex/SiO2-Malitson.yml")";
  text.replace(text.find(dataset), dataset.size(), R"("ior": 1.5)");
  const Scene s = spectral(load_scene_text("prism.json", text, compiled_metals(), nk::test::data_root()));
  PathSpectrum p = s.spectral->path(0.3f);
  const PathSpectrum before = p;
  const PathSpectrumScope scope(&p);
  Hit h;
  const Ray ray{{-3, 0.8660254f, 0}, {1, 0, 0}};
  ASSERT_TRUE(s.intersect(ray, 1e30f, h));
  const SurfaceHit sh = resolve_hit(s, h, -ray.d);
  const Frame frame(sh.ns);
  BsdfSample bs;
  ASSERT_TRUE(sample_bsdf(sh.m, s.metals, frame.to_local(-ray.d), h.front, {0.5f, 0.5f}, 0.9999999f, bs));
  EXPECT_FALSE(p.hero_only);
  EXPECT_EQ(p.pdf, before.pdf);
  EXPECT_NEAR(bs.weight.w, 1 / (1.5f * 1.5f), 1e-6);  // refracted in: radiance compressed by 1/η² in every lane
  EXPECT_EQ(bs.weight.r, bs.weight.w);
}

// Per-channel mean of an image.
Color image_mean(const Image& img) {
  double sum[3] = {0, 0, 0};
  for (size_t i = 0; i < img.rgb.size(); ++i) sum[i % 3] += img.rgb[i];
  const double n = static_cast<double>(img.rgb.size() / 3);
  return {static_cast<float>(sum[0] / n), static_cast<float>(sum[1] / n), static_cast<float>(sum[2] / n)};
}

// The standard error of the per-channel image mean of the average of renders a and b.
double mean_error(const Image& a, const Image& b) {
  return std::sqrt(test::pixel_variance(a, b, 0, 0, a.width, a.height) / (2.0 * a.width * a.height));
}

// A lossless slab in a white furnace: every path that ends in the environment carries 1, whatever its
// wavelength and direction, so the image is white; with the termination weighed wrongly (no 4×, or the
// secondaries kept at pdf ≠ 0) it would be a quarter or a colour.
TEST(Dispersion, TerminationIsUnbiasedInAWhiteFurnace) {
  REQUIRE_DATA();
  const Scene s = spectral(slab(dataset_ior(), false));
  const Image a = render_scene(s, settings(24, 24, 32, "path", 1)),
              b = render_scene(s, settings(24, 24, 32, "path", 2));
  const Color ma = image_mean(a), mb = image_mean(b);
  const double err = mean_error(a, b);
  EXPECT_LT(err, 0.02);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR((ma[c] + mb[c]) / 2, 1, 4 * err + 2e-3) << c;  // 2e-3: depth 8 truncates
}

// Over a coloured plane the slab with Malitson's dispersion and the slab of constant n_d give the same colour
// within noise (their only difference, the reflections' dispersion, is far below it), in path tracing and in
// bdpt (whose light subpaths terminate too).
TEST(Dispersion, DispersiveSlabMatchesTheDLineSlab) {
  REQUIRE_DATA();
  const Scene disp = spectral(slab(dataset_ior(), true)), flat = spectral(slab(d_line_ior(), true));
  for (const char* integrator : {"path", "bdpt"}) {
    auto pair = [&](const Scene& s, Color& m) {
      const Image a = render_scene(s, settings(24, 24, 32, integrator, 1)),
                  b = render_scene(s, settings(24, 24, 32, integrator, 2));
      const Color ma = image_mean(a), mb = image_mean(b);
      m = (ma + mb) * 0.5f;
      return mean_error(a, b);
    };
    Color md, mf;
    const double ed = pair(disp, md), ef = pair(flat, mf), sigma = std::sqrt(ed * ed + ef * ef);
    EXPECT_LT(ed, 0.02) << integrator;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(md[c], mf[c], 4 * sigma) << integrator << " channel " << c;
    EXPECT_GT(mf[2], 1.5 * mf[0]) << "the plane's blue shows through";
  }
}

// The prism scene's light tracing (path+light splats through the prism) on 1 and 2 threads.
TEST(Dispersion, SpectralRenderIsDeterministicAcrossThreads) {
  REQUIRE_DATA();
  const Scene s = spectral(
      load_scene_file(std::string(TESTS_DIR) + "/../scenes/prism.json", compiled_metals(), nk::test::data_root()));
  for (const char* integrator : {"path+light", "path"}) {
    const Image one = render_scene(s, settings(32, 18, 2, integrator, 3, 1)),
                two = render_scene(s, settings(32, 18, 2, integrator, 3, 2));
    EXPECT_EQ(one.rgb, two.rgb) << integrator;
  }
}

// The image mean over `seeds` renders and its standard error from their spread. vcm's iteration shares one
// wavelength set among all its pixels, so its colour noise is correlated across the image: a per-pixel variance
// (mean_error) would understate it.
struct SeedMean {
  Color mean;
  double error[3];
};
SeedMean seed_mean(const Scene& s, int size, int spp, const std::string& integrator, int seeds) {
  std::vector<Color> m;
  for (int k = 0; k < seeds; ++k) m.push_back(image_mean(render_scene(s, settings(size, size, spp, integrator, 11 + k, 1))));
  SeedMean r{};
  for (const Color& c : m) r.mean += c * (1.0f / seeds);
  for (int c = 0; c < 3; ++c) {
    double v = 0;
    for (const Color& x : m) v += (x[c] - r.mean[c]) * (x[c] - r.mean[c]);
    r.error[c] = std::sqrt(v / (seeds - 1) / seeds);
  }
  return r;
}

// The slab over the coloured plane, the environment black, the camera and a lamp placed so that the paths
// that carry the image cross the glass on the camera's side:
// - "camera above": the camera looks down through the slab, a small spherical lamp under it lights the plane
//   directly; merges (vm, vcm) and next-event estimation (bpt, vcm) at the plane carry the image, their camera
//   subpaths hero-only from the first vertex on;
// - "lamp above": a lamp over the slab lights the plane through it, the camera under the slab looks at the
//   plane; camera paths that find the lamp (s = 0) carry it, hero-only from the plane's bounce on.
const char* kSandwich = R"({
  "camera": { "position": %s, "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 30 },
  "environment": [0, 0, 0],
  "materials": { "glass": { "type": "dielectric", "ior_dataset": "nk/refractiveindex/SiO2-Malitson.yml" },
                 "plane": { "type": "diffuse", "albedo": [0.2, 0.5, 0.8] },
                 "lamp": { "type": "diffuse", "albedo": [0, 0, 0], "emission": %s } },
  "objects": [
    { "type": "quad", "corner": [-5, 1, 5], "u": [10, 0, 0], "v": [0, 0, -10], "material": "glass" },
    { "type": "quad", "corner": [-5, 0.5, -5], "u": [10, 0, 0], "v": [0, 0, 10], "material": "glass" },
    { "type": "quad", "corner": [-5, 0, 5], "u": [10, 0, 0], "v": [0, 0, -10], "material": "plane" },
    %s
  ]
})";
Scene sandwich(bool camera_above) {
  char text[4096];
  if (camera_above)
    std::snprintf(text, sizeof text, kSandwich, "[0, 3, 0]", "[40, 40, 40]",
                  R"({ "type": "sphere", "center": [1, 0.25, 0], "radius": 0.1, "material": "lamp" })");
  else
    std::snprintf(text, sizeof text, kSandwich, "[0, 0.4, 1.6]", "[8, 8, 8]",
                  R"({ "type": "quad", "corner": [-1, 4, -1], "u": [2, 0, 0], "v": [0, 0, 2], "material": "lamp" })");
  return spectral(load_scene_text("sandwich.json", text, compiled_metals(), nk::test::data_root()));
}

// vcm, merging alone and its bidirectional path tracer against the path tracer (whose termination the furnace
// above checks), in spectral transport through the dispersive slab. Each subpath terminates its own copy of
// the iteration's lanes, and a path that lost them on either side counts the hero four times, once
// (lanes.h: hero_lanes): without the 4 the glass's light is a quarter, counted per side it is 4× too bright
// (checked: either change, or dropping the camera side's flag in a merge, next-event estimation or s = 0,
// fails this test; the light side's flags are LightSubpathVerticesRecordTheirLanes's).
TEST(Dispersion, VcmSubpathsTerminateTheirOwnLanes) {
  REQUIRE_DATA();
  for (const bool camera_above : {true, false}) {
    const Scene s = sandwich(camera_above);
    const char* name = camera_above ? "camera above" : "lamp above";
    const SeedMean ref = seed_mean(s, 8, 1024, "path", 8);
    for (const char* integrator : {"vcm", "vm", "bpt"}) {
      const SeedMean m = seed_mean(s, 6, 512, integrator, 8);
      for (int c = 0; c < 3; ++c) {
        const double sigma = std::hypot(ref.error[c], m.error[c]);
        // Green has the least colour noise (one wavelength's red or blue is often negative in sRGB).
        if (c == 1) {
          EXPECT_LT(sigma, 0.05 * ref.mean[c]) << name << ", " << integrator << ": too noisy to tell";
        }
        EXPECT_NEAR(m.mean[c], ref.mean[c], 5 * sigma) << name << ", " << integrator << " channel " << c;
      }
    }
    EXPECT_GT(ref.mean[2], 1.5 * ref.mean[0]) << name << ": the plane's blue";
  }
}

// Light subpaths through the slab: a vertex records whether the subpath's own lanes were terminated before it
// (Vertex::hero_only, which vcm's joins, merges and light tracing read), that is whether an earlier vertex is
// the dispersive glass; never in RGB transport. (The renders above barely weigh light tracing and merges of
// such subpaths: the path tracer's strategies take almost all the weight of paths through the glass.)
TEST(Dispersion, LightSubpathVerticesRecordTheirLanes) {
  REQUIRE_DATA();
  const Scene spec = sandwich(false);
  Scene rgb = spec;
  rgb.spectral.reset();
  IntegratorSettings set;
  int through_glass = 0;
  for (const Scene* s : {&spec, static_cast<const Scene*>(&rgb)}) {
    const PathContext pc{*s, set, 1.0f};
    const auto sampler = make_sampler("random", 5);
    const SampleLayout layout = bdpt_layout(set);  // the sampler keeps it by reference
    sampler->set_layout(layout);
    std::vector<Vertex> path(set.max_depth + 1);
    for (int k = 0; k < 200; ++k) {
      PathSpectrum lanes = s->spectral ? s->spectral->path((k + 0.5f) / 200) : PathSpectrum{};
      const PathSpectrumScope scope(s->spectral ? &lanes : nullptr);
      sampler->start(k % 8, k / 8, 0, 1);
      const int n = light_subpath(pc, *sampler, path.data());
      bool crossed = false;
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(path[i].hero_only, crossed && s == &spec) << "path " << k << " vertex " << i;
        crossed = crossed || (path[i].type == Vertex::kSurface && path[i].m.type == MaterialType::dielectric);
      }
      if (s != &spec) continue;
      through_glass += crossed && n > 3;
      EXPECT_EQ(lanes.hero_only, crossed);
    }
  }
  EXPECT_GT(through_glass, 50);
}

// vcm's light and camera subpaths end in the white furnace's uniform environment through the lossless slab.
TEST(Dispersion, VcmFurnaceIsWhite) {
  REQUIRE_DATA();
  const Scene s = spectral(slab(dataset_ior(), false));
  const SeedMean m = seed_mean(s, 8, 64, "vcm", 6);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(m.error[c], 0.02) << c;
    EXPECT_NEAR(m.mean[c], 1, 4 * m.error[c] + 2e-3) << c;  // 2e-3: depth 8 truncates
  }
}

// The prism scene in vcm (its light tracing and merges through the prism) on 1 and 2 threads.
TEST(Dispersion, VcmSpectralRenderIsDeterministicAcrossThreads) {
  REQUIRE_DATA();
  const Scene s = spectral(
      load_scene_file(std::string(TESTS_DIR) + "/../scenes/prism.json", compiled_metals(), nk::test::data_root()));
  const Image one = render_scene(s, settings(32, 18, 2, "vcm", 3, 1)), two = render_scene(s, settings(32, 18, 2, "vcm", 3, 2));
  EXPECT_EQ(one.rgb, two.rgb);
}

}  // namespace
}  // namespace nkr
