#include "json_file.h"

#include <algorithm>

#include "input_error.h"
#include "text_fields.h"

namespace nk {

nlohmann::json read_json_file(const std::string& path) { return parse_json_text(path, read_file_text(path)); }

nlohmann::json parse_json_text(const std::string& name, const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte offset; count the newlines before it for the line.
    const size_t end = std::min(text.size(), e.byte > 0 ? e.byte - 1 : 0);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(end), '\n'));
    throw InputError(name, line, std::string("JSON syntax error: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range: a number too large for a double
    throw InputError(name, 0, std::string("JSON error: ") + e.what());
  }
}

std::string string_at(const std::string& path, const nlohmann::json& obj, const std::string& where, const char* key,
                      bool required) {
  if (!obj.contains(key)) {
    if (!required) return {};
    throw InputError(path, 0, where + "." + key + ": missing, expected a string");
  }
  if (!obj[key].is_string()) throw InputError(path, 0, where + "." + key + ": expected a string");
  return obj[key].get<std::string>();
}

}  // namespace nk
