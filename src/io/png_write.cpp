// write_depth_png: a u16 depth image as 16-bit greyscale PNG, encoded in memory by libpng and
// then written atomically. As in the reader, libpng leaves by longjmp on error, so the encoding
// function holds no object with a destructor.
#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>

#include "util/atomic_file.hpp"

#include <fmt/core.h>
#include <png.h>

#include <cstdio>
#include <string>
#include <vector>

namespace cbostm {
namespace {

struct WriteContext {
  std::string* out = nullptr;
  char message[200] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<WriteContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->message, sizeof ctx->message, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void on_write(png_structp png, png_bytep data, png_size_t n) {
  auto* ctx = static_cast<WriteContext*>(png_get_io_ptr(png));
  ctx->out->append(reinterpret_cast<const char*>(data), n);  // bad_alloc here would cross C frames; images are small
}

void on_flush(png_structp) {}

bool encode(png_structp png, png_infop info, const DepthImageView& image, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, image.width, image.height, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (!image.big_endian) png_set_swap(png);  // PNG stores big-endian
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

void write_depth_png(const std::filesystem::path& path, const DepthImageView& image) {
  if (image.pixel != DepthPixel::u16 || image.data == nullptr || image.width == 0 || image.height == 0 ||
      image.row_step < std::size_t{image.width} * 2) {
    throw Error(fmt::format("{}: write_depth_png needs a non-empty u16 image", path.string()));
  }
  std::string out;
  WriteContext ctx;
  ctx.out = &out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  std::vector<png_bytep> rows(image.height);
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = const_cast<png_bytep>(image.data + r * image.row_step);
  bool ok = false;
  if (info != nullptr) {
    png_set_write_fn(png, &ctx, on_write, on_flush);
    ok = encode(png, info, image, rows.data());
  }
  png_destroy_write_struct(&png, &info);
  if (!ok) throw Error(fmt::format("{}: cannot encode PNG: {}", path.string(), ctx.message));
  write_file_atomically(path, out);
}

}  // namespace cbostm
