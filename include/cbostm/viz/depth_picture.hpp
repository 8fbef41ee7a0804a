#pragma once
// A depth image a person can look at: an organised frame coloured by optical depth on one fixed,
// documented scale (depth_colour.hpp), with a colour bar under it that names the metres and the
// "no return" colour. PNG or SVG, chosen by the file's extension.
#include <cbostm/core/frame.hpp>
#include <cbostm/viz/depth_colour.hpp>

#include <filesystem>
#include <string>

namespace cbostm::viz {

struct DepthPictureOptions {
  DepthColourScale scale;
  bool colour_bar = true;
  std::string caption;  // drawn above the colour bar's labels when not empty (e.g. the frame's name)
};

enum class PictureFormat { png, svg };
// From the extension (.png or .svg, any case); throws cbostm::Error naming the path otherwise.
[[nodiscard]] PictureFormat picture_format(const std::filesystem::path& path);

// The picture's bytes. Throws cbostm::Error for an unorganised frame or a bad scale.
[[nodiscard]] std::string depth_picture(const Frame& frame, const DepthPictureOptions& options = {},
                                        PictureFormat format = PictureFormat::png);
// Writes it atomically, in the format of the path's extension.
void write_depth_picture(const std::filesystem::path& path, const Frame& frame, const DepthPictureOptions& options = {});

}  // namespace cbostm::viz
