// libFuzzer target: the FreeSnell / SOPRA parser, then resampling and validation of whatever it accepts.
// Any outcome but a table or an InputError is a bug.
#include <cstdint>
#include <string>

#include "freesnell.h"
#include "input_error.h"
#include "r0_validation.h"
#include "spectral_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const nk::NkTable t = nk::parse_freesnell_text("fuzz.nk", std::string(reinterpret_cast<const char*>(data), size));
    nk::validate_r0(t, nk::WavelengthGrid{});
    nk::resample(t, nk::WavelengthGrid{}, nk::Interpolation::energy, nk::Extrapolation::clamp);
  } catch (const nk::InputError&) {
  }
  return 0;
}
