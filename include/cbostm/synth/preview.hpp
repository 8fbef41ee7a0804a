#pragma once
// Depth images a person can look at: an organised frame as a colour-mapped PNG (turbo colour map,
// blue = near_m, dark red = far_m, black = no return).
#include <cbostm/core/frame.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace cbostm::synth {

// PNG bytes of the frame's depth (optical z). A negative near_m stretches the colours over the
// frame's own depths (1st to 99th percentile). Throws cbostm::Error for an unorganised frame.
[[nodiscard]] std::string depth_png(const Frame& frame, double near_m = 0.5, double far_m = 6.0);
// Writes depth_png atomically.
void write_depth_png(const std::filesystem::path& path, const Frame& frame, double near_m = 0.5, double far_m = 6.0);

}  // namespace cbostm::synth
