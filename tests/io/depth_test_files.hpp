#pragma once
// Depth image files made in code for the reader tests: minimal TIFF and PGM writers, and PNG
// surgery (a chunk's fields changed with its CRC fixed, so that only the field is wrong).
#include <cstdint>
#include <string>
#include <vector>

namespace cbostm::test {

// An uncompressed single-strip little-endian TIFF; `pixels` holds width*height samples of
// bits/8 bytes each, host order (little-endian hosts only, as the tests run).
std::string tiny_tiff(std::uint32_t width, std::uint32_t height, std::uint16_t bits, std::uint16_t sample_format,
                      const std::string& pixels, std::uint16_t samples_per_pixel = 1);

// "P5\n# comment\nW H\nMAXVAL\n" then `raster` as given.
std::string tiny_pgm(std::uint32_t width, std::uint32_t height, std::uint32_t maxval, const std::string& raster);

// `png` with its IHDR's width, height, bit depth and colour type replaced (CRC recomputed).
std::string with_ihdr(std::string png, std::uint32_t width, std::uint32_t height, std::uint8_t bit_depth,
                      std::uint8_t colour_type);

// Host-order u16 samples as bytes.
std::string u16_bytes(const std::vector<std::uint16_t>& v);

}  // namespace cbostm::test
