// A progress line on stderr with elapsed time and ETA: redrawn in place on a terminal, one line per
// tenth in a log (CI, a pipe), so logs stay short.
#pragma once
#include <chrono>
#include <string>

namespace nkr {

class Progress {
 public:
  explicit Progress(std::string label) : label_(std::move(label)), start_(std::chrono::steady_clock::now()) {}
  void operator()(int done, int total);
  void finish();  // ends the line on a terminal

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  int last_tenth_ = -1;
};

}  // namespace nkr
