// Loading any supported NK dataset by its file name: .nk (FreeSnell or SOPRA layout) or .yml/.yaml.
#pragma once
#include <string>

#include "nk_table.h"

namespace nk {

NkTable load_dataset(const std::string& path);

}  // namespace nk
