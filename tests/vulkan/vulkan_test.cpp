// The generated HLSL include, run for real: lookups.hlsl (which #includes generated/nk_lut.hlsl) compiled to SPIR-V
// by glslang at build time, run as a compute shader on Mesa's lavapipe (a CPU Vulkan device, no display), the
// half-float textures uploaded as lib/gpu/README.md tells users (R16G16B16A16_SFLOAT, linear filtering,
// CLAMP_TO_EDGE, one level, row 0 first). nk_lut, nk_ggx_albedo, nk_rough_ef and nk_film are evaluated at random
// points from a structured buffer and compared with nk_lut.h's C++ lookups on the float tables, with the tolerance
// of tests/gles. An upload with its rows flipped must fail.
#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include <Imath/half.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "image_io.h"
#include "metals.h"
#include "gpu_reference.h"
#include "test_support.h"

namespace {

const std::string kGenerated = std::string(NKC_SOURCE_DIR) + "/generated/";

// A buffer or image and its memory, host-visible when `map` is set.
struct Memory {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* map = nullptr;
};
struct Buffer : Memory {
  VkBuffer buffer = VK_NULL_HANDLE;
};
struct Texture : Memory {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

// The one lavapipe device of the test program, its compute queue and the lookups pipeline.
struct Vk {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  std::string why;  // empty when all of the above exist, otherwise what failed

  static Vk& get() {
    static Vk vk;
    return vk;
  }

  Vk() { why = open(); }
  std::string open();
  std::string make_pipeline();

  uint32_t memory_type(uint32_t bits, VkMemoryPropertyFlags want) const {
    VkPhysicalDeviceMemoryProperties p;
    vkGetPhysicalDeviceMemoryProperties(physical, &p);
    for (uint32_t i = 0; i < p.memoryTypeCount; ++i)
      if ((bits & (1u << i)) && (p.memoryTypes[i].propertyFlags & want) == want) return i;
    ADD_FAILURE() << "no memory type with flags " << want;
    return 0;
  }
  void bind(Memory& m, VkMemoryRequirements req, bool host) {
    const VkMemoryPropertyFlags want =
        host ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT : 0;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size,
                            memory_type(req.memoryTypeBits, want)};
    EXPECT_EQ(vkAllocateMemory(device, &ai, nullptr, &m.memory), VK_SUCCESS);
    if (host) vkMapMemory(device, m.memory, 0, VK_WHOLE_SIZE, 0, &m.map);
  }
  Buffer buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
    Buffer b;
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = size, ci.usage = usage, ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    EXPECT_EQ(vkCreateBuffer(device, &ci, nullptr, &b.buffer), VK_SUCCESS);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.buffer, &req);
    bind(b, req, true);
    vkBindBufferMemory(device, b.buffer, b.memory, 0);
    return b;
  }
  void free(Buffer& b) { vkDestroyBuffer(device, b.buffer, nullptr), vkFreeMemory(device, b.memory, nullptr); }
  void free(Texture& t) {
    vkDestroyImageView(device, t.view, nullptr), vkDestroyImage(device, t.image, nullptr);
    vkFreeMemory(device, t.memory, nullptr);
  }

  // Records `record` into a one-time command buffer, submits it and waits.
  void submit(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, pool,
                                   VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
    VkCommandBuffer cb;
    vkAllocateCommandBuffers(device, &ai, &cb);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO, nullptr,
                                VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    vkBeginCommandBuffer(cb, &bi);
    record(cb);
    vkEndCommandBuffer(cb);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1, si.pCommandBuffers = &cb;
    EXPECT_EQ(vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE), VK_SUCCESS);
    EXPECT_EQ(vkQueueWaitIdle(queue), VK_SUCCESS);
    vkFreeCommandBuffers(device, pool, 1, &cb);
  }
};

