#include "metal_library.h"

#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringVectorAttribute.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "catalog.h"
#include "data_path.h"
#include "dataset.h"
#include "input_error.h"
#include "json_file.h"

namespace nkr {

int MetalLibrary::find(const std::string& name) const {
  for (size_t i = 0; i < luts.size(); ++i)
    if (name == luts[i].meta.name) return static_cast<int>(i);
  return -1;
}

std::string MetalLibrary::known_names() const {
  std::string s;
  for (const auto& l : luts) s += (s.empty() ? "" : ", ") + std::string(l.meta.name);
  return s;
}

MetalLibrary load_manifest_metals(const std::string& path) {
  using nlohmann::json;
  const json j = nk::read_json_file(path);
  MetalLibrary lib;
  try {
    const json& s = j.at("settings");
    const std::string exr = (std::filesystem::path(path).parent_path() / j.at("exr").get<std::string>()).string();
    Imf::InputFile file(exr.c_str());
    const auto box = file.header().dataWindow();
    const int w = box.max.x - box.min.x + 1, h = box.max.y - box.min.y + 1;
    if (w != s.at("angles").get<int>()) throw nk::InputError(exr, 0, "width differs from the manifest's angle count");
    std::vector<float> px(static_cast<size_t>(w) * h * 3);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B",
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data() + c - 3 * (box.min.x + static_cast<size_t>(box.min.y) * w)), 12, 12 * w));
    file.setFrameBuffer(fb);
    file.readPixels(box.min.y, box.max.y);
    auto keep = [&](const std::string& v) { return lib.strings.emplace_back(std::make_shared<std::string>(v))->c_str(); };
    const nklut::Param param = s.at("parametrisation") == "uniform-theta" ? nklut::Param::theta : nklut::Param::cos_theta;
    for (const json& m : j.at("materials")) {
      const int row = m.at("exr_row").get<int>();
      if (row < 0 || row >= h) throw nk::InputError(path, 0, "exr_row of " + m.at("name").get<std::string>() + " is outside the atlas");
      auto data = std::make_shared<std::vector<float>>(px.begin() + static_cast<long>(row) * w * 3, px.begin() + static_cast<long>(row + 1) * w * 3);
      nklut::Metadata meta{keep(m.at("name")), keep(m.at("display_name")), keep(m.at("citation")), keep(m.at("source")),
                           keep(m.at("sha256")), w, param, keep(s.at("illuminant").at("name")), keep(s.at("color_space").at("name")),
                           s.at("ambient_ior").get<double>(), keep(s.at("interpolation")), keep(s.at("extrapolation"))};
      lib.luts.push_back({meta, data->data()});
      lib.storage.push_back(data);
    }
  } catch (const json::exception& e) {
    throw nk::InputError(path, 0, std::string("manifest is missing a field nkrender needs: ") + e.what());
  } catch (const Iex::BaseExc& e) {
    throw nk::InputError(path, 0, std::string("cannot read the manifest's EXR atlas: ") + e.what());
  }
  return lib;
}

void enable_spectral_fresnel(MetalLibrary& lib, const std::string& data_dir) {
  if (lib.luts.empty()) return;
  const nklut::Metadata& m0 = lib.luts[0].meta;
  nk::WavelengthGrid grid;
  const auto roots = nk::data_search_path(data_dir);
  const std::string src = NKC_SOURCE_DIR;
  lib.colorimetry = std::make_shared<nk::Colorimetry>(
      nk::load_colorimetry(src + "/cie/catalog.json", roots, grid, m0.illuminant, nk::color_space(m0.color_space)));
  const auto interp = std::string(m0.interpolation) == "linear-in-energy" ? nk::Interpolation::energy : nk::Interpolation::wavelength;
  const auto extrap = std::string(m0.extrapolation) == "clamp" ? nk::Extrapolation::clamp : nk::Extrapolation::error;
  lib.media.clear();
  for (const auto& l : lib.luts) {
    const std::string path = nk::resolve_catalog_file(src + "/nk_data/catalog.json", l.meta.source, roots);
    lib.media.push_back(nk::media_on_grid(nk::resample(nk::load_dataset(path), grid, interp, extrap), l.meta.ambient_ior));
  }
  lib.spectral = true;
}

}  // namespace nkr
