// libFuzzer target: the refractiveindex.info YAML importer (yaml-cpp underneath), then resampling.
#include <cstdint>
#include <string>

#include "input_error.h"
#include "refractiveindex_yaml.h"
#include "spectral_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const nk::NkTable t =
        nk::parse_refractiveindex_yaml_text("fuzz.yml", std::string(reinterpret_cast<const char*>(data), size));
    if (!t.rows.empty()) nk::resample(t, nk::WavelengthGrid{}, nk::Interpolation::wavelength, nk::Extrapolation::clamp);
  } catch (const nk::InputError&) {
  }
  return 0;
}
