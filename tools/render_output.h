// What every nkrender command writes a render with: one record of how it was made, stamped into the EXR as
// the nkrender_* attributes, and one display conversion for the PNG.
#pragma once
#include <ImfHeader.h>

#include <string>

#include "metal_library.h"
#include "renderer.h"
#include "scene.h"

struct RenderRecord {
  nkr::RenderSettings settings;
  nkr::FresnelMode fresnel = nkr::FresnelMode::lut;
  nkr::Multiscatter multiscatter = nkr::Multiscatter::tables;
  std::string color_space = "srgb";  // the metals' linear space, the render's
  bool spectral = false;             // spectral transport (recorded only then: RGB renders stay byte-identical)
  double time_budget = 0;            // > 0: rendered for this many seconds (--time), settings.spp the spp reached
};

// The record of a render of `scene` with `rs` (its metals say the Fresnel mode, scattering and colour space).
RenderRecord render_record(const nkr::Scene& scene, const nkr::RenderSettings& rs);

// An EXR header for the render: its space's chromaticities and every nkrender_* attribute.
Imf::Header render_header(int width, int height, const RenderRecord& r);

// <base>.exr (linear, in the record's space) and <base>.png (sRGB, converted to it by display_rgb), both or
// neither; creates base's folder.
void write_render(const std::string& base, const nkr::Image& img, const RenderRecord& r);

// The output's base name: "-o out/x", "-o out/x.exr" and "-o out/x.png" all write out/x.exr and out/x.png.
std::string image_base(const std::string& out);
