#include "delta_e_maps.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "atomic_file.h"
#include "ciede2000.h"
#include "gnuplot.h"
#include "image_io.h"
#include "progress.h"
#include "render_output.h"

namespace fs = std::filesystem;

std::vector<float> delta_e_map(const nkr::Image& a, const nkr::Image& b, const nk::ColorSpace& space, double white_y) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("delta_e_map: the images differ in size");
  std::vector<float> map(static_cast<size_t>(a.width) * a.height);
  // delta_e_rgb's Lab white is the space's white at Y = 1; scaling both colours by 1/white_y moves it to Y = white_y.
  const double s = 1 / white_y;
  for (size_t i = 0; i < map.size(); ++i) {
    const float *p = &a.rgb[3 * i], *q = &b.rgb[3 * i];
    map[i] = static_cast<float>(nk::delta_e_rgb({s * p[0], s * p[1], s * p[2]}, {s * q[0], s * q[1], s * q[2]}, space));
  }
  return map;
}

DeltaEStats delta_e_stats(const std::vector<float>& map, const std::vector<unsigned char>& mask) {
  std::vector<float> v;
  for (size_t i = 0; i < map.size(); ++i)
    if (mask.empty() || mask[i]) v.push_back(map[i]);
  DeltaEStats s;
  s.pixels = v.size();
  if (v.empty()) return s;
  double sum = 0;
  for (float d : v) sum += d, s.above1 += d > 1, s.above2 += d > 2;
  s.above1 /= v.size(), s.above2 /= v.size(), s.mean = sum / v.size();
  std::sort(v.begin(), v.end());
  s.p99 = v[static_cast<size_t>(std::ceil(0.99 * v.size())) - 1], s.max = v.back();
  return s;
}

// 1 where the ray through the pixel's centre first hits a metal: the pixels the Fresnel model colours directly.
std::vector<unsigned char> metal_mask(const nkr::Scene& s, int w, int h) {
  std::vector<unsigned char> mask(static_cast<size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      nkr::Hit hit;
      const nkr::Ray r = s.camera.ray((x + 0.5f) / w, (y + 0.5f) / h, static_cast<float>(w) / h, {0.5f, 0.5f});
      mask[static_cast<size_t>(y) * w + x] = s.intersect(r, std::numeric_limits<float>::max(), hit) &&
                                             s.materials[hit.material].type == nkr::MaterialType::conductor;
    }
  return mask;
}

// A single-channel ("Y") float EXR whose header says what the values are.
void write_map_exr(const std::string& path, int w, int h, const std::vector<float>& map, const std::string& what,
                   const std::string& white) {
  Imf::Header header(w, h);
  header.compression() = Imf::ZIP_COMPRESSION;
  header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
  header.insert("nkrender_quantity", Imf::StringAttribute(what));
  header.insert("nkrender_lab_white", Imf::StringAttribute(white));
  Imf::addComments(header, what + "; CIELAB white: " + white);
  nk::write_atomically(path, [&](const std::string& tmp) {
    try {
      Imf::OutputFile file(tmp.c_str(), header);
      Imf::FrameBuffer fb;
      fb.insert("Y", Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(map.data())), sizeof(float),
                                sizeof(float) * w));
      file.setFrameBuffer(fb);
      file.writePixels(h);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": cannot write OpenEXR: " + e.what());
    }
  });
}

// The false-colour scale: matplotlib's "inferno" (van der Walt & Smith 2015) at seven nodes, sRGB-encoded;
// perceptually ordered, so a larger ΔE00 always looks brighter.
nkr::V3 false_colour(double t) {
  static const float nodes[7][3] = {{0, 0, 4},     {40, 11, 84},   {101, 21, 110}, {159, 42, 99},
                                    {212, 72, 66}, {245, 125, 21}, {252, 255, 164}};
  t = std::clamp(t, 0.0, 1.0) * 6;
  const int i = std::min(5, static_cast<int>(t));
  const float f = static_cast<float>(t - i);
  float c[3];
  for (int k = 0; k < 3; ++k) {
    const float e = ((1 - f) * nodes[i][k] + f * nodes[i + 1][k]) / 255;
    c[k] = e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);  // IEC 61966-2-1 decoding
  }
  return {c[0], c[1], c[2]};
}

