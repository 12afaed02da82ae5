#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

#include "cli/output.h"

namespace r3dm {

ProgressPrinter::ProgressPrinter(bool off)
    : off_(off || cli::quiet()),
      bar_(cli::output().force_progress || isatty(2) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressPrinter::~ProgressPrinter() { finish(); }

ProgressFn ProgressPrinter::fn() {
  return
      [this](const std::string& stage, size_t done, size_t total) { update(stage, done, total); };
}

void ProgressPrinter::update(const std::string& stage, size_t done, size_t total) {
  if (off_ || total == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (stage != stage_) {
    finish();
    stage_ = stage;
    start_ = last_ = now;
    last_tenth_ = -1;
  }
  if (done > total) done = total;
  if (bar_) {
    if (open_ && done != total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? double(done) / elapsed : 0;
    const int width = 30, filled = int(width * done / total);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(width - filled), '.');
    char tail[64];
    if (done == total)
      std::snprintf(tail, sizeof tail, "in %.1fs", elapsed);
    else if (rate > 0)
      std::snprintf(tail, sizeof tail, "ETA %.0fs", double(total - done) / rate);
    else
      std::snprintf(tail, sizeof tail, "ETA ?");
    std::fprintf(stderr, "\r%s [%s] %zu/%zu files %5.1f/s %s\033[K", stage.c_str(), bar.c_str(),
                 done, total, rate, tail);
    open_ = true;
    if (done == total) finish();
  } else {
    const int tenth = int(10 * done / total);
    if (!open_ && last_tenth_ < 0) {
      std::fprintf(stderr, "%s: 0", stage.c_str());
      open_ = true;
      last_tenth_ = 0;
    }
    for (int t = last_tenth_ + 1; t <= tenth; ++t) std::fprintf(stderr, "...%d", 10 * t);
    if (tenth > last_tenth_) last_tenth_ = tenth;
    if (done == total) {
      std::fprintf(stderr, " - done.");
      finish();
    }
  }
  std::fflush(stderr);
}

void ProgressPrinter::finish() {
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

}  // namespace r3dm
