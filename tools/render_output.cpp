#include "render_output.h"

#include <ImfDoubleAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>

#include <filesystem>

#include "atomic_file.h"
#include "color_space.h"
#include "image_io.h"
#include "sampler.h"

RenderRecord render_record(const nkr::Scene& scene, const nkr::RenderSettings& rs) {
  return {rs, scene.metals.fresnel_mode, scene.metals.multiscatter, scene.metals.color_space(),
          scene.spectral != nullptr};
}

Imf::Header render_header(int width, int height, const RenderRecord& r) {
  const nk::ColorSpace cs = nk::color_space(r.color_space);
  Imf::Header h = nk::exr_header(width, height, cs);
  h.insert("nkrender_color_space", Imf::StringAttribute(cs.name + " (linear)"));
  h.insert("nkrender_spp", Imf::IntAttribute(r.settings.spp));
  h.insert("nkrender_sampler", Imf::StringAttribute(r.settings.sampler));
  h.insert("nkrender_capitulum_randomisation",
           Imf::StringAttribute(nkr::capitulum_randomisation_name(r.settings.sampler_options.capitulum)));
  h.insert("nkrender_integrator", Imf::StringAttribute(r.settings.integrator.name));
  if (r.settings.integrator.name != "path")  // how the map's light subpaths started (no other integrator has any)
    h.insert("nkrender_env_scene_fraction", Imf::DoubleAttribute(r.settings.integrator.env_scene_fraction));
  h.insert("nkrender_fresnel", Imf::StringAttribute(nkr::to_string(r.fresnel)));
  h.insert("nkrender_multiscatter", Imf::StringAttribute(nkr::to_string(r.multiscatter)));
  h.insert("nkrender_seed", Imf::StringAttribute(std::to_string(r.settings.seed)));
  if (r.spectral) h.insert("nkrender_transport", Imf::StringAttribute("spectral"));
  if (r.time_budget > 0) h.insert("nkrender_time_budget_s", Imf::DoubleAttribute(r.time_budget));
  return h;
}

void write_render(const std::string& base, const nkr::Image& img, const RenderRecord& r) {
  const auto parent = std::filesystem::path(base).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const Imf::Header h = render_header(img.width, img.height, r);
  const std::vector<float> png = nk::display_rgb(img.rgb, nk::color_space(r.color_space));
  nk::StagedWrites files;  // both images or neither
  files.write(base + ".exr", [&](const std::string& tmp) { nk::write_exr_file(tmp, h, img.rgb, base + ".exr"); });
  files.write(base + ".png",
              [&](const std::string& tmp) { nk::write_png_file(tmp, img.width, img.height, png, base + ".png"); });
  files.commit();
}

std::string image_base(const std::string& out) {
  const std::filesystem::path p(out);
  return p.extension() == ".exr" || p.extension() == ".png" ? (p.parent_path() / p.stem()).string() : out;
}
