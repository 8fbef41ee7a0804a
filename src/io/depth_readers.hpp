#pragma once
// The per-format depth image readers behind cbostm::read_depth_image. Each takes the whole file's
// bytes (non-empty) and throws cbostm::Error whose message starts with `name`.
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace cbostm::io {

[[nodiscard]] DepthImage read_png_depth(std::string_view bytes, const std::string& name, const ReadLimits& limits);
[[nodiscard]] DepthImage read_tiff_depth(std::string_view bytes, const std::string& name, const ReadLimits& limits);
[[nodiscard]] DepthImage read_pgm_depth(std::string_view bytes, const std::string& name, const ReadLimits& limits);

// An image of width x height pixels of `bytes_per_pixel`, checked against the limits (and for a
// zero size) before its pixels are allocated; returns the pixel bytes (row_step x height).
[[nodiscard]] std::uint64_t checked_image_bytes(const std::string& name, std::uint64_t width, std::uint64_t height,
                                                std::uint64_t bytes_per_pixel, const ReadLimits& limits);

}  // namespace cbostm::io
