#pragma once
// A rectangle of an organised frame's pixels: the part of the image that can hold an area's points
// (project_area, cbostm/core/projection.hpp), and the part the windowed counts visit.
#include <cstddef>
#include <cstdint>

namespace cbostm {

struct PixelWindow {
  // Columns [u0, u1) and rows [v0, v1): half-open, so u0 == u1 is empty.
  std::uint32_t u0 = 0, v0 = 0, u1 = 0, v1 = 0;

  // Every pixel of a width x height image.
  [[nodiscard]] static PixelWindow whole(std::uint32_t width, std::uint32_t height) { return {0, 0, width, height}; }

  [[nodiscard]] bool empty() const { return u1 <= u0 || v1 <= v0; }
  [[nodiscard]] std::size_t pixels() const {
    return empty() ? 0 : static_cast<std::size_t>(u1 - u0) * static_cast<std::size_t>(v1 - v0);
  }
  friend bool operator==(const PixelWindow&, const PixelWindow&) = default;
};

}  // namespace cbostm
