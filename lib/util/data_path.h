// Where datasets are found: --data-dir, then $NKC_DATA_DIR, then ../shared/data beside the repository.
#pragma once
#include <string>
#include <vector>

namespace nk {

constexpr const char* kDataDirEnv = "NKC_DATA_DIR";

// The roots to search, in order (empty entries dropped).
std::vector<std::string> data_search_path(const std::string& cli_data_dir);

// The first existing `root/relative`; throws std::runtime_error listing every place tried.
std::string resolve_data_file(const std::string& relative, const std::vector<std::string>& roots);

// A default path (e.g. "generated/manifest.json") as given when it exists from the working directory, else
// the same path in the source tree the tools were built from, else as given (for the error message).
std::string locate_default(const std::string& path);

// The file a catalog names: beside the catalog, else in the data roots.
std::string resolve_catalog_file(const std::string& catalog_path, const std::string& file,
                                 const std::vector<std::string>& roots);

}  // namespace nk
