#pragma once
// A drawing surface for the pictures, PNG or SVG from the same drawing calls, over cairo (kept
// private to the viz component: no cairo type leaves this header's users in src/viz/).
#include <cbostm/viz/depth_colour.hpp>
#include <cbostm/viz/depth_picture.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace cbostm::viz::detail {

// Pixels to paint as one block (row-major, width * height).
struct RgbPixels {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;
};

enum class Align { left, centre, right };

class Canvas {
 public:
  Canvas(int width, int height, PictureFormat format);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

  void fill_rect(double x, double y, double w, double h, Rgb colour);
  void stroke_rect(double x, double y, double w, double h, Rgb colour, double line_width = 1.0);
  void line(double x0, double y0, double x1, double y1, Rgb colour, double line_width = 1.0);
  // A closed polygon through the points (x0, y0, x1, y1, ...), stroked.
  void polygon(const std::vector<double>& xy, Rgb colour, double line_width = 1.0);
  // Text with its baseline at y, in DejaVu Sans (fonts-dejavu-core) of `size` px.
  void text(double x, double y, std::string_view s, double size, Rgb colour, Align align = Align::left, bool bold = false);
  [[nodiscard]] double text_width(std::string_view s, double size, bool bold = false);
  // Paints the pixels with their top-left corner at (x, y), each `scale` px square, unsmoothed.
  void pixels(const RgbPixels& p, double x, double y, double scale = 1.0);

  // The finished picture's bytes; the canvas cannot be drawn on after.
  [[nodiscard]] std::string finish();

 private:
  void check(const char* what) const;
  int width_, height_;
  PictureFormat format_;
  std::string svg_;  // what the SVG surface has written so far
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace cbostm::viz::detail
