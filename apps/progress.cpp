#include "apps/progress.h"

#include <cstdio>
#include <unistd.h>

namespace lw {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::stage(const std::string& name) {
  stage_ = name;
  draw(-1.0);
}

void Progress::update(double fraction) { draw(fraction); }

void Progress::draw(double fraction) {
  if (!enabled_) return;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (fraction >= 0.0)
    std::fprintf(stderr, "\r\033[Klinework: %s %3d%%  (%.1f s)", stage_.c_str(), int(fraction * 100.0 + 0.5), seconds);
  else
    std::fprintf(stderr, "\r\033[Klinework: %s...  (%.1f s)", stage_.c_str(), seconds);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace lw
