#include "fresnel_maps.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <fmt/format.h>

#include "atomic_file.h"
#include "ciede2000.h"
#include "image_io.h"
#include "cli_checks.h"
#include "gnuplot.h"
#include "progress.h"
#include "render_output.h"
#include "scene_file.h"
#include "text_format.h"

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

std::vector<std::string> compared_models() {
  std::vector<std::string> v;
  for (const auto& m : nkr::fresnel_mode_names().names())
    if (m != nkr::to_string(nkr::FresnelMode::spectral)) v.push_back(m);
  return v;
}

namespace {

// What the option checks cannot see: the model list and the noise seed (the ranges are checked by CLI11).
void validate(const FresnelMapsOptions& o) {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  const std::vector<std::string> known = compared_models();
  const std::string expected =
      nk::join(std::vector<std::string>(known.begin(), known.end() - 1)) + " or " + known.back();
  if (o.models.empty()) fail("--models: expected at least one of " + expected);
  for (size_t i = 0; i < o.models.size(); ++i) {
    const std::string& m = o.models[i];
    if (m == nkr::to_string(nkr::FresnelMode::spectral))
      fail("--models: 'spectral' is the reference every model is compared with; list only " + nk::join(known));
    if (std::find(known.begin(), known.end(), m) == known.end())
      fail("--models: unknown model '" + m + "' (expected " + expected + ")");
    if (std::find(o.models.begin(), o.models.begin() + i, m) != o.models.begin() + i)
      fail("--models: '" + m + "' is listed twice");
  }
  if (o.noise_floor && o.noise_seed == o.seed)
    fail("--noise-seed: must differ from --seed (" + std::to_string(o.seed) + ") to measure the noise floor");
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
// perceptually ordered, so a larger ΔE00 always looks brighter. Returns linear sRGB for the PNG writer.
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

// An RGB canvas that the maps, renders, scale bars and (through gnuplot) labels are put on.
struct Canvas {
  nkr::Image img;
  struct Text {
    double x, y;  // pixels, y down
    std::string text;
    bool centre;
  };
  std::vector<Text> texts;
  Canvas(int w, int h) : img{w, h, std::vector<float>(static_cast<size_t>(w) * h * 3, 0.0f)} {}
  void set(int x, int y, nkr::V3 c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    float* p = &img.rgb[(static_cast<size_t>(y) * img.width + x) * 3];
    p[0] = c.x, p[1] = c.y, p[2] = c.z;
  }
  void paste(int x0, int y0, int w, int h, const std::vector<float>& rgb) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
        set(x0 + x, y0 + y, {p[0], p[1], p[2]});
      }
  }
  void paste_map(int x0, int y0, int w, int h, const std::vector<float>& map, double scale_max) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) set(x0 + x, y0 + y, false_colour(map[static_cast<size_t>(y) * w + x] / scale_max));
  }
  // A horizontal colour bar from x0 to x1 with a tick and a number at every whole ΔE00 (every other beyond 10).
  void scale_bar(int x0, int x1, int y0, double scale_max) {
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
  // Writes the PNG; the labels are drawn by gnuplot. Without gnuplot the image stays, unlabelled, with a warning.
  void write(const std::string& path) const {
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
      for (char c : texts[k].text)
        t += c == '\n' ? std::string("\\n") : c == '"' ? std::string("'") : std::string(1, c);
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
      std::fprintf(stderr, "fresnel-maps: %s left without its labels: %s\n", path.c_str(), e.what());
    }
  }
};

constexpr int kLegend = 40;  // pixels below a map for its scale bar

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

struct Compared {
  Compared(std::string n, std::string l) : name(std::move(n)), label(std::move(l)) {}
  std::string name, label;  // label: what the row of the table calls it
  nkr::Image img;
  double seconds = 0;
  std::vector<float> map;  // ΔE00 against the spectral render
  DeltaEStats all, metal;
  // The same comparison at the noise seed (both renders there): how much of the map is noise.
  nkr::Image again;
  DeltaEStats repeat;
  double map_change = 0;  // mean over pixels of |ΔE00 at the seed − ΔE00 at the noise seed|
};

// What every render of a run shares: the options, the metal pixels and the space (from the first scene).
struct Run {
  const FresnelMapsOptions& o;
  const std::atomic<bool>* cancel;
  std::string scene_name;
  nk::ColorSpace space;
  std::vector<unsigned char> mask;
};

