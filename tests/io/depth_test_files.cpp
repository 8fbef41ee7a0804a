#include "depth_test_files.hpp"

#include <cstring>
#include <stdexcept>

namespace cbostm::test {
namespace {

void put16(std::string& s, std::uint16_t v) { s.append(reinterpret_cast<const char*>(&v), 2); }
void put32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }
void put_be32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (24 - 8 * i)) & 0xff);
}

std::uint32_t crc32(const std::string& bytes, std::size_t from, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = from; i < from + n; ++i) {
    c ^= static_cast<std::uint8_t>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

void entry(std::string& s, std::uint16_t tag, std::uint16_t type, std::uint32_t value) {
  put16(s, tag);
  put16(s, type);
  put32(s, 1);
  if (type == 3) {
    put16(s, static_cast<std::uint16_t>(value));
    put16(s, 0);
  } else {
    put32(s, value);
  }
}

}  // namespace

std::string tiny_tiff(std::uint32_t width, std::uint32_t height, std::uint16_t bits, std::uint16_t sample_format,
                      const std::string& pixels, std::uint16_t samples_per_pixel) {
  constexpr std::uint16_t kShort = 3, kLong = 4;
  constexpr std::uint16_t kEntries = 10;
  const std::uint32_t ifd = 8;
  const std::uint32_t data = ifd + 2 + kEntries * 12 + 4;
  std::string s = "II";
  put16(s, 42);
  put32(s, ifd);
  put16(s, kEntries);
  entry(s, 256, kLong, width);
  entry(s, 257, kLong, height);
  entry(s, 258, kShort, bits);
  entry(s, 259, kShort, 1);  // no compression
  entry(s, 262, kShort, 1);  // BlackIsZero
  entry(s, 273, kLong, data);
  entry(s, 277, kShort, samples_per_pixel);
  entry(s, 278, kLong, height);
  entry(s, 279, kLong, static_cast<std::uint32_t>(pixels.size()));
  entry(s, 339, kShort, sample_format);
  put32(s, 0);  // no next IFD
  return s + pixels;
}

std::string tiny_pgm(std::uint32_t width, std::uint32_t height, std::uint32_t maxval, const std::string& raster) {
  return "P5\n# made by a test\n" + std::to_string(width) + " " + std::to_string(height) + "\n" +
         std::to_string(maxval) + "\n" + raster;
}

std::string with_ihdr(std::string png, std::uint32_t width, std::uint32_t height, std::uint8_t bit_depth,
                      std::uint8_t colour_type) {
  // Signature (8), then IHDR: length (4) "IHDR" (4) width height depth colour ... CRC.
  if (png.size() < 33 || png.compare(12, 4, "IHDR") != 0) throw std::runtime_error("not a PNG with IHDR first");
  put_be32(png, 16, width);
  put_be32(png, 20, height);
  png[24] = static_cast<char>(bit_depth);
  png[25] = static_cast<char>(colour_type);
  put_be32(png, 29, crc32(png, 12, 17));
  return png;
}

std::string u16_bytes(const std::vector<std::uint16_t>& v) {
  std::string s(v.size() * 2, '\0');
  std::memcpy(s.data(), v.data(), s.size());
  return s;
}

}  // namespace cbostm::test
