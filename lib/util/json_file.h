// Reading a JSON file (nlohmann-json) with errors that name the file and the line.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace nk {

// Throws InputError "file:line: JSON syntax error: ..." or "file: cannot open file for reading".
nlohmann::json read_json_file(const std::string& path);
// The same from text; `name` is used in messages.
nlohmann::json parse_json_text(const std::string& name, const std::string& text);

}  // namespace nk
