// The LUTs compiled into the renderer from generated/ (kept apart so the rest of the renderer, which nkc
// links for its report, does not depend on nkc's own output).
#include "metal_library.h"
#include "metals.h"

#include <string>

namespace nkr {

MetalLibrary compiled_metals() {
  MetalLibrary lib;
  // generated/ is compiled from the source tree's catalogs (CMakeLists.txt, the luts target).
  lib.catalog = std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json";
  lib.cie_catalog = std::string(NKC_SOURCE_DIR) + "/cie/catalog.json";
  lib.albedo = nklut::ggx_albedo;
  for (const nklut::Lut* l : nklut::catalog) lib.luts.push_back(*l);
  return lib;
}

MetalLibrary make_metals(const std::string& manifest, FresnelMode fresnel, Multiscatter multiscatter,
                         const std::string& data_dir) {
  MetalLibrary lib = manifest.empty() ? compiled_metals() : load_manifest_metals(manifest);
  set_modes(lib, fresnel, multiscatter, data_dir);
  return lib;
}

}  // namespace nkr
