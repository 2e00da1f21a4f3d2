// An error in a user's input file: names the file, the line (0 when the file as a whole is at fault)
// and what was expected, formatted the way compilers do so editors can jump to it.
#pragma once
#include <stdexcept>
#include <string>

namespace nk {

struct InputError : std::runtime_error {
  InputError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what) {}
};

}  // namespace nk
