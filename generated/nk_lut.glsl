// nk_lut.glsl: look up the metals nkc compiled, on the GPU. Written by nkc beside metals_lut_half.exr/.ktx2, metals_rough_half.exr/.ktx2
// and <name>_film_half.exr/.ktx2; include it after your #version (GLSL) or at the top (HLSL).
// Bind each texture as it was written: a float format (RGBA16F; never an sRGB format, the values are linear srgb),
// linear (bilinear) filtering, CLAMP_TO_EDGE, one level. Texel centres sit on the table's entries: entry i of an
// n-texel axis is at (i + 0.5)/n, so a fractional entry index t maps to (t + 0.5)/n and the hardware interpolates
// entries floor(t) and floor(t) + 1 exactly as nk_lut.h's lookups do; the edges are never sampled beyond.
// The two atlases (metals_lut_half: a row per material; metals_rough_half: a block per material) are read texel by
// texel and blended here instead: a filtered read at a row's exact centre can still take 1/256 of the next row, another
// material (measured on Mesa's llvmpipe; the sub-texel weight is quantised), while the film tables are one table each.
// Compile: illuminant D65, CIE 1931 2-degree standard observer, 1024 entries uniform-cos-theta.
#ifndef NK_LUT_GLSL
#define NK_LUT_GLSL

// metals_lut_half: NK_LUT_ENTRIES x NK_LUT_ROWS, row = material, entry 0 normal incidence, entry NK_LUT_ENTRIES-1 grazing.
#define NK_LUT_ENTRIES 1024
#define NK_LUT_ROWS 34
#define NK_LUT_UNIFORM_THETA 0
#define NK_ROW_GOLD 0
#define NK_ROW_SILVER 1
#define NK_ROW_COPPER 2
#define NK_ROW_ALUMINIUM 3
#define NK_ROW_CHROMIUM 4
#define NK_ROW_IRON 5
#define NK_ROW_NICKEL 6
#define NK_ROW_TITANIUM 7
#define NK_ROW_TUNGSTEN 8
#define NK_ROW_ZINC 9
#define NK_ROW_PLATINUM 10
#define NK_ROW_PALLADIUM 11
#define NK_ROW_TANTALUM 12
#define NK_ROW_VANADIUM 13
#define NK_ROW_BERYLLIUM 14
#define NK_ROW_COBALT 15
#define NK_ROW_IRIDIUM 16
#define NK_ROW_MAGNESIUM 17
#define NK_ROW_MOLYBDENUM 18
#define NK_ROW_NIOBIUM 19
#define NK_ROW_OSMIUM 20
#define NK_ROW_LEAD 21
#define NK_ROW_RHODIUM 22
#define NK_ROW_BRASS 23
#define NK_ROW_RED_BRASS 24
#define NK_ROW_GILDING_METAL 25
#define NK_ROW_GOLD_SILVER_90_10 26
#define NK_ROW_GOLD_SILVER_80_20 27
#define NK_ROW_ELECTRUM 28
#define NK_ROW_ANODISED_TITANIUM 29
#define NK_ROW_ANODISED_TANTALUM 30
#define NK_ROW_ANODISED_ALUMINIUM 31
#define NK_ROW_HEAT_TINTED_IRON 32
#define NK_ROW_SILICA_ON_SILVER 33

