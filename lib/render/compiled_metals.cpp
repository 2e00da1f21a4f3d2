// The LUTs compiled into the renderer from generated/ (kept apart so the rest of the renderer, which nkc
// links for its report, does not depend on nkc's own output).
#include "metal_library.h"
#include "metals.h"

namespace nkr {

MetalLibrary compiled_metals() {
  MetalLibrary lib;
  for (const nklut::Lut* l : nklut::catalog) lib.luts.push_back(*l);
  return lib;
}

}  // namespace nkr
