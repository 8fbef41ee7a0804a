#include "eval/svg.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace cbostm::eval {

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string blue_ramp(double t) {
  // ColorBrewer Blues, 9 classes, interpolated linearly in RGB.
  static constexpr std::array<std::array<int, 3>, 9> kStops = {{{247, 251, 255},
                                                                {222, 235, 247},
                                                                {198, 219, 239},
                                                                {158, 202, 225},
                                                                {107, 174, 214},
                                                                {66, 146, 198},
                                                                {33, 113, 181},
                                                                {8, 81, 156},
                                                                {8, 48, 107}}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double x = t * (kStops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(x), kStops.size() - 2);
  const double f = x - static_cast<double>(i);
  std::array<int, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::lround(kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k])));
  }
  return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
}

double text_width(std::string_view s, double font_size) {
  double units = 0;
  for (unsigned char c : s) {
    if ((c & 0xC0) == 0x80) continue;  // UTF-8 continuation byte
    units += (c >= 'A' && c <= 'Z') ? 0.68 : (c == '.' || c == ' ' || c == 'i' || c == 'l') ? 0.32 : 0.6;
  }
  return units * font_size;
}

Svg::Svg(double width, double height, std::string_view title) {
  out_ = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"{2}\">\n"
      "<title>{3}</title>\n"
      "<rect x=\"0\" y=\"0\" width=\"{0:.0f}\" height=\"{1:.0f}\" fill=\"#ffffff\"/>\n",
      width, height, kFont, xml_escape(title));
}

Svg& Svg::raw(std::string_view element) {
  out_ += element;
  out_ += '\n';
  return *this;
}

Svg& Svg::text(double x, double y, std::string_view s, double size, std::string_view anchor,
               std::string_view extra, double rotate) {
  out_ += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\" text-anchor=\"{}\"", x, y, size, anchor);
  if (rotate != 0) out_ += fmt::format(" transform=\"rotate({:.1f} {:.1f} {:.1f})\"", rotate, x, y);
  if (!extra.empty()) {
    out_ += ' ';
    out_ += extra;
  }
  out_ += '>' + xml_escape(s) + "</text>\n";
  return *this;
}

Svg& Svg::rect(double x, double y, double w, double h, std::string_view fill, std::string_view extra,
               std::string_view tooltip) {
  out_ += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"", x, y, w, h,
                      fill);
  if (!extra.empty()) {
    out_ += ' ';
    out_ += extra;
  }
  out_ += tooltip.empty() ? "/>\n" : "><title>" + xml_escape(tooltip) + "</title></rect>\n";
  return *this;
}

Svg& Svg::line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
               std::string_view extra) {
  out_ += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{:.1f}\"",
                      x1, y1, x2, y2, stroke, width);
  if (!extra.empty()) {
    out_ += ' ';
    out_ += extra;
  }
  out_ += "/>\n";
  return *this;
}

}  // namespace cbostm::eval
