#include "dataset.h"

#include "freesnell.h"
#include "input_error.h"
#include "refractiveindex_yaml.h"

namespace nk {

NkTable load_dataset(const std::string& path) {
  auto ends_with = [&](const char* ext) {
    const std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".nk")) return parse_freesnell(path);
  if (ends_with(".yml") || ends_with(".yaml")) return parse_refractiveindex_yaml(path);
  throw InputError(path, 0,
                   "unknown dataset format: expected a .nk (FreeSnell/SOPRA) or .yml (refractiveindex.info) file");
}

}  // namespace nk
