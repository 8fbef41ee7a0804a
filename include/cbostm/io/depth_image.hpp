#pragma once
// Depth images (16-bit PNG, 16-bit or float TIFF, PGM P5) and their conversion, with pinhole
// intrinsics and a depth scale, into the organised frame the rest of the library reads.
#include <cbostm/core/frame.hpp>
#include <cbostm/core/pinhole.hpp>
#include <cbostm/io/frame_io.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm {

enum class DepthPixel { u16, f32 };

struct DepthImageView {               // a depth image in memory, not owned
  const std::uint8_t* data = nullptr;
  std::uint32_t width = 0, height = 0;
  std::size_t row_step = 0;           // bytes per row
  DepthPixel pixel = DepthPixel::u16;
  bool big_endian = false;
};

// Organised frame (height rows of width points, in the sensor frame S: x right, y down, z forward,
// metres): z = d * depth_scale, x = (u - cx) z / fx, y = (v - cy) z / fy. d == 0, NaN, Inf -> NaN point.
// Throws cbostm::Error (naming `source`) when the image size disagrees with K's width/height, or K is invalid.
Frame depth_to_frame(const DepthImageView& image, const PinholeIntrinsics& K, double depth_scale, std::string source);

// A depth image read from a file: its pixels as the file stores them (PNG and PGM big-endian,
// TIFF in host order), owned.
struct DepthImage {
  std::vector<std::uint8_t> data;
  std::uint32_t width = 0, height = 0;
  std::size_t row_step = 0;
  DepthPixel pixel = DepthPixel::u16;
  bool big_endian = false;

  [[nodiscard]] DepthImageView view() const { return {data.data(), width, height, row_step, pixel, big_endian}; }
};

// True for the extensions read_depth_image reads: .png, .tif, .tiff, .pgm (any case).
[[nodiscard]] bool is_depth_image_path(const std::filesystem::path& path);

// Reads a single-channel depth image: PNG grey 16-bit, TIFF 16-bit unsigned or 32-bit float
// (one sample per pixel), PGM P5 8- or 16-bit. Throws cbostm::Error naming the file and what is
// wrong for anything else (colour, 8-bit PNG, truncated, beyond `limits`: width x height must stay
// within max_points and the pixels within max_data_bytes, checked before the pixels are allocated).
[[nodiscard]] DepthImage read_depth_image(const std::filesystem::path& path, const ReadLimits& limits = {});
// The same from bytes in memory; `name`'s extension picks the reader and names the input in messages.
[[nodiscard]] DepthImage read_depth_image_from_bytes(std::string_view bytes, const std::filesystem::path& name,
                                                     const ReadLimits& limits = {});

// Writes a u16 image as a 16-bit greyscale PNG (atomic: complete or not at all).
void write_depth_png(const std::filesystem::path& path, const DepthImageView& image);

}  // namespace cbostm