// metals_rough_half: NK_ROUGH_BLOCKS blocks of NK_ROUGH_R rows x NK_ROUGH_MU columns; mu_j = j/(NK_ROUGH_MU-1),
// r_i = i/(NK_ROUGH_R-1) with GGX alpha = r^2. Block 0: E(mu, r) for F = 1; block NK_BLOCK_<NAME>: that metal's E_F(mu, r).
#define NK_ROUGH_MU 32
#define NK_ROUGH_R 32
#define NK_ROUGH_BLOCKS 35
#define NK_BLOCK_GGX_ALBEDO 0
#define NK_BLOCK_GOLD 1
#define NK_BLOCK_SILVER 2
#define NK_BLOCK_COPPER 3
#define NK_BLOCK_ALUMINIUM 4
#define NK_BLOCK_CHROMIUM 5
#define NK_BLOCK_IRON 6
#define NK_BLOCK_NICKEL 7
#define NK_BLOCK_TITANIUM 8
#define NK_BLOCK_TUNGSTEN 9
#define NK_BLOCK_ZINC 10
#define NK_BLOCK_PLATINUM 11
#define NK_BLOCK_PALLADIUM 12
#define NK_BLOCK_TANTALUM 13
#define NK_BLOCK_VANADIUM 14
#define NK_BLOCK_BERYLLIUM 15
#define NK_BLOCK_COBALT 16
#define NK_BLOCK_IRIDIUM 17
#define NK_BLOCK_MAGNESIUM 18
#define NK_BLOCK_MOLYBDENUM 19
#define NK_BLOCK_NIOBIUM 20
#define NK_BLOCK_OSMIUM 21
#define NK_BLOCK_LEAD 22
#define NK_BLOCK_RHODIUM 23
#define NK_BLOCK_BRASS 24
#define NK_BLOCK_RED_BRASS 25
#define NK_BLOCK_GILDING_METAL 26
#define NK_BLOCK_GOLD_SILVER_90_10 27
#define NK_BLOCK_GOLD_SILVER_80_20 28
#define NK_BLOCK_ELECTRUM 29
#define NK_BLOCK_ANODISED_TITANIUM 30
#define NK_BLOCK_ANODISED_TANTALUM 31
#define NK_BLOCK_ANODISED_ALUMINIUM 32
#define NK_BLOCK_HEAT_TINTED_IRON 33
#define NK_BLOCK_SILICA_ON_SILVER 34

// <name>_film_half: NK_FILM_SIZE_<NAME> = (angle entries, thickness entries); angle entry i at cos theta = (1 - i/(n-1))^2,
// thickness entry j at d = NK_FILM_RANGE_NM_<NAME>.x + j/(m-1) (y - x) nm.
#define NK_FILM_SIZE_ANODISED_TITANIUM ivec2(33, 129)
#define NK_FILM_RANGE_NM_ANODISED_TITANIUM vec2(0.0, 300.0)
#define NK_FILM_SIZE_ANODISED_TANTALUM ivec2(33, 257)
#define NK_FILM_RANGE_NM_ANODISED_TANTALUM vec2(0.0, 300.0)
#define NK_FILM_SIZE_ANODISED_ALUMINIUM ivec2(65, 513)
#define NK_FILM_RANGE_NM_ANODISED_ALUMINIUM vec2(0.0, 1000.0)
#define NK_FILM_SIZE_HEAT_TINTED_IRON ivec2(33, 257)
#define NK_FILM_RANGE_NM_HEAT_TINTED_IRON vec2(0.0, 300.0)
#define NK_FILM_SIZE_SILICA_ON_SILVER ivec2(65, 257)
#define NK_FILM_RANGE_NM_SILICA_ON_SILVER vec2(0.0, 500.0)

// The fractional entry index t in [0, NK_LUT_ENTRIES - 1] at cos theta (clamped to [0, 1]; NaN gives grazing).
float nk_lut_t(float cos_theta) {
  float c = clamp(cos_theta, 0.0, 1.0);
#if NK_LUT_UNIFORM_THETA
  return acos(c) * (2.0 / 3.14159265358979) * float(NK_LUT_ENTRIES - 1);
#else
  return (1.0 - c) * float(NK_LUT_ENTRIES - 1);
#endif
}

// Texture coordinate of a material's row at cos theta, for a filtered read of its own.
vec2 nk_lut_uv(float cos_theta, int row) {
  return vec2((nk_lut_t(cos_theta) + 0.5) / float(NK_LUT_ENTRIES), (float(row) + 0.5) / float(NK_LUT_ROWS));
}

