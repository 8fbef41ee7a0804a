#include "progress.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <sys/ioctl.h>
#include <unistd.h>

namespace cboscan {
namespace {

constexpr auto kRedrawEvery = std::chrono::milliseconds(100);
constexpr std::size_t kItemKept = 24;  // code points of the item kept before the figures shrink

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

bool starts_code_point(char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }

std::size_t code_points(std::string_view s) {
  return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), starts_code_point));
}

// The first `width` code points, never splitting a UTF-8 sequence.
std::string cut_right(std::string_view s, std::size_t width) {
  std::string out;
  std::size_t points = 0;
  for (char c : s) {
    if (starts_code_point(c) && points++ == width) break;
    out += c;
  }
  return out;
}

std::string eta_text(std::size_t done, std::size_t total, double elapsed) {
  if (done >= total) return "0:00";
  if (done == 0) return "--:--";
  return clock_text(elapsed / static_cast<double>(done) * static_cast<double>(total - done));
}

double fraction_of(std::size_t done, std::size_t total) {
  return total > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 1.0;
}

}  // namespace

std::string shorten_left(std::string_view s, std::size_t width) {
  const std::size_t n = code_points(s);
  if (n <= width) return std::string(s);
  if (width == 0) return {};
  // Keep the last width - 1 code points behind the ellipsis.
  std::size_t skip = n - (width - 1), seen = 0, i = 0;
  for (; i < s.size(); ++i)
    if (starts_code_point(s[i]) && seen++ == skip) break;
  return "\u2026" + std::string(s.substr(i));
}

std::string progress_line(std::string_view label, std::size_t done, std::size_t total, double elapsed_s,
                          std::string_view item, std::size_t columns) {
  const double fraction = fraction_of(done, total);
  auto bar = [&](int width) {
    const auto filled = static_cast<std::size_t>(fraction * width);
    std::string b(static_cast<std::size_t>(width) + 3, '.');
    b.front() = '[';
    std::fill_n(b.begin() + 1, filled, '#');
    b[b.size() - 2] = ']';
    b.back() = ' ';
    return b;
  };
  const std::string counts = fmt::format("{}/{} {:3.0f}%", done, total, 100 * fraction);
  const std::string eta = "ETA " + eta_text(done, total, elapsed_s);
  const std::string elapsed = "elapsed " + clock_text(elapsed_s);
  const std::array<std::string, 5> layouts = {
      fmt::format("{} {}{}  {}  {}", label, bar(24), counts, elapsed, eta),
      fmt::format("{} {}{}  {}", label, bar(24), counts, eta),
      fmt::format("{} {}{}  {}", label, bar(8), counts, eta),
      fmt::format("{} {}  {}", label, counts, eta),
      fmt::format("{}/{}", done, total),
  };
  const std::size_t item_points = code_points(item);
  // First the widest figures that leave the item kItemKept code points; on a narrow terminal,
  // the widest that leave it 8.
  for (const std::size_t kept : {kItemKept, std::size_t{8}}) {
    const std::size_t item_wanted = std::min(item_points, kept);
    for (const std::string& figures : layouts) {
      const std::size_t used = code_points(figures) + (item.empty() ? 0 : 2);
      if (used + item_wanted > columns) continue;
      if (item.empty()) return figures;
      return figures + "  " + shorten_left(item, columns - used);
    }
  }
  return cut_right(layouts.back() + "  " + std::string(item), columns);  // narrower than any figures
}

ProgressBar::ProgressBar(std::size_t total, std::string label, bool quiet)
    : ProgressBar(total, std::move(label), quiet ? Output::none : Output::automatic, kLineEvery) {}

ProgressBar::ProgressBar(std::size_t total, std::string label, Output output, std::chrono::milliseconds line_every)
    : total_(total),
      label_(std::move(label)),
      output_(output == Output::automatic ? (::isatty(::fileno(stderr)) == 1 ? Output::terminal : Output::lines) : output),
      line_every_(line_every),
      start_(Clock::now()),
      last_draw_(start_) {
  if (output_ == Output::terminal) last_draw_ = start_ - kRedrawEvery;
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::tick(std::string_view item) {
  ++done_;
  if (output_ == Output::none || finished_) return;
  const auto now = Clock::now();
  if (output_ == Output::lines) {
    if (now - last_draw_ < line_every_) return;
    last_draw_ = now;
    print_line(item);
    return;
  }
  if (now - last_draw_ < kRedrawEvery && done_ != total_) return;
  last_draw_ = now;
  draw(item);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (output_ == Output::lines && printed_) print_line({});
  if (output_ != Output::terminal) return;
  draw({});
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void ProgressBar::print_line(std::string_view item) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  std::string line = fmt::format("cboscan: {} {}/{} ({:.0f} %), elapsed {}", label_, done_, total_,
                                 100 * fraction_of(done_, total_), clock_text(elapsed));
  if (done_ < total_) line += ", ETA " + eta_text(done_, total_, elapsed);
  if (!item.empty()) line += fmt::format(": {}", item);
  fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
  printed_ = true;
}

void ProgressBar::draw(std::string_view item) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  // Never wrap: a wrapped line cannot be redrawn in place with \r.
  const std::size_t columns = terminal_columns();
  const std::string line = progress_line(label_, done_, total_, elapsed, item, columns > 1 ? columns - 1 : columns);
  fmt::print(stderr, "\r{}\x1b[K", line);
  std::fflush(stderr);
}

cbostm::Progress progress_bars(std::optional<ProgressBar>& bar, bool quiet) {
  cbostm::Progress p;
  if (quiet) return p;
  p.begin = [&bar](std::string_view phase, std::size_t total) {
    bar.reset();
    if (total > 0) bar.emplace(total, std::string(phase));  // nothing to show for an empty phase
  };
  p.item = [&bar](std::string_view item) {
    if (bar) bar->tick(item);
  };
  p.end = [&bar] { bar.reset(); };
  return p;
}

}  // namespace cboscan
