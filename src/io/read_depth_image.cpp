// read_depth_image: checks the path, reads the whole (compressed) file into memory within the
// limits, and hands it to the reader for its extension. As read_frame, every failure leaves as a
// cbostm::Error naming the file.
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>

#include "io/depth_readers.hpp"
#include "io/input_bytes.hpp"
#include "io/input_file.hpp"
#include "io/message_text.hpp"
#include "io/read_limits.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <new>
#include <string>

namespace cbostm {
namespace {

enum class ImageFormat { none, png, tiff, pgm };

ImageFormat image_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return ImageFormat::png;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::tiff;
  if (ext == ".pgm") return ImageFormat::pgm;
  return ImageFormat::none;
}

DepthImage decode(std::string_view bytes, const std::filesystem::path& path, const std::string& name,
                  const ReadLimits& limits) {
  const ImageFormat format = image_format_of(path);
  try {
    switch (format) {
      case ImageFormat::png: return io::read_png_depth(bytes, name, limits);
      case ImageFormat::tiff: return io::read_tiff_depth(bytes, name, limits);
      case ImageFormat::pgm: return io::read_pgm_depth(bytes, name, limits);
      case ImageFormat::none: break;
    }
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(fmt::format("{}: out of memory while reading", name));
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: {}", name, io::escaped(e.what(), io::kQuotedMax)));
  }
  throw Error(fmt::format("{}: unknown extension {} (expected a depth image: .png, .tif, .tiff or .pgm)", name,
                          io::quote_value(path.extension().string())));
}

}  // namespace

bool is_depth_image_path(const std::filesystem::path& path) { return image_format_of(path) != ImageFormat::none; }

DepthImage read_depth_image(const std::filesystem::path& path, const ReadLimits& limits) {
  const std::string name = io::display_name(path.string());
  const std::uintmax_t size = io::readable_file_size(path, name, "a depth image");
  if (!is_depth_image_path(path)) (void)decode({}, path, name, limits);  // throws: unknown extension
  io::require_not_empty(size, name);
  // A compressed image is never larger than its pixels plus its header chunks.
  const std::uint64_t most = limits.max_data_bytes + limits.max_header_bytes;
  if (size > most) {
    throw Error(fmt::format("{}: file of {} bytes is {}", name, size, io::beyond_limit(io::Limit::data_bytes, most)));
  }
  io::InputBytes in(path, size, name);
  const std::string_view view = in.view(0, static_cast<std::size_t>(size));
  if (view.size() != size) throw Error(fmt::format("{}: cannot read: the file shrank while being read", name));
  return decode(view, path, name, limits);
}

DepthImage read_depth_image_from_bytes(std::string_view bytes, const std::filesystem::path& name,
                                       const ReadLimits& limits) {
  const std::string shown = io::display_name(name.string());
  if (bytes.empty() && is_depth_image_path(name)) throw Error(fmt::format("{}: empty input (0 bytes)", shown));
  return decode(bytes, name, shown, limits);
}

}  // namespace cbostm
