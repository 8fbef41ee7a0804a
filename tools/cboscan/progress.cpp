#include "progress.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cstdio>
#include <sys/ioctl.h>
#include <unistd.h>

namespace cboscan {
namespace {

constexpr auto kRedrawEvery = std::chrono::milliseconds(100);

std::string clock_text(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

std::size_t terminal_columns() {
  winsize ws{};
  if (::ioctl(::fileno(stderr), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

// Cuts to `width` code points without splitting a UTF-8 sequence.
std::string fit(std::string_view s, std::size_t width) {
  std::string out;
  std::size_t points = 0;
  for (char c : s) {
    const bool starts_point = (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    if (starts_point && points++ == width) break;
    out += c;
  }
  return out;
}

}  // namespace

ProgressBar::ProgressBar(std::size_t total, std::string label)
    : total_(total),
      label_(std::move(label)),
      enabled_(::isatty(::fileno(stderr)) == 1),
      start_(Clock::now()),
      last_draw_(start_ - kRedrawEvery) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::tick(std::string_view item) {
  ++done_;
  if (!enabled_ || finished_) return;
  const auto now = Clock::now();
  if (now - last_draw_ < kRedrawEvery && done_ != total_) return;
  last_draw_ = now;
  draw(item);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  draw({});
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void ProgressBar::draw(std::string_view item) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double fraction = total_ > 0 ? std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_)) : 1.0;
  std::string eta = "--:--";
  if (done_ >= total_) {
    eta = "0:00";
  } else if (done_ > 0) {
    eta = clock_text(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
  }
  constexpr int kBarWidth = 24;
  const int filled = static_cast<int>(fraction * kBarWidth);
  const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                          std::string(static_cast<std::size_t>(kBarWidth - filled), '.');
  std::string line = fmt::format("{} [{}] {}/{} {:3.0f}%  elapsed {}  ETA {}", label_, bar, done_, total_,
                                 100 * fraction, clock_text(elapsed), eta);
  if (!item.empty()) line += fmt::format("  {}", item);
  // Never wrap: a wrapped line cannot be redrawn in place with \r.
  const std::size_t columns = terminal_columns();
  line = fit(line, columns > 1 ? columns - 1 : columns);
  fmt::print(stderr, "\r{}\x1b[K", line);
  std::fflush(stderr);
}

}  // namespace cboscan
