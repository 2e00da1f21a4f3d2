#include "text_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "input_error.h"

namespace nk {

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::string current;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
      if (!current.empty()) fields.push_back(std::move(current)), current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) fields.push_back(std::move(current));
  return fields;
}

std::optional<double> parse_number(const std::string& field) {
  if (field.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string read_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "read error");
  return buf.str();
}

std::vector<std::string> split_text_lines(const std::string& name, const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  int number = 1;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n') {
      lines.push_back(std::move(line)), line.clear(), ++number;
      continue;
    }
    if (u < 0x20 && c != '\t' && c != '\r')
      throw InputError(name, number, "binary data (control byte " + std::to_string(u) + "), expected a text table");
    line += c;
  }
  if (!line.empty()) lines.push_back(std::move(line));
  return lines;
}

std::vector<std::string> read_text_lines(const std::string& path) {
  return split_text_lines(path, read_file_text(path));
}

}  // namespace nk
