// libFuzzer target: the scene-file loader, with one metal ("gold", a flat LUT) in the library.
#include <cstdint>
#include <string>
#include <vector>

#include "input_error.h"
#include "scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::vector<float> flat(3 * 16, 0.9f);
  nkr::MetalLibrary metals;
  nklut::Lut gold{};
  gold.meta.name = "gold", gold.meta.size = 16, gold.rgb = flat.data();
  metals.luts.push_back(gold);
  try {
    nkr::load_scene_text("/nonexistent/fuzz.json", std::string(reinterpret_cast<const char*>(data), size), metals);
  } catch (const nk::InputError&) {
  }
  return 0;
}
