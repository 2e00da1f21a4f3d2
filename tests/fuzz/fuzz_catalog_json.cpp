// libFuzzer target: the material catalog (nk_data/catalog.json: entries, films, every optional field).
// Any outcome but a catalog or an InputError is a bug.
#include "catalog.h"
#include "fuzz_file.h"
#include "input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nk::load_catalog(nk::fuzz::write_input("catalog.json", data, size));
  } catch (const nk::InputError&) {
  }
  return 0;
}
