#pragma once
// One fixed colour for each depth, so that the same wall has the same colour in every picture of a
// dataset: Google's turbo colour map from `near_m` (dark blue) to `far_m` (dark red), depths outside
// clamped to the ends, and "no return" (NaN: glass, black, out of range) in a neutral grey that no
// depth is given.
#include <array>
#include <cstdint>

namespace cbostm::viz {

using Rgb = std::array<std::uint8_t, 3>;

// The default spans the working range of an Astra / Kinect class camera (0.6-8 m).
struct DepthColourScale {
  double near_m = 0.5;
  double far_m = 8.0;
  void validate() const;  // throws cbostm::Error unless 0 <= near < far, both finite
};

inline constexpr Rgb kNoReturnColour = {176, 176, 176};

// Turbo at t in [0, 1] (clamped); a polynomial fit (Mikhailov 2019), never grey.
[[nodiscard]] Rgb turbo(double t);
// The colour of optical depth z [m]; kNoReturnColour for a non-finite z.
[[nodiscard]] Rgb depth_colour(float z, const DepthColourScale& scale);

}  // namespace cbostm::viz
