// Reading a JSON file (nlohmann-json) with errors that name the file and the line.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace nk {

// Throws InputError "file:line: JSON syntax error: ..." or "file: cannot open file for reading".
nlohmann::json read_json_file(const std::string& path);
// The same from text; `name` is used in messages.
nlohmann::json parse_json_text(const std::string& name, const std::string& text);

// obj[key] as a string; `where` is the JSON path of obj, for the message. Throws InputError naming `path`
// and where.key when it is missing (and required) or not a string; a missing optional key gives "".
std::string string_at(const std::string& path, const nlohmann::json& obj, const std::string& where, const char* key,
                      bool required = true);

}  // namespace nk
