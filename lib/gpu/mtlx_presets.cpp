// <name>.mtlx: a bare metal as a MaterialX 1.39 OpenPBR Surface, for engines that take parameters rather than
// tables. OpenPBR's metal Fresnel is the F82-tint model (Hoffman 2023, in Kutz et al.'s notation): base_color is
// F0 and specular_color the tint F(1/7) / Schlick(1/7), the fit nkc already makes (cheap_models.h).
#include <fmt/format.h>

#include "gpu_outputs.h"

namespace nk::gpu {

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// No "--" inside an XML comment.
std::string comment_safe(std::string s) {
  for (size_t i; (i = s.find("--")) != std::string::npos;) s.replace(i, 2, "-");
  return s;
}

// MaterialX's names for the linear spaces (its default colour management has no Rec.2020: lin_rec2020 is the
// Color Interop Forum's name, known to OCIO-based pipelines).
std::string mtlx_colorspace(const std::string& space) {
  return space == "acescg" ? "acescg" : space == "rec2020" ? "lin_rec2020" : "lin_rec709";
}

std::string color3(const Vec3& v) { return fmt::format("{:.6f}, {:.6f}, {:.6f}", v[0], v[1], v[2]); }

}  // namespace

std::string mtlx_preset(const CompiledMaterial& m, const Recipe& s) {
  const F82Tint& f = m.models.f82;
  const ModelError& e = m.models.f82_error;
  bool outside = false;
  for (const Vec3* v : {&f.f0, &f.tint})
    for (double x : *v) outside |= x < 0 || x > 1;
  const std::string id = m.entry.name;
  return fmt::format(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<!--
  {0}.mtlx: written by nkc. {1} from {2} as an OpenPBR Surface metal (MaterialX 1.39).
  base_color = F0, the exact reflectance at normal incidence; specular_color = the F82 tint F(1/7) / Schlick(1/7), so that
  OpenPBR's F82-tint Fresnel meets the exact value at cos theta = 1/7 (81.8 deg). Linear {3}, illuminant {4}, {5}.
  The F82-tint curve against the exact Fresnel of the measured n, k: CIEDE2000 max {6:.2f} (at {7:.1f} deg), mean {8:.2f}.{9}
  specular_roughness is 0 (the data are of polished samples): set your surface's roughness.
-->
<materialx version="1.39" colorspace="{10}">
  <open_pbr_surface name="SR_{0}" type="surfaceshader">
    <input name="base_weight" type="float" value="1.0" />
    <input name="base_color" type="color3" value="{11}" />
    <input name="base_metalness" type="float" value="1.0" />
    <input name="specular_weight" type="float" value="1.0" />
    <input name="specular_color" type="color3" value="{12}" />
    <input name="specular_roughness" type="float" value="0.0" />
  </open_pbr_surface>
  <surfacematerial name="M_{0}" type="material" doc="{13}">
    <input name="surfaceshader" type="surfaceshader" nodename="SR_{0}" />
  </surfacematerial>
</materialx>
)",
      id, comment_safe(m.entry.display_name), comment_safe(m.table.source), s.space, s.illuminant,
      comment_safe(s.observer), e.max_de, e.angle_of_max_deg, e.mean_de,
      outside ? "\n  Some components lie outside [0, 1]: the metal is outside this space's gamut (values kept, not "
                "clamped)."
              : "",
      mtlx_colorspace(s.space), color3(f.f0), color3(f.tint),
      xml_escape(m.entry.display_name + " (" + m.table.source + "): " + m.table.citation + "; F0 and F82 tint by nkc"));
}

}  // namespace nk::gpu
