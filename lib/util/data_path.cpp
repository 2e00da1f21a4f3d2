#include "data_path.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace nk {

std::vector<std::string> data_search_path(const std::string& cli) {
  std::vector<std::string> roots;
  if (!cli.empty()) roots.push_back(cli);
  if (const char* env = std::getenv(kDataDirEnv); env && *env) roots.push_back(env);
  roots.push_back(std::string(NKC_SOURCE_DIR) + "/../shared/data");
  return roots;
}

std::string resolve_data_file(const std::string& relative, const std::vector<std::string>& roots) {
  namespace fs = std::filesystem;
  if (fs::path(relative).is_absolute()) {
    if (fs::exists(relative)) return relative;
    throw std::runtime_error(relative + ": no such file");
  }
  std::string tried;
  for (const auto& root : roots) {
    const fs::path p = fs::path(root) / relative;
    if (fs::is_regular_file(p)) return p.lexically_normal().string();
    tried += "\n  " + p.string();
  }
  throw std::runtime_error(relative + ": not found in the data search path (--data-dir, $" + kDataDirEnv +
                           ", ../shared/data); tried:" + tried);
}

std::string resolve_catalog_file(const std::string& catalog_path, const std::string& file,
                                 const std::vector<std::string>& roots) {
  const auto beside = std::filesystem::path(catalog_path).parent_path() / file;
  if (std::filesystem::is_regular_file(beside)) return beside.lexically_normal().string();
  return resolve_data_file(file, roots);
}

std::string locate_default(const std::string& path) {
  if (std::filesystem::exists(path)) return path;
  const std::string in_source = std::string(NKC_SOURCE_DIR) + "/" + path;
  return std::filesystem::exists(in_source) ? in_source : path;
}

}  // namespace nk
