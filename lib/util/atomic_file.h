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

// A set of outputs, each written to a temporary and renamed into place only when all have been written.
// If a write fails (a full disk, say), or the set is destroyed uncommitted (an exception), the temporaries
// are removed and every previous output stays as it was.
//
// StagedWrites(): the files may lie anywhere, each beside its temporary; commit() renames them one by one,
// so each file is replaced atomically but the set is not: a process killed during commit() leaves some
// files new and some old.
//
// StagedWrites(folder): every file lies directly in `folder`, and the set is all or nothing even if the
// process is killed at any point: the files are staged in a fresh sibling folder (<folder>.tmp.<pid>), the
// folder's other entries are hard-linked beside them (a user's unrelated files are kept), and commit() swaps
// the two folders with one rename (Linux renameat2 RENAME_EXCHANGE; where a filesystem lacks it, the old
// folder is moved aside first, so that for an instant the folder is absent, never mixed). A run killed
// before that leaves only the sibling, which remove_stale_staging deletes. A folder that is the process's
// working directory (or holds it) cannot be swapped from under it: it is then written as StagedWrites() does.
class StagedWrites {
 public:
  StagedWrites() = default;
  explicit StagedWrites(const std::string& folder);
  StagedWrites(const StagedWrites&) = delete;
  StagedWrites& operator=(const StagedWrites&) = delete;
  ~StagedWrites();
  void write(const std::string& path, const std::function<void(const std::string& tmp)>& write);
  void write_text(const std::string& path, const std::string& text);
  void commit();  // renames every staged file (or the staged folder) into place

 private:
  void commit_folder();
  std::string folder_, stage_;                               // folder mode only
  std::vector<std::pair<std::string, std::string>> staged_;  // (temporary, final)
};

// Removes what killed runs left of a StagedWrites(folder) (or of a per-file one) in `folder`: sibling
// staging folders <folder>.tmp.<pid> and files <name>.tmp.<pid> inside it whose process is gone. A folder
// moved aside (<folder>.old.<pid>) is moved back if the folder itself is missing, else removed.
void remove_stale_staging(const std::string& folder);

}  // namespace nk
