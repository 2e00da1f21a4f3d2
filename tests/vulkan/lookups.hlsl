// The generated HLSL include evaluated at points from a structured buffer into an output buffer (tests/vulkan).
// One texture and its sampler at bindings 0 and 1; params.mode picks the lookup, as vulkan_test.cpp's Mode.
#include "nk_lut.hlsl"

[[vk::binding(0)]] Texture2D<float4> t0;
[[vk::binding(1)]] SamplerState t0_sampler;
[[vk::binding(2)]] StructuredBuffer<float4> points;
[[vk::binding(3)]] RWStructuredBuffer<float4> result;

struct Params {
  int mode;  // 0 nk_lut, 1 nk_ggx_albedo, 2 nk_rough_ef, 3 nk_film
  int count;
  int2 film_size;
  float2 film_range;
};
[[vk::push_constant]] ConstantBuffer<Params> params;

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID) {
  if (id.x >= uint(params.count)) return;
  float4 p = points[id.x];
  int m = min(NK_LUT_ROWS - 1, int(p.x * float(NK_LUT_ROWS)));
  float2 range = params.film_range;
  float3 v;
  if (params.mode == 0)
    v = nk_lut(t0, t0_sampler, m, p.y);
  else if (params.mode == 1)
    v = nk_ggx_albedo(t0, t0_sampler, p.y, p.z).xxx;
  else if (params.mode == 2)
    v = nk_rough_ef(t0, t0_sampler, m + 1, p.y, p.z);
  else
    v = nk_film(t0, t0_sampler, p.y, range.x + p.z * (range.y - range.x), params.film_size, range);
  result[id.x] = float4(v, 1.0);
}
