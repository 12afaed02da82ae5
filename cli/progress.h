#pragma once
// Progress on stderr. A bar redrawn in place with count, rate and time estimate on a terminal
// (or with --progress); elsewhere (logs, CI) GDAL's one line per stage: "build: 0...10...100 -
// done.". Nothing with -q.
#include <chrono>
#include <string>

#include "runtime/progress.h"

namespace r3dm {

class ProgressPrinter {
 public:
  // `off`: no progress for this run whatever the flags (e.g. --json output).
  explicit ProgressPrinter(bool off = false);
  ~ProgressPrinter();
  ProgressFn fn();
  void update(const std::string& stage, size_t done, size_t total);
  // Ends the current line, if any (call before printing anything else).
  void finish();

 private:
  bool off_, bar_;
  std::string stage_;
  bool open_ = false;  // a line of the current stage is on the screen, not yet ended
  std::chrono::steady_clock::time_point start_, last_;
  int last_tenth_ = -1;
};

}  // namespace r3dm
