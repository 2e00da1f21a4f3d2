#include "image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <png.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "atomic_file.h"

namespace nk {

Imf::Header exr_header(int width, int height, const ColorSpace& cs) {
  Imf::Header h(width, height);
  h.compression() = Imf::ZIP_COMPRESSION;
  Imf::addChromaticities(h, Imf::Chromaticities(Imath::V2f(cs.red.x, cs.red.y), Imath::V2f(cs.green.x, cs.green.y),
                                                Imath::V2f(cs.blue.x, cs.blue.y), Imath::V2f(cs.white.x, cs.white.y)));
  return h;
}

void write_exr_rgb(const std::string& path, Imf::Header header, const std::vector<float>& rgb) {
  write_atomically(path, [&](const std::string& tmp) { write_exr_file(tmp, header, rgb, path); });
}

void write_exr_file(const std::string& tmp, Imf::Header header, const std::vector<float>& rgb,
                    const std::string& path) {
  const auto box = header.dataWindow();
  const int w = box.max.x - box.min.x + 1, h = box.max.y - box.min.y + 1;
  if (rgb.size() != static_cast<size_t>(w) * h * 3)
    throw std::logic_error(path + ": pixel count does not match the header");
  for (const char* ch : {"R", "G", "B"}) header.channels().insert(ch, Imf::Channel(Imf::FLOAT));
  try {
    Imf::OutputFile file(tmp.c_str(), header);
    Imf::FrameBuffer fb;
    const size_t px = 3 * sizeof(float);
    char* base = const_cast<char*>(reinterpret_cast<const char*>(rgb.data()));
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B", Imf::Slice(Imf::FLOAT, base + c * sizeof(float), px, px * w));
    file.setFrameBuffer(fb);
    file.writePixels(h);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write OpenEXR: " + e.what());
  }
}

std::vector<float> read_exr_rgb(const std::string& path, int& width, int& height, long long max_pixels) {
  try {
    Imf::InputFile file(path.c_str());
    const auto box = file.header().dataWindow();
    const long long w = static_cast<long long>(box.max.x) - box.min.x + 1,
                    h = static_cast<long long>(box.max.y) - box.min.y + 1;
    if (w <= 0 || h <= 0 || w > max_pixels / h)  // before allocating: a header can claim any size
      throw std::runtime_error("image of " + std::to_string(w) + " x " + std::to_string(h) +
                               " pixels: expected at least 1 x 1 and at most " + std::to_string(max_pixels) +
                               " pixels");
    for (const char* c : {"R", "G", "B"})
      if (!file.header().channels().findChannel(c))
        throw std::runtime_error(std::string("no ") + c + " channel: expected an RGB image");
    width = static_cast<int>(w), height = static_cast<int>(h);
    std::vector<float> rgb(static_cast<size_t>(width) * height * 3);
    Imf::FrameBuffer fb;
    const size_t px = 3 * sizeof(float);
    // Slice::Make offsets the buffer by the data window's origin in integer arithmetic: the usual
    // `data - origin * stride` pointer is undefined behaviour for a far origin (a fuzzer found one).
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0   ? "R"
                : c == 1 ? "G"
                         : "B",
                Imf::Slice::Make(Imf::FLOAT, rgb.data() + c, box, px, px * static_cast<size_t>(width)));
    file.setFrameBuffer(fb);
    file.readPixels(box.min.y, box.max.y);
    return rgb;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read OpenEXR: " + e.what());
  }
}

float srgb_encode(float v) {
  v = std::min(1.0f, std::max(0.0f, v));  // NaN-safe: max(0, NaN) is 0
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
}

std::vector<unsigned char> read_png_rgb(const std::string& path, int& width, int& height) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw std::runtime_error(path + ": cannot read PNG: " + img.message);
  img.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, rgb.data(), 0, nullptr))
    throw std::runtime_error(path + ": cannot decode PNG: " + img.message);
  width = static_cast<int>(img.width), height = static_cast<int>(img.height);
  return rgb;
}

std::vector<float> display_rgb(const std::vector<float>& rgb, const ColorSpace& cs) {
  if (cs.name == "srgb") return rgb;
  const Mat3 m = display_matrix(cs);
  std::vector<float> out(rgb.size());
  for (size_t i = 0; i + 2 < out.size(); i += 3) {
    const Vec3 v = mul(m, Vec3{rgb[i], rgb[i + 1], rgb[i + 2]});
    for (int c = 0; c < 3; ++c) out[i + c] = static_cast<float>(v[c]);
  }
  return out;
}

void write_png_srgb(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  write_atomically(path, [&](const std::string& tmp) { write_png_file(tmp, width, height, rgb, path); });
}

void write_png_file(const std::string& tmp, int width, int height, const std::vector<float>& rgb,
                    const std::string& path) {
  std::vector<unsigned char> bytes(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i) bytes[i] = static_cast<unsigned char>(std::lround(srgb_encode(rgb[i]) * 255));
  {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      std::fclose(f);
      throw std::runtime_error(path + ": PNG encoding failed");
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) png_write_row(png, &bytes[static_cast<size_t>(y) * width * 3]);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(f) != 0 || std::ferror(f)) {
      std::fclose(f);
      throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
    if (std::fclose(f) != 0) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
  }
}

}  // namespace nk