// The scene with its metals' Fresnel replaced by `model`, as `nkrender --fresnel <model>` would render it.
nkr::Scene load_scene(const FresnelMapsOptions& o, const std::string& model) {
  nkr::MetalLibrary m = nkr::make_metals(o.manifest, nkr::fresnel_mode_names().parse(model),
                                         nkr::multiscatter_names().parse(o.multiscatter), o.data_dir);
  return o.scene_file.empty() ? nkr::default_scene(std::move(m)) : nkr::load_scene_file(o.scene_file, std::move(m));
}

// Renders `model` at `seed` into <out>/<file>.exr/png; false if Ctrl-C stopped it (written as .partial).
bool render(Run& run, const std::string& model, uint64_t seed, const std::string& file, Compared& c) {
  const FresnelMapsOptions& o = run.o;
  if (run.cancel && run.cancel->load()) return false;
  const nkr::Scene scene = load_scene(o, model);
  if (run.mask.empty()) {
    const bool has_metal = std::any_of(scene.materials.begin(), scene.materials.end(),
                                       [](const nkr::Material& m) { return m.type == nkr::MaterialType::conductor; });
    if (!has_metal)
      throw std::runtime_error(run.scene_name +
                               ": the scene has no metal (no material {\"metal\": ...}); fresnel-maps compares the "
                               "Fresnel models of metals");
    run.space = nk::color_space(scene.metals.color_space());
    run.mask = metal_mask(scene, o.width, o.height);
  }
  nkr::RenderSettings rs;
  rs.width = o.width, rs.height = o.height, rs.spp = o.spp, rs.seed = seed, rs.threads = o.threads,
  rs.sampler = o.sampler;
  rs.integrator.max_depth = o.max_depth;
  nkr::RenderStats stats;
  nkr::Progress bar(file + " ");
  std::function<void(int, int)> progress;
  if (!o.quiet) progress = std::ref(bar);
  c.img = nkr::render(scene, rs, stats, progress, run.cancel);
  if (!o.quiet) bar.finish();
  c.seconds = stats.seconds;
  const std::string base = o.out + "/" + file;
  if (stats.interrupted) {
    write_render(base + ".partial", c.img, render_record(scene, rs));
    std::fprintf(stderr,
                 "nkrender fresnel-maps: interrupted; the pixels of %s finished so far are in %s.partial.exr/png\n",
                 file.c_str(), base.c_str());
    return false;
  }
  write_render(base, c.img, render_record(scene, rs));
  std::fprintf(stderr, "fresnel-maps: %s, %.1f s -> %s.exr, %s.png\n", file.c_str(), stats.seconds, base.c_str(),
               base.c_str());
  return true;
}

// The spectral reference, every model, and (with the noise floor) all of them again at the noise seed; false
// if Ctrl-C stopped it. rows: the noise floor first (if asked), then the models in --models order.
bool render_all(Run& run, Compared& spectral, std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  if (!render(run, "spectral", o.seed, "spectral", spectral)) return false;
  for (const auto& m : o.models) {
    rows.push_back(Compared{m, m});
    if (!render(run, m, o.seed, m, rows.back())) return false;
  }
  if (!o.noise_floor) return true;
  const std::string at_noise = "_seed" + std::to_string(o.noise_seed);
  rows.insert(rows.begin(),
              Compared{"noise_floor", "spectral, seed " + std::to_string(o.noise_seed) + " (noise floor)"});
  if (!render(run, "spectral", o.noise_seed, "spectral" + at_noise, rows.front())) return false;
  for (auto& r : rows) {
    if (r.name == "noise_floor") continue;
    Compared again{r.name, r.label};
    if (!render(run, r.name, o.noise_seed, r.name + at_noise, again)) return false;
    r.again = std::move(again.img);
  }
  return true;
}

// The CIELAB white, in words, for the maps' headers and the tables.
std::string lab_white(const Run& run) {
  return run.space.name + " white (x " + fixed(run.space.white.x, 4) + ", y " + fixed(run.space.white.y, 4) +
         ") at Y = " + fixed(run.o.white_y, 3) + " in the render's linear " + run.space.name + " values";
}

