#pragma once
// The key under a depth picture: the colour scale with its metres, and the "no return" colour.
#include "viz/canvas.hpp"

namespace cbostm::viz::detail {

inline constexpr int kColourBarHeight = 40;
inline constexpr int kColourBarMinWidth = 320;  // narrower pictures are widened to fit their key

// Draws the key in the band [y, y + kColourBarHeight) of the canvas's width.
void draw_colour_bar(Canvas& canvas, double y, const DepthColourScale& scale);

}  // namespace cbostm::viz::detail
