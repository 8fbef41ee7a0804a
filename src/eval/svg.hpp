#pragma once
// Minimal helpers for writing self-contained SVG documents by hand. Internal to the eval part.
#include <string>
#include <string_view>

namespace cbostm::eval {

// Okabe-Ito colours: told apart with every common kind of colour blindness.
inline constexpr const char* kMetricColours[4] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7"};
inline constexpr const char* kFont = "DejaVu Sans, Verdana, Arial, Helvetica, sans-serif";

[[nodiscard]] std::string xml_escape(std::string_view s);

// Point on the light-to-dark blue ramp (ColorBrewer "Blues", colour-blind safe), t in [0, 1].
[[nodiscard]] std::string blue_ramp(double t);

// A rough width of text in the SVG font, for layout (no font metrics available here).
[[nodiscard]] double text_width(std::string_view s, double font_size);

class Svg {
 public:
  Svg(double width, double height, std::string_view title);
  Svg& raw(std::string_view element);
  // anchor: start, middle or end; rotate in degrees about (x, y).
  Svg& text(double x, double y, std::string_view s, double size, std::string_view anchor = "start",
            std::string_view extra = {}, double rotate = 0);
  // A non-empty tooltip becomes the rectangle's <title>, shown when hovering in a browser.
  Svg& rect(double x, double y, double w, double h, std::string_view fill, std::string_view extra = {},
            std::string_view tooltip = {});
  Svg& line(double x1, double y1, double x2, double y2, std::string_view stroke, double width = 1,
            std::string_view extra = {});
  [[nodiscard]] std::string str() const { return out_ + "</svg>\n"; }

 private:
  std::string out_;
};

}  // namespace cbostm::eval
