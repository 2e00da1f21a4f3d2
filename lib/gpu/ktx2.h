// KTX 2.0 (Khronos texture container, KTX File Format Specification 2.0), the one case nkc writes: a single 2D
// level of VK_FORMAT_R16G16B16A16_SFLOAT, no supercompression, a basic data format descriptor (RGBSDA,
// linear transfer), key/value data. And a reader for that case, for the tests (Debian 12 packages no KTX tool).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace nk::gpu {

constexpr uint32_t kVkFormatR16G16B16A16Sfloat = 97;
enum class Ktx2Primaries : uint8_t { bt709 = 1, bt2020 = 4, acescg = 7 };  // KHR_DF_PRIMARIES_*: ACEScg's AP1 is ACESCC

// width × height × 4 half floats (bit patterns), row 0 first; key/value pairs are sorted by key as the format requires.
std::string ktx2_rgba16f(int width, int height, const std::vector<uint16_t>& rgba,
                         std::vector<std::pair<std::string, std::string>> kv, Ktx2Primaries primaries);

struct Ktx2Image {
  uint32_t vk_format = 0, type_size = 0, width = 0, height = 0, depth = 0, layers = 0, faces = 0, levels = 0,
           supercompression = 0;
  uint8_t color_model = 0, primaries = 0, transfer = 0, flags = 0;
  std::vector<uint32_t> sample_words;                   // 4 words per sample, as in the descriptor block
  std::vector<std::pair<std::string, std::string>> kv;  // values without their terminating NUL
  std::vector<float> rgba;                              // decoded level 0
};

// Parses and checks a file of the kind above (identifier, index consistency, alignment, sizes); throws
// std::runtime_error naming `path` and what is wrong.
Ktx2Image read_ktx2(const std::string& bytes, const std::string& path);

}  // namespace nk::gpu
