#include "viz/colour_bar.hpp"

#include <fmt/core.h>

#include <cmath>

namespace cbostm::viz::detail {
namespace {

constexpr Rgb kInk = {40, 40, 40};

// The tick spacing [m] that keeps labels at least `min_px` apart.
double tick_step(double span_m, double bar_px, double min_px) {
  for (const double step : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (bar_px * step / span_m >= min_px) return step;
  return span_m;
}

std::string metres(double v) { return std::abs(v - std::round(v)) < 1e-9 ? fmt::format("{:.0f}", v) : fmt::format("{:.1f}", v); }

}  // namespace

void draw_colour_bar(Canvas& canvas, double y, const DepthColourScale& scale) {
  constexpr double kMargin = 12, kBarHeight = 12, kKeyWidth = 104, kFont = 11;
  const double x0 = kMargin;
  const double bar_w = std::max(40.0, canvas.width() - 2 * kMargin - kKeyWidth);
  RgbPixels ramp;
  ramp.width = static_cast<int>(bar_w);
  ramp.height = static_cast<int>(kBarHeight);
  ramp.pixels.resize(static_cast<std::size_t>(ramp.width) * static_cast<std::size_t>(ramp.height));
  for (int u = 0; u < ramp.width; ++u) {
    const Rgb c = turbo((u + 0.5) / ramp.width);
    for (int v = 0; v < ramp.height; ++v) ramp.pixels[static_cast<std::size_t>(v * ramp.width + u)] = c;
  }
  const double bar_y = y + 6;
  canvas.pixels(ramp, x0, bar_y);
  canvas.stroke_rect(x0, bar_y, ramp.width, kBarHeight, kInk, 0.5);

  const double span = scale.far_m - scale.near_m;
  const double step = tick_step(span, ramp.width, 34);
  const double first = std::ceil(scale.near_m / step - 1e-9) * step;
  auto at = [&](double m) { return x0 + (m - scale.near_m) / span * ramp.width; };
  const double label_y = bar_y + kBarHeight + 13;
  // The ends are always labelled; inner ticks only where they do not crowd an end's label.
  canvas.line(at(scale.near_m), bar_y + kBarHeight, at(scale.near_m), bar_y + kBarHeight + 3, kInk);
  canvas.text(at(scale.near_m), label_y, metres(scale.near_m), kFont, kInk, Align::left);
  const std::string far_label = metres(scale.far_m) + " m";
  canvas.line(at(scale.far_m), bar_y + kBarHeight, at(scale.far_m), bar_y + kBarHeight + 3, kInk);
  canvas.text(at(scale.far_m), label_y, far_label, kFont, kInk, Align::right);
  const double near_end = at(scale.near_m) + canvas.text_width(metres(scale.near_m), kFont) + 6;
  const double far_start = at(scale.far_m) - canvas.text_width(far_label, kFont) - 6;
  for (double m = first; m < scale.far_m - 1e-9; m += step) {
    if (m <= scale.near_m + 1e-9) continue;
    const std::string label = metres(m);
    const double half = canvas.text_width(label, kFont) / 2;
    canvas.line(at(m), bar_y + kBarHeight, at(m), bar_y + kBarHeight + 3, kInk);
    if (at(m) - half > near_end && at(m) + half < far_start) canvas.text(at(m), label_y, label, kFont, kInk, Align::centre);
  }

  const double key_x = x0 + ramp.width + 14;
  canvas.fill_rect(key_x, bar_y, kBarHeight, kBarHeight, kNoReturnColour);
  canvas.stroke_rect(key_x, bar_y, kBarHeight, kBarHeight, kInk, 0.5);
  canvas.text(key_x + kBarHeight + 5, bar_y + kBarHeight - 2, "no return", kFont, kInk);
  canvas.text(key_x, label_y, "optical depth", kFont, kInk);
}

}  // namespace cbostm::viz::detail
