#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace r3dm {

ProgressPrinter::ProgressPrinter(bool quiet)
    : quiet_(quiet), tty_(isatty(2) != 0), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressPrinter::~ProgressPrinter() { finish(); }

ProgressFn ProgressPrinter::fn() {
  return [this](const std::string& stage, size_t done, size_t total) { update(stage, done, total); };
}

void ProgressPrinter::update(const std::string& stage, size_t done, size_t total) {
  if (quiet_ || total == 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int percent = int(100 * done / total);
  if (tty_) {
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double rate = elapsed > 0 ? double(done) / elapsed : 0;
    const double eta = rate > 0 ? double(total - done) / rate : 0;
    const int width = 30, filled = int(width * done / total);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(width - filled), '.');
    std::fprintf(stderr, "\r%s [%s] %zu/%zu files  %.1f/s  ETA %.0fs ", stage.c_str(), bar.c_str(), done, total, rate, eta);
    drawn_ = true;
  } else if (percent / 10 != last_percent_ / 10 || done == total) {
    std::fprintf(stderr, "%s: %zu/%zu files (%d%%)\n", stage.c_str(), done, total, percent);
  }
  last_percent_ = percent;
}

void ProgressPrinter::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace r3dm
