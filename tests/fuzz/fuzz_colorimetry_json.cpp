// libFuzzer target: the colorimetry catalog (cie/catalog.json), its tables looked up in the data root, then
// the observer and illuminant integrated on the default grid. Any outcome but colorimetry or an error naming
// the input (an InputError or another runtime_error) is a bug: std::bad_alloc, a logic_error or a crash.
#include <stdexcept>

#include "color_space.h"
#include "colorimetry.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nk::load_colorimetry(nk::fuzz::write_input("catalog.json", data, size), {nk::fuzz::data_root()},
                         nk::WavelengthGrid{}, "D65", nk::color_space("srgb"));
  } catch (const std::runtime_error&) {
  }
  return 0;
}
