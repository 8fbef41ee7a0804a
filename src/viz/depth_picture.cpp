#include <cbostm/viz/depth_picture.hpp>

#include "util/atomic_file.hpp"
#include "viz/canvas.hpp"
#include "viz/colour_bar.hpp"
#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

namespace cbostm::viz {

PictureFormat picture_format(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return PictureFormat::png;
  if (ext == ".svg") return PictureFormat::svg;
  throw Error(fmt::format("{}: a picture is written as .png or .svg, not '{}'", path.string(), ext));
}

std::string depth_picture(const Frame& frame, const DepthPictureOptions& o, PictureFormat format) {
  if (!frame.organised() || frame.points.size() != static_cast<std::size_t>(frame.width) * frame.height)
    throw Error(fmt::format("{}: a depth picture needs an organised frame", frame.source));
  o.scale.validate();
  const int w = static_cast<int>(frame.width), h = static_cast<int>(frame.height);
  const int caption_h = o.caption.empty() ? 0 : 18;
  const int key_h = o.colour_bar ? detail::kColourBarHeight : 0;
  const int canvas_w = o.colour_bar ? std::max(w, detail::kColourBarMinWidth) : w;
  detail::Canvas canvas(canvas_w, h + caption_h + key_h, format);

  detail::RgbPixels image;
  image.width = w;
  image.height = h;
  image.pixels.reserve(frame.points.size());
  for (const auto& p : frame.points) image.pixels.push_back(depth_colour(p.z(), o.scale));
  canvas.pixels(image, (canvas_w - w) / 2, 0);
  if (!o.caption.empty()) canvas.text(12, h + 14, o.caption, 12, {40, 40, 40});
  if (o.colour_bar) detail::draw_colour_bar(canvas, h + caption_h, o.scale);
  return canvas.finish();
}

void write_depth_picture(const std::filesystem::path& path, const Frame& frame, const DepthPictureOptions& options) {
  write_file_atomically(path, depth_picture(frame, options, picture_format(path)));
}

}  // namespace cbostm::viz
