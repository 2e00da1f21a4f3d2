// Writes that never leave a truncated file: write a temporary file in the same folder, then rename().
#pragma once
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace nk {

// Calls write(temporary_path), then renames it over `path`; on any failure the temporary is removed,
// `path` keeps its previous content, and std::runtime_error names the file.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);
void write_text_atomically(const std::string& path, const std::string& text);

// Writes a text file completely (fsync'd), or throws naming `path`.
void write_text_file(const std::string& file, const std::string& text, const std::string& path);

// A set of outputs that replace their previous versions together: every file is written to a temporary
// beside it, and only when all have been written are they renamed into place. If any write fails (a
// full disk, say), the temporaries are removed and every previous output stays as it was.
class StagedWrites {
 public:
  StagedWrites() = default;
  StagedWrites(const StagedWrites&) = delete;
  StagedWrites& operator=(const StagedWrites&) = delete;
  ~StagedWrites();
  void write(const std::string& path, const std::function<void(const std::string& tmp)>& write);
  void write_text(const std::string& path, const std::string& text);
  void commit();  // renames every staged file into place

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // (temporary, final)
};

}  // namespace nk
