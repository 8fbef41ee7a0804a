#pragma once
// Coordinates written as text (ascii PCD and PLY), read to the same float PCL's readers produce:
// correctly rounded; a value too large for the type becomes infinite (then NaN with its point), a
// value too small becomes the nearest denormal or zero; nan and inf are numbers. Anything else
// is not a number, and the caller refuses the line.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace cbostm::io {

// A float32 (F 4, PLY float) or float64 (F 8, PLY double) value, returned as the float the frame
// stores.
[[nodiscard]] inline std::optional<float> parse_coordinate(std::string_view s, bool is_double) {
  // from_chars takes no '+'; one is allowed, as strtod allows it, but not "+-1".
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-') return std::nullopt;
  }
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (is_double) {
    double d = 0.0;
    const auto [p, ec] = std::from_chars(first, last, d);
    if (p != last) return std::nullopt;
    if (ec == std::errc::result_out_of_range) d = std::strtod(std::string(s).c_str(), nullptr);
    else if (ec != std::errc()) return std::nullopt;
    // Beyond float's range: infinite, never an out-of-range conversion.
    if (std::isfinite(d) && std::fabs(d) > std::numeric_limits<float>::max()) {
      return std::numeric_limits<float>::infinity();
    }
    return static_cast<float>(d);
  }
  float f = 0.0f;
  const auto [p, ec] = std::from_chars(first, last, f);
  if (p != last) return std::nullopt;
  if (ec == std::errc::result_out_of_range) f = std::strtof(std::string(s).c_str(), nullptr);
  else if (ec != std::errc()) return std::nullopt;
  return f;
}

}  // namespace cbostm::io
