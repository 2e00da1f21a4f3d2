// Splitting and number parsing for line-oriented data files, strict enough to reject junk.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nk {

// Fields separated by whitespace and/or commas.
std::vector<std::string> split_fields(std::string_view line);

// A finite number occupying the whole field, or nothing ("nan", "inf", "1.2x" are rejected).
std::optional<double> parse_number(const std::string& field);

// The whole file; throws InputError naming it if it cannot be read.
std::string read_file_text(const std::string& path);

// The text's lines; throws InputError (naming `name`, the line) for binary (NUL or control) bytes.
std::vector<std::string> split_text_lines(const std::string& name, const std::string& text);

// Both: the file's lines.
std::vector<std::string> read_text_lines(const std::string& path);

}  // namespace nk
