#pragma once
// Progress of a long run (recording, classifying, simulating) on stderr. On a terminal: one line
// redrawn in place at most ten times a second, fitted to the terminal's width (the item, e.g. the
// file, is shortened from the left, never to nothing). Elsewhere (a CI log, a pipe): a plain line
// every few seconds, and one at the end if any was printed. Nothing at all when quiet.
#include <cbostm/core/progress.hpp>

#include <chrono>
#include <optional>
#include <cstddef>
#include <string>
#include <string_view>

namespace cboscan {

// The text of one redrawn progress line, at most `columns` code points: the figures, then the
// item cut from the left ("…/closed/r1_000001.pcd"). What goes first when space is short: the
// item's head, then the elapsed time, then most of the bar, then the bar.
[[nodiscard]] std::string progress_line(std::string_view label, std::size_t done, std::size_t total, double elapsed_s,
                                        std::string_view item, std::size_t columns);
// The item's last `width` code points, led by "…" if it was cut.
[[nodiscard]] std::string shorten_left(std::string_view s, std::size_t width);

class ProgressBar {
 public:
  enum class Output { automatic, terminal, lines, none };
  static constexpr std::chrono::milliseconds kLineEvery{5000};

  ProgressBar(std::size_t total, std::string label, bool quiet = false);
  // As the above with the output chosen (automatic: terminal if stderr is one, else lines) and
  // the spacing of plain lines.
  ProgressBar(std::size_t total, std::string label, Output output, std::chrono::milliseconds line_every);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // One more item done; `item` (e.g. the file) is shown after the figures. Not thread-safe.
  void tick(std::string_view item = {});
  // Draws the final state and ends the line. Called by the destructor if not called before.
  void finish();

 private:
  void draw(std::string_view item);
  void print_line(std::string_view item);

  using Clock = std::chrono::steady_clock;
  std::size_t total_;
  std::size_t done_ = 0;
  std::string label_;
  Output output_;
  std::chrono::milliseconds line_every_;
  bool finished_ = false;
  bool printed_ = false;  // lines: whether a line went out (then the end gets one too)
  Clock::time_point start_;
  Clock::time_point last_draw_;
};

// Callbacks that draw a bar per phase of a library job into `bar` (nothing when quiet).
[[nodiscard]] cbostm::Progress progress_bars(std::optional<ProgressBar>& bar, bool quiet);

}  // namespace cboscan