// Reflectance (linear RGB) of material `row` (NK_ROW_<NAME>) at cos theta: nklut::lookup on the GPU, entries
// floor(t) and floor(t) + 1 of the row blended with weight t - floor(t), as nk_lut.h does.
vec3 nk_lut(sampler2D lut, int row, float cos_theta) {
  float t = nk_lut_t(cos_theta);
  int i = min(int(t), NK_LUT_ENTRIES - 2);
  return mix(texelFetch(lut, ivec2(i, row), 0).rgb, texelFetch(lut, ivec2(i + 1, row), 0).rgb, t - float(i));
}

// Texture coordinate in block `block` of the rough tables at (mu, r), both clamped to [0, 1].
vec2 nk_rough_uv(float mu, float r, int block) {
  float tm = clamp(mu, 0.0, 1.0) * float(NK_ROUGH_MU - 1);
  float tr = clamp(r, 0.0, 1.0) * float(NK_ROUGH_R - 1);
  return vec2((tm + 0.5) / float(NK_ROUGH_MU), (float(block * NK_ROUGH_R) + tr + 0.5) / float(NK_ROUGH_R * NK_ROUGH_BLOCKS));
}

// Block `block` of the rough tables at (mu, r), both clamped: the four texels around it blended as nk_lut.h's
// bilinear does, so that no filtered read reaches into the next block.
vec3 nk_rough_texel(sampler2D rough, int block, float mu, float r) {
  float tm = clamp(mu, 0.0, 1.0) * float(NK_ROUGH_MU - 1);
  float tr = clamp(r, 0.0, 1.0) * float(NK_ROUGH_R - 1);
  int j = min(int(tm), NK_ROUGH_MU - 2), i = min(int(tr), NK_ROUGH_R - 2);
  int y = block * NK_ROUGH_R + i;
  vec3 lo = mix(texelFetch(rough, ivec2(j, y), 0).rgb, texelFetch(rough, ivec2(j + 1, y), 0).rgb, tm - float(j));
  vec3 hi = mix(texelFetch(rough, ivec2(j, y + 1), 0).rgb, texelFetch(rough, ivec2(j + 1, y + 1), 0).rgb, tm - float(j));
  return mix(lo, hi, tr - float(i));
}

// E(mu, r): directional albedo of the single-scatter GGX lobe for F = 1 (nklut::ggx_albedo).
float nk_ggx_albedo(sampler2D rough, float mu, float r) {
  return nk_rough_texel(rough, NK_BLOCK_GGX_ALBEDO, mu, r).r;
}

// E_F(mu, r) of metal `block` (NK_BLOCK_<NAME>): its single-scatter albedo with its exact Fresnel (the split-sum DFG term).
vec3 nk_rough_ef(sampler2D rough, int block, float mu, float r) {
  return nk_rough_texel(rough, block, mu, r);
}

// Texture coordinate in a coated material's film table at cos theta and thickness d_nm (both clamped);
// size = NK_FILM_SIZE_<NAME>, range_nm = NK_FILM_RANGE_NM_<NAME>.
vec2 nk_film_uv(float cos_theta, float d_nm, ivec2 size, vec2 range_nm) {
  float ti = (1.0 - sqrt(clamp(cos_theta, 0.0, 1.0))) * float(size.x - 1);
  float tj = (clamp(d_nm, range_nm.x, range_nm.y) - range_nm.x) / (range_nm.y - range_nm.x) * float(size.y - 1);
  return vec2((ti + 0.5) / float(size.x), (tj + 0.5) / float(size.y));
}

// Reflectance of a coated material under a film d_nm thick (nklut::lookup_film).
vec3 nk_film(sampler2D film, float cos_theta, float d_nm, ivec2 size, vec2 range_nm) {
  return textureLod(film, nk_film_uv(cos_theta, d_nm, size, range_nm), 0.0).rgb;
}

#endif
