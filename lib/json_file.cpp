#include "json_file.h"

#include <fstream>

#include "input_error.h"

namespace nk {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file for reading");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte offset; count the newlines before it for the line.
    std::ifstream again(path);
    int line = 1;
    for (size_t i = 0; i + 1 < e.byte && again; ++i)
      if (again.get() == '\n') ++line;
    throw InputError(path, line, std::string("JSON syntax error: ") + e.what());
  }
}

}  // namespace nk
