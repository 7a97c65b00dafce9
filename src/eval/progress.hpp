#pragma once
// A progress bar for long runs on stderr: redrawn in place on a terminal, a line every 10%
// otherwise (CI logs, pipes).

#include <chrono>
#include <string>

namespace stepaside::eval {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  /// fraction in [0, 1]; `note` is shown after the bar (e.g. "t=12.3 s").
  void update(double fraction, const std::string& note = "");
  void finish(const std::string& note = "");

 private:
  std::string label_;
  bool enabled_, tty_, finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace stepaside::eval
