// libFuzzer target: the Wavefront OBJ reader. Any outcome but triangles or an InputError is a bug.
#include "fuzz_file.h"
#include "input_error.h"
#include "obj_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nkr::load_obj(nk::fuzz::write_input("mesh.obj", data, size), 0, 1, {0, 0, 0}, nullptr);
  } catch (const nk::InputError&) {
  }
  return 0;
}
