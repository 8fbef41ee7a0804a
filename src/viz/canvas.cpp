#include "viz/canvas.hpp"

#include <cbostm/core/error.hpp>

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/core.h>

#include <algorithm>
#include <string>

namespace cbostm::viz::detail {
namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void set_colour(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0); }

}  // namespace

Canvas::Canvas(int width, int height, PictureFormat format) : width_(width), height_(height), format_(format) {
  // 16384 px is cairo's own limit for an image surface.
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw Error(fmt::format("picture: {} x {} px is not a size that can be drawn (1..16384 each)", width, height));
  surface_ = format == PictureFormat::png ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)
                                          : cairo_svg_surface_create_for_stream(append_bytes, &svg_, width, height);
  cr_ = cairo_create(surface_);
  check("cannot create the drawing surface");
  fill_rect(0, 0, width, height, {255, 255, 255});
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::check(const char* what) const {
  const cairo_status_t s = cairo_surface_status(surface_);
  const cairo_status_t c = cr_ ? cairo_status(cr_) : CAIRO_STATUS_SUCCESS;
  if (s != CAIRO_STATUS_SUCCESS || c != CAIRO_STATUS_SUCCESS)
    throw Error(fmt::format("picture: {}: {}", what, cairo_status_to_string(s != CAIRO_STATUS_SUCCESS ? s : c)));
}

void Canvas::fill_rect(double x, double y, double w, double h, Rgb colour) {
  set_colour(cr_, colour);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_fill(cr_);
}

void Canvas::stroke_rect(double x, double y, double w, double h, Rgb colour, double line_width) {
  set_colour(cr_, colour);
  cairo_set_line_width(cr_, line_width);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_stroke(cr_);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb colour, double line_width) {
  set_colour(cr_, colour);
  cairo_set_line_width(cr_, line_width);
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  cairo_stroke(cr_);
}

void Canvas::polygon(const std::vector<double>& xy, Rgb colour, double line_width) {
  if (xy.size() < 4) return;
  set_colour(cr_, colour);
  cairo_set_line_width(cr_, line_width);
  cairo_move_to(cr_, xy[0], xy[1]);
  for (std::size_t i = 2; i + 1 < xy.size(); i += 2) cairo_line_to(cr_, xy[i], xy[i + 1]);
  cairo_close_path(cr_);
  cairo_stroke(cr_);
}

double Canvas::text_width(std::string_view s, double size, bool bold) {
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  const std::string text(s);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, text.c_str(), &e);
  return e.x_advance;
}

void Canvas::text(double x, double y, std::string_view s, double size, Rgb colour, Align align, bool bold) {
  const double w = text_width(s, size, bold);  // also selects the font
  if (align == Align::centre) x -= w / 2;
  if (align == Align::right) x -= w;
  set_colour(cr_, colour);
  cairo_move_to(cr_, x, y);
  const std::string text(s);
  cairo_show_text(cr_, text.c_str());
}

void Canvas::pixels(const RgbPixels& p, double x, double y, double scale) {
  if (p.width <= 0 || p.height <= 0) return;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, p.width, p.height);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  if (data) {
    for (int v = 0; v < p.height; ++v) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(v) * stride);
      for (int u = 0; u < p.width; ++u) {
        const Rgb c = p.pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(u)];
        row[u] = (std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | std::uint32_t{c[2]};
      }
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_scale(cr_, scale, scale);
  cairo_set_source_surface(cr_, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);  // cells stay cells
  cairo_paint(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(img);
  check("cannot paint the image");
}

std::string Canvas::finish() {
  check("drawing failed");
  if (format_ == PictureFormat::svg) {
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    check("cannot write the SVG");
    return svg_;
  }
  cairo_surface_flush(surface_);
  std::string png;
  if (cairo_surface_write_to_png_stream(surface_, append_bytes, &png) != CAIRO_STATUS_SUCCESS)
    throw Error("picture: cannot encode the PNG");
  return png;
}

}  // namespace cbostm::viz::detail
