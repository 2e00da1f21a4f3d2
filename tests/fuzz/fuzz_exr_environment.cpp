// libFuzzer target: an OpenEXR environment map (OpenEXR's own reader and its hostile-file checks, then the
// size cap, the texel checks and the sampling distribution). Any outcome but a map or an error naming the file
// (std::runtime_error: OpenEXR's exceptions are wrapped) is a bug.
#include <stdexcept>

#include "environment.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nkr::load_environment_map(nk::fuzz::write_input("env.exr", data, size), 0, 1);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