Canvas::Canvas(int w, int h) : img{w, h, std::vector<float>(static_cast<size_t>(w) * h * 3, 0.0f)} {}
void Canvas::set(int x, int y, nkr::V3 c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  float* p = &img.rgb[(static_cast<size_t>(y) * img.width + x) * 3];
  p[0] = c.x, p[1] = c.y, p[2] = c.z;
}
void Canvas::paste(int x0, int y0, int w, int h, const std::vector<float>& rgb) {
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      set(x0 + x, y0 + y, {p[0], p[1], p[2]});
    }
}
void Canvas::paste_map(int x0, int y0, int w, int h, const std::vector<float>& map, double scale_max) {
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) set(x0 + x, y0 + y, false_colour(map[static_cast<size_t>(y) * w + x] / scale_max));
}
void Canvas::scale_bar(int x0, int x1, int y0, double scale_max) {
  const int bar_h = 10;
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y < y0 + bar_h; ++y) set(x, y, false_colour(static_cast<double>(x - x0) / (x1 - x0)));
  const int step = scale_max > 10 ? 2 : 1;
  for (int v = 0; v <= scale_max + 1e-9; v += step) {
    const int x = x0 + static_cast<int>(std::lround(v / scale_max * (x1 - x0)));
    for (int y = y0 + bar_h; y < y0 + bar_h + 4; ++y) set(x, y, {1, 1, 1});
    texts.push_back({static_cast<double>(x), y0 + bar_h + 12.0,
                     v + step > scale_max + 1e-9 ? "≥" + std::to_string(v) : std::to_string(v), true});
  }
  texts.push_back({x0 - 8.0, y0 + bar_h / 2.0, "ΔE00", false});
}
void Canvas::write(const std::string& path) const {
  nk::write_png_srgb(path, img.width, img.height, img.rgb);
  if (texts.empty()) return;
  const std::string tmp = path + ".labelled.png";
  const int w = img.width, h = img.height;
  std::string s = "set terminal pngcairo size " + std::to_string(w) + "," + std::to_string(h) +
                  " background rgb 'black'\nset output '" + tmp +
                  "'\nset margins 0,0,0,0\nunset border\nunset tics\nunset key\nset xrange [0:" + std::to_string(w) +
                  "]\nset yrange [0:" + std::to_string(h) + "]\n";
  for (size_t k = 0; k < texts.size(); ++k) {
    std::string t;
    for (char c : texts[k].text) t += c == '\n' ? std::string("\\n") : c == '"' ? std::string("'") : std::string(1, c);
    s += "set label " + std::to_string(k + 1) + " \"" + t + "\" at " + std::to_string(texts[k].x) + "," +
         std::to_string(h - texts[k].y) + (texts[k].centre ? " center" : " right") +
         " front tc rgb 'white' font ',10'\n";
  }
  s += "plot '" + path + "' binary filetype=png origin=(0.5,0.5) dx=1 dy=1 with rgbimage\n";
  try {
    nkr::run_gnuplot(s);
    fs::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    std::fprintf(stderr, "nkrender: %s left without its labels: %s\n", path.c_str(), e.what());
  }
}

void write_map_png(const std::string& path, int w, int h, const std::vector<float>& map, double scale_max) {
  Canvas c(w, h + kLegend);
  c.paste_map(0, 0, w, h, map, scale_max);
  c.scale_bar(w / 4 + 16, w - 12, h + 8, scale_max);
  c.write(path);
}

std::string percent(double f) { return fmt::format(f > 0 && f < 0.001 ? "{:.3f}%" : "{:.1f}%", 100 * f); }

std::string fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

nlohmann::json to_json(const DeltaEStats& s) {
  return {{"pixels", s.pixels},
          {"fraction_above_1", s.above1},
          {"fraction_above_2", s.above2},
          {"mean", s.mean},
          {"p99", s.p99},
          {"max", s.max}};
}

bool has_metal(const nkr::Scene& s) {
  return std::any_of(s.materials.begin(), s.materials.end(),
                     [](const nkr::Material& m) { return m.type == nkr::MaterialType::conductor; });
}

std::string lab_white(const nk::ColorSpace& space, double white_y) {
  return space.name + " white (x " + fixed(space.white.x, 4) + ", y " + fixed(space.white.y, 4) +
         ") at Y = " + fixed(white_y, 3) + " in the render's linear " + space.name + " values";
}

bool render_to_files(const nkr::Scene& scene, const nkr::RenderSettings& rs, const std::string& out,
                     const std::string& file, bool quiet, const std::atomic<bool>* cancel, const std::string& command,
                     nkr::Image& img, double& seconds) {
  if (cancel && cancel->load()) return false;
  nkr::RenderStats stats;
  nkr::Progress bar(file + " ");
  std::function<void(int, int)> progress;
  if (!quiet) progress = std::ref(bar);
  img = nkr::render(scene, rs, stats, progress, cancel);
  if (!quiet) bar.finish();
  seconds = stats.seconds;
  const std::string base = out + "/" + file;
  if (stats.interrupted) {
    write_render(base + ".partial", img, render_record(scene, rs));
    std::fprintf(stderr, "nkrender %s: interrupted; the pixels of %s finished so far are in %s.partial.exr/png\n",
                 command.c_str(), file.c_str(), base.c_str());
    return false;
  }
  write_render(base, img, render_record(scene, rs));
  std::fprintf(stderr, "%s: %s, %.1f s -> %s.exr, %s.png\n", command.c_str(), file.c_str(), stats.seconds, base.c_str(),
               base.c_str());
  return true;
}