std::string Vk::open() {
  // The loader finds lavapipe through its ICD file; point it there when the caller did not choose.
  const char* lvp = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";
  if (!std::getenv("VK_ICD_FILENAMES") && std::ifstream(lvp)) setenv("VK_ICD_FILENAMES", lvp, 0);
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO, nullptr, "vulkan_tests", 1, nullptr, 0, VK_API_VERSION_1_0};
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  if (VkResult r = vkCreateInstance(&ici, nullptr, &instance); r != VK_SUCCESS)
    return "vkCreateInstance failed (" + std::to_string(r) + ")";
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  std::vector<VkPhysicalDevice> devices(n);
  vkEnumeratePhysicalDevices(instance, &n, devices.data());
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    if (std::string(p.deviceName).find("llvmpipe") != std::string::npos) physical = d;
  }
  if (!physical) return "no lavapipe (llvmpipe) device among " + std::to_string(n);
  uint32_t nq = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, nullptr);
  std::vector<VkQueueFamilyProperties> families(nq);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &nq, families.data());
  uint32_t family = nq;
  for (uint32_t i = 0; i < nq && family == nq; ++i)
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) family = i;
  if (family == nq) return "no compute queue";
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, family, 1, &priority};
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.queueCreateInfoCount = 1, dci.pQueueCreateInfos = &qci;
  if (vkCreateDevice(physical, &dci, nullptr, &device) != VK_SUCCESS) return "vkCreateDevice failed";
  vkGetDeviceQueue(device, family, 0, &queue);
  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO, nullptr, 0, family};
  vkCreateCommandPool(device, &pci, nullptr, &pool);
  // As lib/gpu/README.md tells users: bilinear, clamp to edge, one level.
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.magFilter = sci.minFilter = VK_FILTER_LINEAR;
  sci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sci.addressModeU = sci.addressModeV = sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  vkCreateSampler(device, &sci, nullptr, &sampler);
  return make_pipeline();
}

// The compute pipeline of lookups.spv: texture, sampler, points, result at bindings 0-3; Params as push constants.
struct Params {
  int32_t mode, count, film_size[2];
  float film_range[2];
};
enum Mode { kLut = 0, kGgxAlbedo = 1, kRoughEf = 2, kFilm = 3 };

std::string Vk::make_pipeline() {
  std::ifstream f(NK_LOOKUPS_SPV, std::ios::binary);
  const std::vector<char> spv((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (spv.empty() || spv.size() % 4) return std::string("no SPIR-V at ") + NK_LOOKUPS_SPV;
  VkShaderModuleCreateInfo mci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, spv.size(),
                               reinterpret_cast<const uint32_t*>(spv.data())};
  VkShaderModule module;
  if (vkCreateShaderModule(device, &mci, nullptr, &module) != VK_SUCCESS) return "vkCreateShaderModule failed";
  const VkDescriptorType types[4] = {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLER,
                                     VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  VkDescriptorSetLayoutBinding b[4];
  for (uint32_t i = 0; i < 4; ++i) b[i] = {i, types[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 4, b};
  vkCreateDescriptorSetLayout(device, &dci, nullptr, &set_layout);
  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Params)};
  VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &set_layout, 1, &push};
  vkCreatePipelineLayout(device, &lci, nullptr, &layout);
  VkComputePipelineCreateInfo cci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
               nullptr,
               0,
               VK_SHADER_STAGE_COMPUTE_BIT,
               module,
               "main",
               nullptr};
  cci.layout = layout;
  const VkResult r = vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &cci, nullptr, &pipeline);
  vkDestroyShaderModule(device, module, nullptr);
  return r == VK_SUCCESS ? "" : "vkCreateComputePipelines failed (" + std::to_string(r) + ")";
}

void image_barrier(VkCommandBuffer cb, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src,
                   VkAccessFlags dst, VkPipelineStageFlags src_stage, VkPipelineStageFlags dst_stage) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src, b.dstAccessMask = dst, b.oldLayout = from, b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image, b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

// How a texture is uploaded: as documented, or with its rows flipped (a mistake the test must catch).
enum class Upload { documented, flipped_v };

