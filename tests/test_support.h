// Helpers shared by the tests: the data root and scratch files.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data_path.h"

namespace nk::test {

// The first data root that holds the FreeSnell tables.
inline std::string data_root() {
  for (const auto& r : data_search_path(""))
    if (std::filesystem::exists(r + "/nk/freesnell/au.nk")) return r;
  return {};
}

#define REQUIRE_DATA()               \
  if (nk::test::data_root().empty()) \
  GTEST_FAIL() << "datasets not found: set NKC_DATA_DIR or place them in ../shared/data"

inline std::string data(const std::string& relative) { return data_root() + "/" + relative; }

// A fresh, empty scratch folder for one test, removed when the test ends, whatever the outcome. Tests
// write only here: nothing in the temporary folder itself, nothing left behind.
struct ScratchDir {
  std::string path;
  explicit ScratchDir(const std::string& name)
      : path((std::filesystem::temp_directory_path() / ("nkc_test_" + name + "_" + std::to_string(::getpid())))
                 .string()) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
    std::filesystem::remove_all(path + ".nkc-cache", ec);  // nkc's cache beside a scratch folder used as --out
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  operator const std::string&() const { return path; }
  std::string operator/(const std::string& name) const { return path + "/" + name; }
};

inline std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs a shell command, returning its exit status and (through `output`) what it printed on stdout and
// stderr, captured in `dir`.
inline int run_capturing(const std::string& command, const std::string& dir, std::string& output) {
  const std::string log = dir + "/log.txt";
  const int s = std::system((command + " > " + log + " 2>&1").c_str());
  output = read_file(log);
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

// A catalog of the source catalog's entries named in `names` (and, if asked, its first coated entry),
// written into dir as catalog.json: for compiles that need a few materials, not the whole catalog.
inline std::string catalog_of(const std::string& dir, const std::vector<std::string>& names,
                              bool first_coated = false) {
  const auto all = nlohmann::json::parse(read_file(std::string(NKC_SOURCE_DIR) + "/nk_data/catalog.json"));
  nlohmann::json some = {{"materials", nlohmann::json::array()}};
  for (const auto& m : all["materials"]) {
    const bool named = std::find(names.begin(), names.end(), m["name"].get<std::string>()) != names.end();
    if (named || (first_coated && m.contains("film"))) some["materials"].push_back(m);
    if (!named && m.contains("film")) first_coated = false;
  }
  return write_file(dir, "catalog.json", some.dump(2));
}

}  // namespace nk::test
