#pragma once
// Progress on stderr: a redrawn bar with rate and ETA on a terminal, plain lines otherwise.
#include <chrono>
#include <string>

#include "runtime/progress.h"

namespace r3dm {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet);
  ~ProgressPrinter();
  ProgressFn fn();
  void update(const std::string& stage, size_t done, size_t total);
  void finish();

 private:
  bool quiet_, tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  int last_percent_ = -1;
};

}  // namespace r3dm
