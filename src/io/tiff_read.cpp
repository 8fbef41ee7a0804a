// Depth TIFF through libtiff, from memory (TIFFClientOpenExt over the bytes). libtiff's errors and
// warnings go to handlers of this one handle (TIFFOpenOptions, libtiff >= 4.5) that keep the first
// error for our message and print nothing; its own allocations are held to max_data_bytes.
#include <cbostm/core/error.hpp>

#include "io/depth_readers.hpp"
#include "io/message_text.hpp"

#include <fmt/core.h>
#include <tiffio.h>

#include <algorithm>
#include <bit>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>

namespace cbostm::io {
namespace {

struct TiffSource {
  const char* data = nullptr;
  toff_t size = 0;
  toff_t offset = 0;
  char message[200] = "";
};

tmsize_t on_read(thandle_t h, void* out, tmsize_t n) {
  auto* s = static_cast<TiffSource*>(h);
  if (n <= 0 || s->offset >= s->size) return 0;
  const toff_t len = std::min<toff_t>(static_cast<toff_t>(n), s->size - s->offset);
  std::memcpy(out, s->data + s->offset, static_cast<std::size_t>(len));
  s->offset += len;
  return static_cast<tmsize_t>(len);
}

tmsize_t on_write(thandle_t, void*, tmsize_t) { return 0; }

toff_t on_seek(thandle_t h, toff_t offset, int whence) {
  auto* s = static_cast<TiffSource*>(h);
  toff_t base = 0;
  if (whence == SEEK_CUR) base = s->offset;
  if (whence == SEEK_END) base = s->size;
  if (offset > ~toff_t{0} - base) return static_cast<toff_t>(-1);
  s->offset = base + offset;  // beyond the end reads nothing, as for a file
  return s->offset;
}

int on_close(thandle_t) { return 0; }
toff_t on_size(thandle_t h) { return static_cast<TiffSource*>(h)->size; }
int on_map(thandle_t, void**, toff_t*) { return 0; }
void on_unmap(thandle_t, void*, toff_t) {}

int on_error(TIFF*, void* user, const char* module, const char* format, va_list args) {
  auto* s = static_cast<TiffSource*>(user);
  if (s->message[0] == '\0') {
    char text[160];
    std::vsnprintf(text, sizeof text, format, args);
    std::snprintf(s->message, sizeof s->message, "%s%s%s", module != nullptr ? module : "",
                  module != nullptr ? ": " : "", text);
  }
  return 1;  // handled: libtiff's global handler (stderr) is not called
}

int on_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct Options {
  TIFFOpenOptions* p = TIFFOpenOptionsAlloc();
  ~Options() { TIFFOpenOptionsFree(p); }
};

struct TiffClose {
  void operator()(TIFF* t) const { TIFFClose(t); }
};

template <typename T>
T field(TIFF* tif, ttag_t tag, T fallback) {
  T v = fallback;
  if (TIFFGetFieldDefaulted(tif, tag, &v) != 1) return fallback;
  return v;
}

std::string libtiff_says(const TiffSource& s) {
  return s.message[0] != '\0' ? escaped(s.message, kQuotedMax) : std::string("libtiff gave no reason");
}

}  // namespace

DepthImage read_tiff_depth(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  TiffSource src;
  src.data = bytes.data();
  src.size = bytes.size();
  Options options;
  if (options.p == nullptr) throw Error(fmt::format("{}: out of memory while reading", name));
  TIFFOpenOptionsSetErrorHandlerExtR(options.p, on_error, &src);
  TIFFOpenOptionsSetWarningHandlerExtR(options.p, on_warning, &src);
  TIFFOpenOptionsSetMaxSingleMemAlloc(options.p, static_cast<tmsize_t>(limits.max_data_bytes));
  // "m": no memory mapping (our bytes are already in memory); "r": read.
  const std::unique_ptr<TIFF, TiffClose> tif(TIFFClientOpenExt("depth", "rm", &src, on_read, on_write, on_seek,
                                                               on_close, on_size, on_map, on_unmap, options.p));
  if (!tif) throw Error(fmt::format("{}: bad TIFF: {}", name, libtiff_says(src)));
  const auto width = field<std::uint32_t>(tif.get(), TIFFTAG_IMAGEWIDTH, 0);
  const auto height = field<std::uint32_t>(tif.get(), TIFFTAG_IMAGELENGTH, 0);
  const auto bits = field<std::uint16_t>(tif.get(), TIFFTAG_BITSPERSAMPLE, 1);
  const auto samples = field<std::uint16_t>(tif.get(), TIFFTAG_SAMPLESPERPIXEL, 1);
  const auto format = field<std::uint16_t>(tif.get(), TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
  if (samples != 1) {
    throw Error(fmt::format("{}: TIFF with {} samples per pixel is not a depth image (expected 1)", name, samples));
  }
  DepthPixel pixel = DepthPixel::u16;
  if (bits == 16 && format == SAMPLEFORMAT_UINT) {
    pixel = DepthPixel::u16;
  } else if (bits == 32 && format == SAMPLEFORMAT_IEEEFP) {
    pixel = DepthPixel::f32;
  } else {
    const char* kind = format == SAMPLEFORMAT_IEEEFP ? "float" : format == SAMPLEFORMAT_INT ? "signed" : "unsigned";
    throw Error(fmt::format("{}: {}-bit {} TIFF is not a depth image (expected 16-bit unsigned or 32-bit float)",
                            name, bits, kind));
  }
  if (TIFFIsTiled(tif.get()) != 0) throw Error(fmt::format("{}: tiled TIFF is not supported (use strips)", name));
  const std::uint64_t bytes_per_pixel = bits / 8;
  const std::uint64_t total = checked_image_bytes(name, width, height, bytes_per_pixel, limits);
  DepthImage image;
  image.width = width;
  image.height = height;
  image.row_step = static_cast<std::size_t>(width * bytes_per_pixel);
  image.pixel = pixel;
  image.big_endian = false;
  if (static_cast<std::uint64_t>(TIFFScanlineSize64(tif.get())) != image.row_step) {
    throw Error(fmt::format("{}: bad TIFF: scanline size disagrees with the image width", name));
  }
  image.data.resize(static_cast<std::size_t>(total));
  for (std::uint32_t r = 0; r < height; ++r) {
    if (TIFFReadScanline(tif.get(), image.data.data() + std::size_t{r} * image.row_step, r, 0) != 1) {
      throw Error(fmt::format("{}: bad TIFF: row {} of {}: {}", name, r, height, libtiff_says(src)));
    }
  }
  // libtiff hands samples over in host order; only a big-endian host would see them big-endian.
  image.big_endian = (std::endian::native == std::endian::big);
  return image;
}

}  // namespace cbostm::io
