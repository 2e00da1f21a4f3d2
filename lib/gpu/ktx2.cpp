#include "ktx2.h"

#include <Imath/half.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace nk::gpu {

namespace {

constexpr unsigned char kIdentifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
constexpr uint32_t kHeaderEnd = 12 + 9 * 4 + 4 * 4 + 2 * 8 + 3 * 8;  // identifier, header, index, one level index: 104
constexpr uint32_t kBasicBlockSize = 24 + 4 * 16;                    // basic descriptor block with 4 samples

void put32(std::string& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void put64(std::string& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void pad_to(std::string& b, size_t alignment) {
  while (b.size() % alignment) b.push_back('\0');
}
uint32_t get32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}
uint64_t get64(const std::string& b, size_t at) { return get32(b, at) | static_cast<uint64_t>(get32(b, at + 4)) << 32; }

}  // namespace

std::string ktx2_rgba16f(int width, int height, const std::vector<uint16_t>& rgba,
                         std::vector<std::pair<std::string, std::string>> kv, Ktx2Primaries primaries) {
  if (width < 1 || height < 1 || rgba.size() != static_cast<size_t>(width) * height * 4)
    throw std::logic_error("ktx2: pixel count does not match");
  std::sort(kv.begin(), kv.end());  // keys in byte order (§3.11); each key once
  for (size_t i = 1; i < kv.size(); ++i)
    if (kv[i].first == kv[i - 1].first) throw std::logic_error("ktx2: key '" + kv[i].first + "' given twice");
  // Descriptor: total size, then the basic block (Khronos Data Format 1.3 §5).
  std::string dfd;
  put32(dfd, 4 + kBasicBlockSize);
  put32(dfd, 0);                           // vendorId 0 (Khronos), descriptorType 0 (basic)
  put32(dfd, 2u | kBasicBlockSize << 16);  // versionNumber 2 (1.3), descriptorBlockSize
  put32(dfd,
        1u | static_cast<uint32_t>(primaries) << 8 | 1u << 16 | 0u << 24);  // RGBSDA, primaries, LINEAR, straight alpha
  put32(dfd, 0);                                // texel block 1 × 1 × 1 × 1 (stored minus one)
  put32(dfd, 8), put32(dfd, 0);                 // bytesPlane0 = 8
  for (uint32_t channel : {0u, 1u, 2u, 15u}) {  // R, G, B, A
    const uint32_t offset = channel == 15 ? 48 : channel * 16;
    put32(dfd, offset | 15u << 16 | (0xC0u | channel) << 24);  // bitLength − 1 = 15; FLOAT | SIGNED
    put32(dfd, 0);                                             // sample position 0
    put32(dfd, 0xBF800000u), put32(dfd, 0x3F800000u);          // sampleLower −1.0f, sampleUpper 1.0f (signed float)
  }
  std::string kvd;
  for (const auto& [key, value] : kv) {
    put32(kvd, static_cast<uint32_t>(key.size() + 1 + value.size() + 1));
    kvd += key, kvd.push_back('\0'), kvd += value, kvd.push_back('\0');
    pad_to(kvd, 4);
  }
  const uint32_t dfd_offset = kHeaderEnd, kvd_offset = dfd_offset + static_cast<uint32_t>(dfd.size());
  const uint64_t level_offset = (kvd_offset + kvd.size() + 7) / 8 * 8;  // levels aligned to lcm(texel size 8, 4)
  const uint64_t level_bytes = rgba.size() * 2;

  std::string b(reinterpret_cast<const char*>(kIdentifier), 12);
  for (uint32_t v : {kVkFormatR16G16B16A16Sfloat, 2u, static_cast<uint32_t>(width), static_cast<uint32_t>(height), 0u,
                     0u, 1u, 1u, 0u})
    put32(b, v);  // vkFormat, typeSize, width, height, depth 0, layers 0, faces 1, levels 1, no supercompression
  put32(b, dfd_offset), put32(b, static_cast<uint32_t>(dfd.size()));
  put32(b, kv.empty() ? 0 : kvd_offset), put32(b, static_cast<uint32_t>(kvd.size()));
  put64(b, 0), put64(b, 0);  // no supercompression global data
  put64(b, level_offset), put64(b, level_bytes), put64(b, level_bytes);
  b += dfd, b += kvd;
  pad_to(b, 8);
  for (uint16_t h : rgba) b.push_back(static_cast<char>(h & 0xFF)), b.push_back(static_cast<char>(h >> 8));
  return b;
}

Ktx2Image read_ktx2(const std::string& b, const std::string& path) {
  auto fail = [&](const std::string& what) {
    return std::runtime_error(path + ": not a KTX2 file nkc reads: " + what);
  };
  if (b.size() < kHeaderEnd || std::memcmp(b.data(), kIdentifier, 12) != 0)
    throw fail("missing the KTX 2.0 identifier");
  Ktx2Image k;
  uint32_t* fields[] = {&k.vk_format, &k.type_size, &k.width,  &k.height,          &k.depth,
                        &k.layers,    &k.faces,     &k.levels, &k.supercompression};
  for (int i = 0; i < 9; ++i) *fields[i] = get32(b, 12 + 4 * i);
  if (k.levels != 1 || k.faces != 1 || k.depth != 0 || k.layers != 0 || k.supercompression != 0)
    throw fail("expected one 2D level, no supercompression");
  const uint32_t dfd_offset = get32(b, 48), dfd_length = get32(b, 52), kvd_offset = get32(b, 56),
                 kvd_length = get32(b, 60);
  if (get64(b, 64) != 0 || get64(b, 72) != 0) throw fail("unexpected supercompression global data");
  const uint64_t level_offset = get64(b, 80), level_length = get64(b, 88), uncompressed = get64(b, 96);
  if (dfd_offset != kHeaderEnd || dfd_offset + static_cast<uint64_t>(dfd_length) > b.size() ||
      get32(b, dfd_offset) != dfd_length)
    throw fail("data format descriptor out of place");
  if (kvd_length &&
      (kvd_offset != dfd_offset + dfd_length || kvd_offset + static_cast<uint64_t>(kvd_length) > level_offset))
    throw fail("key/value data out of place");
  if (level_offset % 8 || level_length != uncompressed || level_offset + level_length != b.size())
    throw fail("level 0 out of place or size");
  if (k.vk_format != kVkFormatR16G16B16A16Sfloat || k.type_size != 2 ||
      level_length != static_cast<uint64_t>(k.width) * k.height * 8)
    throw fail("expected VK_FORMAT_R16G16B16A16_SFLOAT");
  const size_t block = dfd_offset + 4;
  if (get32(b, block) != 0 || (get32(b, block + 4) >> 16) + 4 != dfd_length)
    throw fail("expected one basic descriptor block");
  const uint32_t model = get32(b, block + 8);
  k.color_model = model & 0xFF, k.primaries = (model >> 8) & 0xFF, k.transfer = (model >> 16) & 0xFF,
  k.flags = model >> 24;
  for (size_t at = block + 24; at < dfd_offset + static_cast<size_t>(dfd_length); at += 4)
    k.sample_words.push_back(get32(b, at));
  for (size_t at = kvd_offset, end = kvd_offset + static_cast<size_t>(kvd_length); kvd_length && at < end;) {
    const uint32_t n = get32(b, at);
    const std::string entry = b.substr(at + 4, n);
    const size_t nul = entry.find('\0');
    if (n < 2 || at + 4 + n > end || nul == std::string::npos || entry.back() != '\0')
      throw fail("malformed key/value entry");
    k.kv.emplace_back(entry.substr(0, nul), entry.substr(nul + 1, entry.size() - nul - 2));
    at += (4 + n + 3) / 4 * 4;
  }
  if (!std::is_sorted(k.kv.begin(), k.kv.end())) throw fail("key/value data not sorted by key");
  for (size_t i = 1; i < k.kv.size(); ++i)
    if (k.kv[i].first == k.kv[i - 1].first) throw fail("key '" + k.kv[i].first + "' appears twice");
  k.rgba.resize(static_cast<size_t>(k.width) * k.height * 4);
  for (size_t i = 0; i < k.rgba.size(); ++i) {
    Imath::half h;
    h.setBits(static_cast<uint16_t>(static_cast<unsigned char>(b[level_offset + 2 * i]) |
                                    static_cast<unsigned char>(b[level_offset + 2 * i + 1]) << 8));
    k.rgba[i] = h;
  }
  return k;
}

}  // namespace nk::gpu
