// For targets whose loader reads a file by path: the input written to one scratch file per process (in
// TMPDIR), rewritten for each input, so the loader runs exactly as it does on a user's file.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace nk::fuzz {

inline std::string scratch_dir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const auto d = std::filesystem::path(tmp ? tmp : "/tmp") / ("nk_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

inline std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}

// The datasets' root, for inputs that name shipped tables (NKC_DATA_DIR, else ../shared/data).
inline std::string data_root() {
  const char* d = std::getenv("NKC_DATA_DIR");
  return d ? d : "../shared/data";
}

}  // namespace nk::fuzz
