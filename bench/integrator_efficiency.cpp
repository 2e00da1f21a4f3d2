// Equal-time efficiency of the integrators, 1 / (MSE × CPU seconds), each against one long reference, as the
// README's Integrators table reports it. Not a Google Benchmark (one run per render, minutes each):
//   cmake --build build --target integrator_efficiency
//   build/integrator_efficiency <scene.json | box> <width> <height> <reference spp> <path|bdpt> [<path|bdpt> <spp>]...
// e.g. `build/integrator_efficiency box 64 64 1024 bdpt path 64 bdpt 64`. The reference (seed 12345) is
// cached in out/integrators/ under the SHA-256 of the scene file and the settings; the compared renders use
// seed 1 and 2 threads. It also prints the share of the squared error on pixels whose centre ray first sees a
// specular surface (glass or a mirror), where light paths through them show.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "image_compare.h"
#include "renderer.h"
#include "scene_file.h"
#include "sha256.h"

namespace {

using namespace nkr;

RenderSettings settings(int w, int h, int spp, bool bdpt, uint64_t seed) {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.spp = spp, rs.seed = seed, rs.threads = 2;
  if (bdpt) rs.integrator.method = IntegratorSettings::Method::bdpt;
  return rs;
}

// The fraction of the squared error on pixels whose centre ray first meets glass or a mirror.
double specular_share(const Scene& s, const Image& img, const Image& ref) {
  double se[2] = {0, 0};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      Hit hit;
      const Ray r =
          s.camera.ray((x + 0.5f) / img.width, (y + 0.5f) / img.height, float(img.width) / img.height, {0.5f, 0.5f});
      bool specular = false;
      if (s.intersect(r, 1e30f, hit)) {
        const Material& m = s.materials[hit.material];
        specular = m.type == MaterialType::dielectric || (m.type == MaterialType::conductor && m.roughness < 1e-3f);
      }
      for (int c = 0; c < 3; ++c) {
        const size_t i = (size_t(y) * img.width + x) * 3 + c;
        se[specular] += (double(img.rgb[i]) - ref.rgb[i]) * (double(img.rgb[i]) - ref.rgb[i]);
      }
    }
  return se[1] / (se[0] + se[1]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 8 || (argc - 6) % 2 != 0) {
    std::fprintf(stderr,
                 "usage: %s <scene.json|box> <width> <height> <reference spp> <path|bdpt> [<path|bdpt> <spp>]...\n",
                 argv[0]);
    return 2;
  }
  try {
    const std::string file = argv[1];
    const int w = std::atoi(argv[2]), h = std::atoi(argv[3]), ref_spp = std::atoi(argv[4]);
    const bool ref_bdpt = std::strcmp(argv[5], "bdpt") == 0;
    if (w <= 0 || h <= 0 || ref_spp <= 0) throw std::runtime_error("width, height and reference spp must be positive");
    const Scene s = file == "box" ? default_scene(compiled_metals()) : load_scene_file(file, compiled_metals());

    const std::string key = (file == "box" ? std::string("box") : nk::sha256_file(file)) + " " + argv[2] + "x" +
                            argv[3] + " " + argv[4] + " " + argv[5];
    const std::string dir = "out/integrators",
                      cache = dir + "/reference_" + nk::sha256_text(key).substr(0, 16) + ".bin";
    Image ref{w, h, std::vector<float>(size_t(w) * h * 3)};
    if (std::ifstream in{cache, std::ios::binary}) {
      in.read(reinterpret_cast<char*>(ref.rgb.data()), std::streamsize(ref.rgb.size() * 4));
    } else {
      RenderStats st;
      ref = render(s, settings(w, h, ref_spp, ref_bdpt, 12345), st);
      std::filesystem::create_directories(dir);
      std::ofstream(cache, std::ios::binary)
          .write(reinterpret_cast<const char*>(ref.rgb.data()), std::streamsize(ref.rgb.size() * 4));
      std::printf("reference: %s, %d spp, %.1f s (cached as %s)\n", argv[5], ref_spp, st.seconds, cache.c_str());
    }
    double eff[2] = {0, 0};
    for (int k = 6; k + 1 < argc; k += 2) {
      const bool bdpt = std::strcmp(argv[k], "bdpt") == 0;
      const int spp = std::atoi(argv[k + 1]);
      RenderStats st;
      const Image img = render(s, settings(w, h, spp, bdpt, 1), st);
      const double m = rmse(img, ref) * rmse(img, ref);
      eff[bdpt] = 1 / (m * st.cpu_seconds);
      std::printf(
          "%s %d spp: MSE %.4g, %.2f s wall, %.2f s CPU, efficiency %.4g; specular-first pixels hold %.0f%% of the "
          "error\n",
          argv[k], spp, m, st.seconds, st.cpu_seconds, eff[bdpt], 100 * specular_share(s, img, ref));
    }
    if (eff[0] > 0 && eff[1] > 0) std::printf("bdpt / path efficiency: %.2f\n", eff[1] / eff[0]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "integrator_efficiency: %s\n", e.what());
    return 1;
  }
  return 0;
}
