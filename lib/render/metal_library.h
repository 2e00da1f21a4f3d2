// The metals a scene can name: LUTs compiled into the renderer from generated/, or loaded at run time
// from a manifest and its EXR atlas; optionally replaced by the full spectral Fresnel integral.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "lut.h"
#include "nk_lut.h"
#include "vecmath.h"

namespace nkr {

struct MetalLibrary {
  std::vector<nklut::Lut> luts;
  std::vector<std::shared_ptr<std::vector<float>>> storage;  // owns run-time loaded LUT data
  std::vector<std::shared_ptr<std::string>> strings;         // owns run-time metadata text

  // --fresnel spectral: per metal, n + ik on the grid, integrated at every hit.
  bool spectral = false;
  std::vector<std::vector<nk::FresnelMedium>> media;
  std::shared_ptr<nk::Colorimetry> colorimetry;

  int find(const std::string& name) const;  // -1 if unknown
  std::string known_names() const;

  V3 fresnel(int metal, float cos_theta) const {
    if (spectral) {
      const nk::Vec3 v = nk::spectral_rgb(media[metal], *colorimetry, std::clamp(cos_theta, 0.0f, 1.0f));
      return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    }
    const nklut::Rgb c = nklut::lookup(luts[metal], cos_theta);
    return {c.r, c.g, c.b};
  }
};

// The LUTs compiled in from generated/metals.h.
MetalLibrary compiled_metals();

// A manifest.json written by nkc, with the metals.exr beside it.
MetalLibrary load_manifest_metals(const std::string& manifest_path);

// Switch to the spectral integral: each metal's dataset is found again (data search path, nk_data/)
// and compiled with the LUT's own settings, so the two modes differ only by the LUT.
void enable_spectral_fresnel(MetalLibrary& lib, const std::string& data_dir);

}  // namespace nkr
