#include "atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace nk {

namespace fs = std::filesystem;

namespace {

std::string suffix() { return ".tmp." + std::to_string(::getpid()); }

// The process id that ends `name` after `marker` (".tmp.", ".old."), or 0.
pid_t pid_after(const std::string& name, const std::string& marker) {
  const size_t at = name.rfind(marker);
  if (at == std::string::npos || at + marker.size() == name.size()) return 0;
  pid_t pid = 0;
  for (size_t i = at + marker.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || pid > 100000000) return 0;
    pid = pid * 10 + (name[i] - '0');
  }
  return pid;
}

bool running(pid_t pid) { return ::kill(pid, 0) == 0 || errno == EPERM; }

void fsync_dir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) ::fsync(fd), ::close(fd);
}

// `from` (a tree) hard-linked at `to`: the same files, no copies. Symbolic links are recreated as links.
void link_tree(const fs::path& from, const fs::path& to) {
  const fs::file_status st = fs::symlink_status(from);
  if (fs::is_symlink(st)) {
    fs::copy_symlink(from, to);
  } else if (fs::is_directory(st)) {
    fs::create_directory(to, from);
    for (const auto& e : fs::directory_iterator(from)) link_tree(e.path(), to / e.path().filename());
  } else {
    fs::create_hard_link(from, to);
  }
}

// Whether `dir` is this process's working directory or one of its ancestors.
bool holds_working_directory(const fs::path& dir) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec), cwd = fs::current_path(ec);
  if (ec || d.empty()) return false;
  return std::mismatch(d.begin(), d.end(), cwd.begin(), cwd.end()).first == d.end();
}

}  // namespace

void write_text_file(const std::string& file, const std::string& text, const std::string& path) {
  FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  const bool ok =
      std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed: " + std::strerror(ok ? errno : err));
}

StagedWrites::StagedWrites(const std::string& folder) {
  std::error_code ec;
  fs::path f = fs::path(folder).lexically_normal();
  if (!f.has_filename()) f = f.parent_path();   // "out/" is "out"
  if (fs::is_symlink(f)) f = fs::canonical(f);  // replace the folder the link names, not the link
  if (fs::exists(f) && !fs::is_directory(f)) throw std::runtime_error(folder + ": cannot create the output folder");
  fs::create_directories(f.parent_path().empty() ? "." : f.parent_path(), ec);
  remove_stale_staging(f.string());
  if (holds_working_directory(f)) return;  // a process's working folder cannot be swapped: file by file
  folder_ = f.string();
  stage_ = folder_ + suffix();
  fs::remove_all(stage_, ec);
  if (!fs::create_directory(stage_, ec))
    throw std::runtime_error(folder + ": cannot create the output folder (staging " + stage_ + ": " + ec.message() +
                             ")");
}

StagedWrites::~StagedWrites() {
  std::error_code ec;
  if (!stage_.empty()) fs::remove_all(stage_, ec);
  for (const auto& s : staged_) std::remove(s.first.c_str());
}

void StagedWrites::write(const std::string& path, const std::function<void(const std::string&)>& write) {
  std::string tmp = path + suffix();
  if (!stage_.empty()) {
    const fs::path p(path);
    if (p.parent_path().lexically_normal() != fs::path(folder_) &&
        !(fs::exists(p.parent_path()) && fs::equivalent(p.parent_path(), folder_)))
      throw std::logic_error(path + ": not directly in the staged folder " + folder_);
    tmp = (fs::path(stage_) / p.filename()).string();
    for (const auto& s : staged_)
      if (s.first == tmp) throw std::logic_error(path + ": written twice in one set");
  }
  staged_.emplace_back(tmp, path);  // registered first, so a failing write's partial temporary is removed too
  write(tmp);
}

void StagedWrites::write_text(const std::string& path, const std::string& text) {
  write(path, [&](const std::string& tmp) { write_text_file(tmp, text, path); });
}

void StagedWrites::commit() {
  if (!stage_.empty()) return commit_folder();
  for (size_t i = 0; i < staged_.size(); ++i)
    if (std::rename(staged_[i].first.c_str(), staged_[i].second.c_str()) != 0) {
      const std::string why = std::strerror(errno), path = staged_[i].second;
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<long>(i));
      throw std::runtime_error(path + ": cannot rename the temporary file into place: " + why);
    }
  staged_.clear();
}

void StagedWrites::commit_folder() {
  const fs::path stage(stage_), folder(folder_);
  const bool existed = fs::exists(folder);
  if (existed) {  // the folder's entries this set does not replace come along, as hard links
    fs::permissions(stage, fs::status(folder).permissions());
    for (const auto& e : fs::directory_iterator(folder))
      if (!fs::exists(fs::symlink_status(stage / e.path().filename())))
        link_tree(e.path(), stage / e.path().filename());
  }
  fsync_dir(stage_);
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(folder_ + ": " + what + ": " + std::strerror(errno));
  };
  if (!existed) {
    if (std::rename(stage_.c_str(), folder_.c_str()) != 0) fail("cannot move the new outputs into place");
  } else if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, folder_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS) fail("cannot swap the new outputs into place");
    const std::string aside = folder_ + ".old." + std::to_string(::getpid());  // no exchange on this filesystem
    if (std::rename(folder_.c_str(), aside.c_str()) != 0) fail("cannot move the previous outputs aside");
    if (std::rename(stage_.c_str(), folder_.c_str()) != 0) {
      const int err = errno;
      std::rename(aside.c_str(), folder_.c_str());
      errno = err;
      fail("cannot move the new outputs into place");
    }
    std::rename(aside.c_str(), stage_.c_str());  // removed below with the staging folder
  }
  fsync_dir(folder.parent_path().empty() ? "." : folder.parent_path().string());
  staged_.clear();
  std::error_code ec;
  fs::remove_all(stage_, ec);  // the previous folder, now under the staging name
  stage_.clear();
}

void remove_stale_staging(const std::string& folder) {
  std::error_code ec;
  const fs::path f = fs::path(folder).lexically_normal();
  const fs::path parent = f.parent_path().empty() ? fs::path(".") : f.parent_path();
  const std::string base = f.filename().string();
  // Listed first, then acted on: an iterator's folder is not changed under it.
  const auto stale = [&](const fs::path& dir, const std::string& prefix, const std::string& marker) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      const pid_t pid = pid_after(name, marker);
      if (name.rfind(prefix, 0) == 0 && pid != 0 && !running(pid)) out.push_back(e.path());
    }
    return out;
  };
  for (const fs::path& p : stale(parent, base + ".old.", ".old."))  // a folder moved aside by a killed commit
    if (!fs::exists(f))
      fs::rename(p, f, ec);
    else
      fs::remove_all(p, ec);
  for (const fs::path& p : stale(parent, base + ".tmp.", ".tmp.")) fs::remove_all(p, ec);
  if (fs::is_directory(f))
    for (const fs::path& p : stale(f, "", ".tmp."))
      if (fs::is_regular_file(fs::symlink_status(p))) fs::remove(p, ec);
}

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  StagedWrites s;
  s.write(path, write);
  s.commit();
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) { write_text_file(tmp, text, path); });
}

}  // namespace nk