// Each row's ΔE00 map against spectral (written as EXR and PNG) and its statistics; returns results.json's
// "models".
nlohmann::json delta_e_maps(const Run& run, const Compared& spectral, std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  const std::string white = lab_white(run);
  nlohmann::json models = nlohmann::json::object();
  for (auto& r : rows) {
    r.map = delta_e_map(r.img, spectral.img, run.space, o.white_y);
    r.all = delta_e_stats(r.map), r.metal = delta_e_stats(r.map, run.mask);
    const std::string what = "CIEDE2000 colour difference (ΔE00, kL = kC = kH = 1, unitless) per pixel of the " +
                             r.label + " render against the spectral render, seed " + std::to_string(o.seed) + ", " +
                             std::to_string(o.spp) + " spp";
    write_map_exr(o.out + "/delta_e_" + r.name + ".exr", o.width, o.height, r.map, what, white);
    write_map_png(o.out + "/delta_e_" + r.name + ".png", o.width, o.height, r.map, o.scale_max);
    models[r.name] = {
        {"label", r.label}, {"seconds", r.seconds}, {"all_pixels", to_json(r.all)}, {"metal_pixels", to_json(r.metal)}};
    if (!r.again.rgb.empty()) {
      const std::vector<float> again = delta_e_map(r.again, rows.front().img, run.space, o.white_y);
      r.repeat = delta_e_stats(again);
      for (size_t i = 0; i < again.size(); ++i) r.map_change += std::abs(again[i] - r.map[i]) / again.size();
      models[r.name]["at_noise_seed"] = {{"all_pixels", to_json(r.repeat)}, {"mean_abs_map_change", r.map_change}};
    }
  }
  return models;
}

// The grid: renders above (spectral first), their ΔE00 maps below (the noise floor under spectral), one scale bar.
void write_grid(const Run& run, const Compared& spectral, const std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  const int w = o.width, h = o.height, gap = 4, band = 34, n = static_cast<int>(o.models.size()) + 1;
  Canvas grid(n * w + (n - 1) * gap, 2 * (band + h) + kLegend + 8);
  auto column = [&](const Compared& c, int k) {
    const int x = k * (w + gap);
    if (c.name != "noise_floor") {
      grid.paste(x, band, w, h, nk::display_rgb(c.img.rgb, run.space));
      grid.texts.push_back({x + w / 2.0, 12, c.label + "\n" + fixed(c.seconds, 1) + " s", true});
    }
    if (c.name != "spectral") {
      grid.paste_map(x, 2 * band + h, w, h, c.map, o.scale_max);
      grid.texts.push_back({x + w / 2.0, band + h + 12.0,
                            (c.name == "noise_floor" ? "noise floor: spectral, seed " + std::to_string(o.noise_seed)
                                                     : c.name + " vs spectral") +
                                "\n> 1: " + percent(c.all.above1) + ",  > 2: " + percent(c.all.above2) + ",  mean " +
                                fixed(c.all.mean, 2),
                            true});
    }
  };
  column(spectral, 0);
  for (const auto& r : rows)
    column(r, r.name == "noise_floor"
                  ? 0
                  : 1 + static_cast<int>(std::find(o.models.begin(), o.models.end(), r.name) - o.models.begin()));
  grid.scale_bar(grid.img.width / 3, 2 * grid.img.width / 3, 2 * (band + h) + 8, o.scale_max);
  grid.write(o.out + "/grid.png");
}

std::string results_md(const Run& run, const Compared& spectral, const std::vector<Compared>& rows) {
  const FresnelMapsOptions& o = run.o;
  std::string md =
      "| " + run.scene_name + ", " + std::to_string(o.width) + "x" + std::to_string(o.height) + ", " +
      std::to_string(o.spp) +
      " spp | render | ΔE00 > 1 | > 2 | mean | 99th pct | metal pixels: > 1 | > 2 | mean | 99th pct | at seed " +
      std::to_string(o.noise_seed) +
      ": > 1 | > 2 | mean abs change |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  md += "| spectral (reference) | " + fixed(spectral.seconds, 1) + " s | | | | | | | | | | | |\n";
  for (const auto& r : rows)
    md += "| " + r.label + " | " + fixed(r.seconds, 1) + " s | " + percent(r.all.above1) + " | " +
          percent(r.all.above2) + " | " + fixed(r.all.mean, 3) + " | " + fixed(r.all.p99, 2) + " | " +
          percent(r.metal.above1) + " | " + percent(r.metal.above2) + " | " + fixed(r.metal.mean, 3) + " | " +
          fixed(r.metal.p99, 2) + " | " +
          (r.again.rgb.empty()
               ? std::string(" |  |  |")
               : percent(r.repeat.above1) + " | " + percent(r.repeat.above2) + " | " + fixed(r.map_change, 3) + " |") +
          "\n";
  md += "\nΔE00 per pixel against the spectral render, CIELAB relative to the " + lab_white(run) +
        ". Metal pixels: the " + std::to_string(std::count(run.mask.begin(), run.mask.end(), 1)) +
        " pixels whose centre sees a metal directly. At seed " + std::to_string(o.noise_seed) +
        ": the same comparison with both renders at the noise seed; the mean abs change is the mean over pixels of the "
        "change in ΔE00 between the two maps, the noise in a same-seed comparison.\n";
  return md;
}

