// 16-bit greyscale PNG depth through libpng. libpng reports errors by longjmp, so every libpng
// call that can fail sits in a small function that holds no C++ object with a destructor: the
// jump lands in that function's setjmp, and the handles, row pointers and pixels belong to the
// caller, which frees them as usual.
#include <cbostm/core/error.hpp>

#include "io/depth_readers.hpp"

#include <fmt/core.h>
#include <png.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace cbostm::io {
namespace {

// What libpng's callbacks see: the bytes being read and room for the first error message.
struct PngContext {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t offset = 0;
  char message[200] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->message, sizeof ctx->message, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // a warning does not stop the read; nothing to say

void on_read(png_structp png, png_bytep out, png_size_t n) {
  auto* ctx = static_cast<PngContext*>(png_get_io_ptr(png));
  if (n > ctx->size - ctx->offset) png_error(png, "truncated (the file ends inside a chunk)");
  std::memcpy(out, ctx->data + ctx->offset, n);
  ctx->offset += n;
}

struct Handles {
  png_structp png = nullptr;
  png_infop info = nullptr;
  Handles(const Handles&) = delete;
  Handles& operator=(const Handles&) = delete;
  Handles() = default;
  ~Handles() { png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr); }
};

struct Header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
};

// No object with a destructor below: libpng may leave these by longjmp.
bool read_header(png_structp png, png_infop info, Header& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  h.width = png_get_image_width(png, info);
  h.height = png_get_image_height(png, info);
  h.bit_depth = png_get_bit_depth(png, info);
  h.color_type = png_get_color_type(png, info);
  return true;
}

bool read_rows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  (void)png_set_interlace_handling(png);
  png_read_update_info(png, info);
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

const char* colour_name(int color_type) {
  switch (color_type) {
    case PNG_COLOR_TYPE_GRAY: return "grey";
    case PNG_COLOR_TYPE_GRAY_ALPHA: return "grey+alpha";
    case PNG_COLOR_TYPE_RGB: return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA: return "RGBA";
    case PNG_COLOR_TYPE_PALETTE: return "palette";
    default: return "unknown colour type";
  }
}

}  // namespace

DepthImage read_png_depth(std::string_view bytes, const std::string& name, const ReadLimits& limits) {
  constexpr std::size_t kSignature = 8;
  if (bytes.size() < kSignature || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, kSignature) != 0) {
    throw Error(fmt::format("{}: not a PNG file (bad signature)", name));
  }
  PngContext ctx;
  ctx.data = reinterpret_cast<const unsigned char*>(bytes.data());
  ctx.size = bytes.size();
  Handles h;
  h.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
  if (h.png == nullptr) throw Error(fmt::format("{}: out of memory while reading", name));
  h.info = png_create_info_struct(h.png);
  if (h.info == nullptr) throw Error(fmt::format("{}: out of memory while reading", name));
  png_set_read_fn(h.png, &ctx, on_read);
  // Ancillary chunks (text, ICC profiles) are held to the header limit; pixels are checked below.
  png_set_chunk_malloc_max(h.png, static_cast<png_alloc_size_t>(limits.max_header_bytes));
  png_set_user_limits(h.png, 0x7fffffff, 0x7fffffff);

  Header header;
  if (!read_header(h.png, h.info, header)) throw Error(fmt::format("{}: bad PNG: {}", name, ctx.message));
  if (header.color_type != PNG_COLOR_TYPE_GRAY || header.bit_depth != 16) {
    throw Error(fmt::format("{}: {}-bit {} PNG is not a depth image (expected 16-bit greyscale)", name,
                            header.bit_depth, colour_name(header.color_type)));
  }
  const std::uint64_t total = checked_image_bytes(name, header.width, header.height, 2, limits);
  DepthImage image;
  image.width = header.width;
  image.height = header.height;
  image.row_step = std::size_t{header.width} * 2;
  image.pixel = DepthPixel::u16;
  image.big_endian = true;  // PNG's own byte order, kept: depth_to_frame reads either
  image.data.resize(static_cast<std::size_t>(total));
  std::vector<png_bytep> rows(header.height);
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = image.data.data() + r * image.row_step;
  if (!read_rows(h.png, h.info, rows.data())) throw Error(fmt::format("{}: bad PNG: {}", name, ctx.message));
  return image;
}

}  // namespace cbostm::io
