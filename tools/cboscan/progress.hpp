#pragma once
// A one-line progress bar on stderr for long runs (recording, classifying). It draws only when
// stderr is a terminal, so logs and pipes stay clean, and redraws at most ten times a second.
#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

namespace cboscan {

class ProgressBar {
 public:
  ProgressBar(std::size_t total, std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // One more item done; `item` (e.g. the file) is shown after the figures. Not thread-safe.
  void tick(std::string_view item = {});
  // Draws the final state and ends the line. Called by the destructor if not called before.
  void finish();

 private:
  void draw(std::string_view item);

  using Clock = std::chrono::steady_clock;
  std::size_t total_;
  std::size_t done_ = 0;
  std::string label_;
  bool enabled_;
  bool finished_ = false;
  Clock::time_point start_;
  Clock::time_point last_draw_;
};

}  // namespace cboscan