int run(const FresnelMapsOptions& o, const std::atomic<bool>* cancel) {
  validate(o);
  fs::create_directories(o.out);
  Run run{o, cancel, o.scene_file.empty() ? "built-in Cornell box" : o.scene_file, {}, {}};
  Compared spectral{"spectral", "spectral (reference)"};
  std::vector<Compared> rows;
  if (!render_all(run, spectral, rows)) return 130;
  const nlohmann::json models = delta_e_maps(run, spectral, rows);
  write_grid(run, spectral, rows);
  const std::string md = results_md(run, spectral, rows);
  const nlohmann::json doc = {{"scene", run.scene_name},
                              {"width", o.width},
                              {"height", o.height},
                              {"spp", o.spp},
                              {"seed", o.seed},
                              {"sampler", o.sampler},
                              {"max_depth", o.max_depth},
                              {"multiscatter", o.multiscatter},
                              {"color_space", run.space.name},
                              {"lab_white", lab_white(run)},
                              {"white_y", o.white_y},
                              {"spectral_seconds", spectral.seconds},
                              {"noise_seed", o.noise_floor ? nlohmann::json(o.noise_seed) : nlohmann::json(nullptr)},
                              {"percentile", "nearest rank"},
                              {"models", models}};
  nk::write_text_atomically(o.out + "/results.json", doc.dump(2) + "\n");
  nk::write_text_atomically(o.out + "/results.md", md);
  std::printf("%s\nfresnel-maps: wrote %s/grid.png, results.json, results.md, the renders and the ΔE00 maps\n",
              md.c_str(), o.out.c_str());
  return 0;
}

}  // namespace

int run_fresnel_maps(const FresnelMapsOptions& o, const std::atomic<bool>* cancel) {
  try {
    return run(o, cancel);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nkrender fresnel-maps: error: %s\n", e.what());
    return 1;
  }
}

CLI::App* add_fresnel_maps_command(CLI::App& app, FresnelMapsOptions& o) {
  using namespace nk::cli;
  auto* c = app.add_subcommand("fresnel-maps",
                               "render one scene with each Fresnel model and write per-pixel CIEDE2000 maps against "
                               "spectral; writes out/fresnel_maps/");
  c->add_option("scene", o.scene_file, "scene file; omitted: the built-in Cornell box");
  c->add_option("--models", o.models, "models compared with spectral: " + nk::join(compared_models()))
      ->capture_default_str()
      ->delimiter(',');
  c->add_option("--spp", o.spp, "samples per pixel of every render")->capture_default_str()->check(range(1, 1 << 20));
  c->add_option("--width", o.width, "image width")->capture_default_str()->check(range(1, 1 << 14));
  c->add_option("--height", o.height, "image height")->capture_default_str()->check(range(1, 1 << 14));
  c->add_option("--seed", o.seed, "seed of every render")->capture_default_str();
  c->add_option("--noise-seed", o.noise_seed, "seed of the second spectral render, the noise floor")
      ->capture_default_str();
  c->add_flag("!--no-noise-floor", o.noise_floor, "skip the second spectral render");
  c->add_option("--white-y", o.white_y,
                "CIELAB reference white: the space's white chromaticity at this Y of the linear render")
      ->capture_default_str()
      ->check(positive());
  c->add_option("--scale-max", o.scale_max, "ΔE00 at the top of the false-colour scale")
      ->capture_default_str()
      ->check(range(0.01, 1000.0));
  c->add_option("--threads", o.threads, "worker threads (0: all cores)")->capture_default_str()->check(threads());
  c->add_option("--max-depth", o.max_depth, "maximum bounces")->capture_default_str()->check(range(0, 1000));
  c->add_option("--sampler", o.sampler, "sampling strategy")
      ->capture_default_str()
      ->check(CLI::IsMember(nkr::sampler_names()));
  c->add_option("--multiscatter", o.multiscatter, "rough conductors (as nkrender's)")
      ->capture_default_str()
      ->check(one_of(nkr::multiscatter_names()));
  c->add_option("--materials", o.manifest, "metals from an nkc manifest.json instead of the compiled-in LUTs");
  c->add_option("--data-dir", o.data_dir, "dataset root for the spectral renders");
  c->add_option("--out", o.out, "output folder")->capture_default_str();
  c->add_flag("-q,--quiet", o.quiet, "no progress bars");
  return c;
}
