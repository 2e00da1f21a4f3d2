// Writes that never leave a truncated file: write a temporary file in the same folder, then rename().
#pragma once
#include <functional>
#include <string>

namespace nk {

// Calls write(temporary_path), then renames it over `path`; on any failure the temporary is removed,
// `path` keeps its previous content, and std::runtime_error names the file.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace nk
