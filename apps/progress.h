#pragma once
// A one-line progress report on stderr, redrawn in place; silent when stderr is not a
// terminal or with --quiet, so logs and pipes stay clean.
#include <chrono>
#include <string>

namespace lw {

class Progress {
 public:
  explicit Progress(bool enabled);
  ~Progress();
  // Starts a named stage; the previous one is finished.
  void stage(const std::string& name);
  // Fraction in [0, 1] of the current stage.
  void update(double fraction);
  void finish();

 private:
  void draw(double fraction);
  bool enabled_;
  bool drawn_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

bool stderr_is_terminal();

}  // namespace lw
