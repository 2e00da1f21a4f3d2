#include "gpu_outputs.h"

#include <filesystem>

namespace nk::gpu {

void write_gpu_outputs(StagedWrites& files, const std::string& out_dir, const CompileResult& r) {
  auto out = [&](const std::string& name) { return (std::filesystem::path(out_dir) / name).string(); };
  for (const Texture& t : gpu_textures(r)) {
    const std::string exr = out(t.name + ".exr");
    files.write(exr, [&](const std::string& tmp) { write_half_exr(tmp, exr, t, r.colorimetry.space); });
    files.write_text(out(t.name + ".ktx2"), ktx2_bytes(t, r.recipe.space));
  }
  files.write_text(out("nk_lut.glsl"), glsl_include(r));
  files.write_text(out("nk_lut.hlsl"), hlsl_include(r));
  for (const CompiledMaterial& m : r.materials)
    if (!m.film) files.write_text(out(m.entry.name + ".mtlx"), mtlx_preset(m, r.recipe));
}

}  // namespace nk::gpu
