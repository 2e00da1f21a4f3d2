// nkc's outputs for GPUs and engines, written beside the C++ headers (docs/using-the-luts.md, "Textures and shaders"):
//   metals_lut_half.exr/.ktx2    every bare LUT, one row per material, half float
//   metals_rough_half.exr/.ktx2  the E and E_F(μ, r) blocks of metals_rough.exr, half float
//   <name>_film_half.exr/.ktx2   a coated material's (angle × thickness) table, half float
//   nk_lut.glsl, nk_lut.hlsl     cos θ → texture coordinate → RGB for each of them
//   <name>.mtlx                  a MaterialX / OpenPBR preset per bare metal: F0 and the F82 tint
// Texel centres sit on the table's entries (texture_layout.h); the data are linear RGB in the compile's space.
#pragma once
#include <string>
#include <vector>

#include "atomic_file.h"
#include "compile_catalog.h"
#include "recipe_attributes.h"
#include "texture_layout.h"

namespace nk::gpu {

// One texture: its pixels and the attributes that name its axes, parametrisation and mapping.
struct Texture {
  std::string name;  // file stem, e.g. "metals_lut_half"
  Image image;
  std::vector<Attribute> attributes;  // written into the EXR (typed) and the KTX2 (as text)
  std::string rows_key;  // the attribute listing what each row or block is ("nkc_materials", "nkc_blocks"), if any
  std::vector<std::string> rows;
};

std::vector<Texture> gpu_textures(const CompileResult& r);  // the LUT atlas, the rough blocks, one per film

// OpenEXR, RGB half, ZIP, written into `file` (`path` names it in errors).
void write_half_exr(const std::string& file, const std::string& path, const Texture& t, const ColorSpace& cs);
// KTX 2.0, one level, VK_FORMAT_R16G16B16A16_SFLOAT (A = 1), linear transfer, the space's primaries.
std::string ktx2_bytes(const Texture& t, const std::string& space);

std::string glsl_include(const CompileResult& r);
std::string hlsl_include(const CompileResult& r);
std::string mtlx_preset(const CompiledMaterial& m, const Recipe& s);

// Stages every file above into `files` (the compile's StagedWrites: all or nothing); the emit stage's "gpu"
// output (lib/outputs).
void write_gpu_outputs(StagedWrites& files, const std::string& out_dir, const CompileResult& r);

// The shader-side identifier of a material: NK_ROW_GOLD for "gold" (upper case, non-alphanumerics as _).
std::string macro_name(const std::string& material);

}  // namespace nk::gpu
