#include "atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace nk {

void write_text_file(const std::string& file, const std::string& text, const std::string& path) {
  FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  const bool ok =
      std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed: " + std::strerror(ok ? errno : err));
}

StagedWrites::~StagedWrites() {
  for (const auto& s : staged_) std::remove(s.first.c_str());
}

void StagedWrites::write(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  staged_.emplace_back(tmp, path);  // registered first, so a failing write's partial temporary is removed too
  write(tmp);
}

void StagedWrites::write_text(const std::string& path, const std::string& text) {
  write(path, [&](const std::string& tmp) { write_text_file(tmp, text, path); });
}

void StagedWrites::commit() {
  for (size_t i = 0; i < staged_.size(); ++i)
    if (std::rename(staged_[i].first.c_str(), staged_[i].second.c_str()) != 0) {
      const std::string why = std::strerror(errno), path = staged_[i].second;
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<long>(i));
      throw std::runtime_error(path + ": cannot rename the temporary file into place: " + why);
    }
  staged_.clear();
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
