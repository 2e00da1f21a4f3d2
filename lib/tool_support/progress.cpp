#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace nkr {

void Progress::operator()(int done, int total) {
  static const bool tty = ::isatty(STDERR_FILENO);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int percent = total ? 100 * done / total : 100, width = 30, filled = total ? done * width / total : width;
  const double eta = done > 0 ? elapsed * (total - done) / done : 0;
  if (!tty) {
    if (percent / 10 == last_tenth_) return;
    last_tenth_ = percent / 10;
  }
  std::fprintf(stderr, "%s%s[%.*s%.*s] %3d%%  %.1fs elapsed, ETA %.1fs%s", tty ? "\r" : "", label_.c_str(), filled,
               "==============================", width - filled, "                              ", percent, elapsed,
               eta, tty ? " " : "\n");
}

void Progress::finish() {
  if (::isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
}

}  // namespace nkr
