// Equal-time efficiency of the integrators, 1 / (MSE × CPU seconds), each against one long reference, as the
// Integrators table in docs/studies/integrators.md reports it. Not a Google Benchmark (one run per render, minutes each):
//   (built with the project)
//   build/integrator_efficiency <scene.json | box> <width> <height> <reference spp> <integrator> [<render> <spp>]...
// each <render> is an integrator (path, bdpt, path+light), optionally with a sampler, `bdpt:sobol` (default random);
// e.g. `build/integrator_efficiency box 64 64 1024 bdpt path 64 bdpt 64 path:sobol 64 bdpt:sobol 64`. The reference is
// two renders of half the spp each (random sampler, seeds 12345 and 12346), cached in out/integrators/ under the
// SHA-256 of the scene file and the settings; half the squared difference of the halves, halved again, estimates the
// mean's own squared error, which is subtracted from each MSE (the compared renders' MSE against a noisy reference is
// their own plus the reference's). The compared renders use seed 1 and 2 threads. It prints the share of the squared
// error on pixels whose centre ray first sees a specular surface (glass or a mirror), where light paths through them
// show.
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

RenderSettings settings(int w, int h, int spp, const std::string& integrator, uint64_t seed,
                        const std::string& sampler) {
  RenderSettings rs;
  rs.width = w, rs.height = h, rs.spp = spp, rs.seed = seed, rs.threads = 2, rs.sampler = sampler;
  rs.integrator.name = integrator;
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
                 "usage: %s <scene.json|box> <width> <height> <reference spp> <integrator> [<integrator>[:sampler] "
                 "<spp>]...\n",
                 argv[0]);
    return 2;
  }
  try {
    const std::string file = argv[1];
    const int w = std::atoi(argv[2]), h = std::atoi(argv[3]), ref_spp = std::atoi(argv[4]);
    if (w <= 0 || h <= 0 || ref_spp < 2)
      throw std::runtime_error("width and height must be positive, reference spp ≥ 2");
    make_integrator({argv[5]});              // throws naming the known integrators
    for (int k = 6; k + 1 < argc; k += 2) {  // every render's arguments checked before the long reference
      const std::string what = argv[k];
      make_integrator({what.substr(0, what.find(':'))});
      if (what.find(':') != std::string::npos) make_sampler(what.substr(what.find(':') + 1), 1);
      if (std::atoi(argv[k + 1]) <= 0)
        throw std::runtime_error(std::string("spp must be positive, got '") + argv[k + 1] + "'");
    }
    const Scene s = file == "box" ? default_scene(compiled_metals()) : load_scene_file(file, compiled_metals());

    const std::string key = (file == "box" ? std::string("box") : nk::sha256_file(file)) + " " + argv[2] + "x" +
                            argv[3] + " " + argv[4] + " " + argv[5] + " halves";
    const std::string dir = "out/integrators",
                      cache = dir + "/reference_" + nk::sha256_text(key).substr(0, 16) + ".bin";
    const size_t n = size_t(w) * h * 3;
    Image half[2] = {{w, h, std::vector<float>(n)}, {w, h, std::vector<float>(n)}};
    if (std::ifstream in{cache, std::ios::binary}) {
      for (Image& img : half) in.read(reinterpret_cast<char*>(img.rgb.data()), std::streamsize(n * 4));
    } else {
      double seconds = 0;
      for (int k = 0; k < 2; ++k) {
        RenderStats st;
        half[k] = render(s, settings(w, h, ref_spp / 2, argv[5], 12345 + k, "random"), st);
        seconds += st.seconds;
      }
      std::filesystem::create_directories(dir);
      std::ofstream out(cache, std::ios::binary);
      for (const Image& img : half) out.write(reinterpret_cast<const char*>(img.rgb.data()), std::streamsize(n * 4));
      std::printf("reference: %s, 2 × %d spp, %.1f s (cached as %s)\n", argv[5], ref_spp / 2, seconds, cache.c_str());
    }
    Image ref{w, h, std::vector<float>(n)};
    for (size_t i = 0; i < n; ++i) ref.rgb[i] = 0.5f * (half[0].rgb[i] + half[1].rgb[i]);
    // E|h0 − h1|² = 2 σ²_half = 4 σ²_mean.
    const double ref_mse = rmse(half[0], half[1]) * rmse(half[0], half[1]) / 4;
    std::printf("reference's own MSE (estimated): %.4g\n", ref_mse);
    double eff_path = 0;
    for (int k = 6; k + 1 < argc; k += 2) {
      const std::string what = argv[k];
      const size_t colon = what.find(':');
      const std::string method = what.substr(0, colon),
                        sampler = colon == std::string::npos ? "random" : what.substr(colon + 1);
      const int spp = std::atoi(argv[k + 1]);
      if (spp <= 0) throw std::runtime_error(std::string("spp must be positive, got '") + argv[k + 1] + "'");
      RenderStats st;
      const Image img = render(s, settings(w, h, spp, method, 1, sampler), st);
      const double raw = rmse(img, ref) * rmse(img, ref), m = raw - ref_mse;
      const double eff = m > 0 ? 1 / (m * st.cpu_seconds) : 0;
      if (method == "path" && sampler == "random" && eff_path == 0) eff_path = eff;
      std::printf(
          "%s %d spp: MSE %.4g (%.4g before the reference's is subtracted), %.2f s wall, %.2f s CPU, %.0f k paths per "
          "CPU second, efficiency %.4g",
          what.c_str(), spp, m, raw, st.seconds, st.cpu_seconds, double(w) * h * spp / st.cpu_seconds / 1e3, eff);
      if (eff_path > 0) std::printf(" = %.2f × path's", eff / eff_path);
      std::printf("; specular-first pixels hold %.0f%% of the error\n", 100 * specular_share(s, img, ref));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "integrator_efficiency: %s\n", e.what());
    return 1;
  }
  return 0;
}
