// read_frame: checks that the path is a readable file, then hands it to the reader for its
// extension. Every failure leaves as cbostm::Error naming the file (escaped, so that a newline or
// stray bytes in the name cannot break the one-line message).
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io/input_bytes.hpp"
#include "io/input_file.hpp"
#include "io/message_text.hpp"
#include "io/readers.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <new>
#include <string>

namespace cbostm {
namespace {

enum class Format { pcd, ply };

Format format_of(const std::filesystem::path& path, const std::string& name) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pcd") return Format::pcd;
  if (ext == ".ply") return Format::ply;
  if (is_depth_image_path(path)) {
    throw Error(fmt::format("{}: a depth image needs pinhole intrinsics to become a frame (read_depth_frame; "
                            "cboscan --intrinsics FILE)", name));
  }
  throw Error(fmt::format("{}: unknown extension {} (expected .pcd or .ply)", name,
                          io::quote_value(path.extension().string())));
}

// Runs the reader, turning whatever else escapes it into a cbostm::Error naming the input.
Frame read_input(io::InputBytes& in, Format format, const std::string& source, const ReadLimits& limits) {
  try {
    return format == Format::pcd ? io::read_pcd(in, source, limits) : io::read_ply(in, source, limits);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(fmt::format("{}: out of memory while reading", in.name()));
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: {}", in.name(), io::escaped(e.what(), io::kQuotedMax)));
  }
}

}  // namespace

Frame read_frame(const std::filesystem::path& path) { return read_frame(path, ReadLimits::from_environment()); }

Frame read_frame(const std::filesystem::path& path, const ReadLimits& limits) {
  const std::string name = io::display_name(path.string());
  const std::uintmax_t size = io::readable_file_size(path, name, "a .pcd or .ply file");
  const Format format = format_of(path, name);
  io::require_not_empty(size, name);
  io::InputBytes in(path, size, name);
  return read_input(in, format, path.string(), limits);
}

Frame read_frame_from_bytes(std::string_view bytes, const std::filesystem::path& name, const ReadLimits& limits) {
  const std::string shown = io::display_name(name.string());
  const Format format = format_of(name, shown);
  if (bytes.empty()) throw Error(fmt::format("{}: empty input (0 bytes)", shown));
  io::InputBytes in(bytes, shown);
  return read_input(in, format, name.string(), limits);
}

}  // namespace cbostm