// An EXR of generated/ as an R16G16B16A16_SFLOAT image in SHADER_READ_ONLY layout, through a staging buffer.
Texture upload(const std::string& exr, Upload how = Upload::documented) {
  Vk& vk = Vk::get();
  int w = 0, h = 0;
  const std::vector<float> rgb = nk::read_exr_rgb(kGenerated + exr, w, h);
  std::vector<Imath::half> halves(static_cast<size_t>(w) * h * 4, Imath::half(1.0f));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const int sy = how == Upload::flipped_v ? h - 1 - y : y;
        halves[(static_cast<size_t>(y) * w + x) * 4 + c] = Imath::half(rgb[(static_cast<size_t>(sy) * w + x) * 3 + c]);
      }
  Buffer staging = vk.buffer(halves.size() * sizeof(Imath::half), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::memcpy(staging.map, halves.data(), halves.size() * sizeof(Imath::half));
  Texture t;
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D, ici.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  ici.extent = {static_cast<uint32_t>(w), static_cast<uint32_t>(h), 1}, ici.mipLevels = ici.arrayLayers = 1;
  ici.samples = VK_SAMPLE_COUNT_1_BIT, ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  EXPECT_EQ(vkCreateImage(vk.device, &ici, nullptr, &t.image), VK_SUCCESS);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(vk.device, t.image, &req);
  vk.bind(t, req, false);
  vkBindImageMemory(vk.device, t.image, t.memory, 0);
  vk.submit([&](VkCommandBuffer cb) {
    image_barrier(cb, t.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                  VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, copy.imageExtent = ici.extent;
    vkCmdCopyBufferToImage(cb, staging.buffer, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    image_barrier(cb, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
  });
  vk.free(staging);
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = t.image, vci.viewType = VK_IMAGE_VIEW_TYPE_2D, vci.format = ici.format;
  vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  EXPECT_EQ(vkCreateImageView(vk.device, &vci, nullptr, &t.view), VK_SUCCESS);
  return t;
}

// Runs lookup `params.mode` of lookups.hlsl on texture `t` at every point (x, y, z, unused); returns rgb per point.
std::vector<float> run(Params params, const std::vector<float>& points, const Texture& t) {
  Vk& vk = Vk::get();
  const size_t n = points.size() / 4;
  params.count = static_cast<int32_t>(n);
  Buffer in = vk.buffer(points.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  Buffer out = vk.buffer(points.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memcpy(in.map, points.data(), points.size() * sizeof(float));
  std::fill_n(static_cast<float*>(out.map), points.size(), NAN);  // a point the shader skips reads back NaN
  const VkDescriptorPoolSize sizes[3] = {
      {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 1}, {VK_DESCRIPTOR_TYPE_SAMPLER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 3, sizes};
  VkDescriptorPool pool;
  vkCreateDescriptorPool(vk.device, &pci, nullptr, &pool);
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool, 1, &vk.set_layout};
  VkDescriptorSet set;
  vkAllocateDescriptorSets(vk.device, &ai, &set);
  const VkDescriptorImageInfo image{VK_NULL_HANDLE, t.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  const VkDescriptorImageInfo sampler{vk.sampler, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED};
  const VkDescriptorBufferInfo buffers[2] = {{in.buffer, 0, VK_WHOLE_SIZE}, {out.buffer, 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet w[4];
  for (uint32_t i = 0; i < 4; ++i) {
    w[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, i, 0, 1};
    w[i].descriptorType = i == 0   ? VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE
                          : i == 1 ? VK_DESCRIPTOR_TYPE_SAMPLER
                                   : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[i].pImageInfo = i == 0 ? &image : &sampler;
    w[i].pBufferInfo = i >= 2 ? &buffers[i - 2] : nullptr;
  }
  vkUpdateDescriptorSets(vk.device, 4, w, 0, nullptr);
  vk.submit([&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, vk.pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, vk.layout, 0, 1, &set, 0, nullptr);
    vkCmdPushConstants(cb, vk.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof params, &params);
    vkCmdDispatch(cb, static_cast<uint32_t>((n + 63) / 64), 1, 1);
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &b, 0, nullptr, 0,
                         nullptr);
  });
  std::vector<float> rgb(n * 3);
  const float* o = static_cast<const float*>(out.map);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = o[i * 4 + c];
  vkDestroyDescriptorPool(vk.device, pool, nullptr);
  vk.free(in), vk.free(out);
  return rgb;
}

using nk::test::random_points;
using nk::test::Worst;
using nk::test::worst;

// nk_lut at (row = floor(x · rows), cos θ = y) against nklut::lookup.
Worst check_lut(Upload how) {
  const auto pts = random_points(4096, 1);
  Texture t = upload("metals_lut_half.exr", how);
  const Worst w = worst(run({kLut}, pts, t), nk::test::lut_reference(pts), pts);
  Vk::get().free(t);
  return w;
}

#define REQUIRE_VULKAN()                           \
  if (!Vk::get().why.empty())                      \
  GTEST_FAIL() << "no lavapipe (" << Vk::get().why \
               << "): scripts/setup.sh installs libvulkan-dev and mesa-vulkan-drivers"

TEST(Vulkan, LutReadsBackWithinHalfPrecisionOfTheCppLookup) {
  REQUIRE_VULKAN();
  const Worst w = check_lut(Upload::documented);
  EXPECT_LT(w.ratio, 1.0) << w.where;
  std::printf("nk_lut: worst error %.3f of the allowed (%s), %d values over\n", w.ratio, w.where.c_str(), w.over);
}

TEST(Vulkan, LutTestCatchesAFlippedUpload) {
  REQUIRE_VULKAN();
  const Worst w = check_lut(Upload::flipped_v);
  EXPECT_GT(w.ratio, 10.0) << w.where;
  std::printf("nk_lut, rows flipped: worst %.3g of the allowed, %d values over\n", w.ratio, w.over);
}

// nk_ggx_albedo (block 0) and nk_rough_ef (material block) at (μ, r) = (y, z) against nk_lut.h's bilinear.
TEST(Vulkan, RoughTablesReadBackWithinHalfPrecisionOfTheCppLookup) {
  REQUIRE_VULKAN();
  const auto pts = random_points(4096, 2);
  nk::test::Reference ref_e, ref_ef;
  nk::test::rough_reference(pts, ref_e, ref_ef);
  Texture t = upload("metals_rough_half.exr");
  const Worst e = worst(run({kGgxAlbedo}, pts, t), ref_e, pts);
  const Worst ef = worst(run({kRoughEf}, pts, t), ref_ef, pts);
  Vk::get().free(t);
  EXPECT_LT(e.ratio, 1.0) << e.where;
  EXPECT_LT(ef.ratio, 1.0) << ef.where;
  std::printf("nk_ggx_albedo: worst %.3f of the allowed; nk_rough_ef: %.3f\n", e.ratio, ef.ratio);
}

// nk_film's size and range for a coated material, as a user passes them: NK_FILM_SIZE_<NAME> and
// NK_FILM_RANGE_NM_<NAME> read from the generated include (a push constant here, one shader for every material).
Params film_params(std::string name) {
  for (char& ch : name) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string text = nk::test::read_file(kGenerated + "nk_lut.hlsl");
  Params p{kFilm};
  const size_t size = text.find("#define NK_FILM_SIZE_" + name + " int2(");
  const size_t range = text.find("#define NK_FILM_RANGE_NM_" + name + " float2(");
  EXPECT_NE(size, std::string::npos) << name;
  EXPECT_NE(range, std::string::npos) << name;
  if (size == std::string::npos || range == std::string::npos) return p;
  EXPECT_EQ(std::sscanf(text.c_str() + text.find('(', size), "(%d, %d)", &p.film_size[0], &p.film_size[1]), 2);
  EXPECT_EQ(std::sscanf(text.c_str() + text.find('(', range), "(%f, %f)", &p.film_range[0], &p.film_range[1]), 2);
  return p;
}

// nk_film at (cos θ, d) = (y, d_min + z (d_max − d_min)) for each coated material, against nklut::lookup_film;
// the one read through the hardware filter (SampleLevel with <tex>_sampler).
TEST(Vulkan, FilmTablesReadBackWithinHalfPrecisionOfTheCppLookup) {
  REQUIRE_VULKAN();
  int coated = 0;
  for (const nklut::Lut* lut : nklut::catalog) {
    if (!lut->film) continue;
    const auto pts = random_points(2048, 3 + ++coated);
    Texture t = upload(std::string(lut->meta.name) + "_film_half.exr");
    const Worst w = worst(run(film_params(lut->meta.name), pts, t), nk::test::film_reference(*lut->film, pts), pts);
    Vk::get().free(t);
    EXPECT_LT(w.ratio, 1.0) << lut->meta.name << ": " << w.where;
    std::printf("nk_film %s: worst %.3f of the allowed\n", lut->meta.name, w.ratio);
  }
  EXPECT_GE(coated, 1);
}

}  // namespace
