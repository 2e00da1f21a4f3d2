// Writing images: OpenEXR (linear float RGB) and PNG (sRGB transfer function, clamped to [0, 1], 8 bit),
// both atomically (temporary file, then rename).
#pragma once
#include <ImfHeader.h>

#include "color_space.h"

#include <string>
#include <vector>

namespace nk {

// An EXR header of width × height, ZIP-compressed, whose chromaticities name the linear space `cs` (so viewers
// and engines read the values in the right primaries).
Imf::Header exr_header(int width, int height, const ColorSpace& cs);

// Writes width × height RGB float pixels (row-major) with the given header's attributes, atomically.
void write_exr_rgb(const std::string& path, Imf::Header header, const std::vector<float>& rgb);
// The same, straight into `file` (a temporary of a staged write); `path` names it in errors.
void write_exr_file(const std::string& file, Imf::Header header, const std::vector<float>& rgb,
                    const std::string& path);

// The largest image read: 2^27 pixels (1.5 GB of float RGB), checked against the header before allocating.
constexpr long long kMaxImagePixels = 1LL << 27;

// Reads an RGB OpenEXR image (any pixel type) into linear float RGB; throws naming the file, also for an image
// of more than `max_pixels` pixels or one without R, G and B channels.
std::vector<float> read_exr_rgb(const std::string& path, int& width, int& height,
                                long long max_pixels = kMaxImagePixels);

// Linear RGB in `cs` as linear sRGB (display_matrix), what the PNG of an image in `cs` is written from;
// sRGB itself is returned as it is.
std::vector<float> display_rgb(const std::vector<float>& rgb, const ColorSpace& cs);

// sRGB encoding of a linear value (IEC 61966-2-1).
float srgb_encode(float linear);

// Reads an 8-bit PNG as RGB bytes (any colour type is converted); throws naming the file.
std::vector<unsigned char> read_png_rgb(const std::string& path, int& width, int& height);

void write_png_srgb(const std::string& path, int width, int height, const std::vector<float>& rgb);
// The same, straight into `file` (a temporary of a staged write); `path` names it in errors.
void write_png_file(const std::string& file, int width, int height, const std::vector<float>& rgb,
                    const std::string& path);

}  // namespace nk
