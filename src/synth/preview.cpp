#include <cbostm/synth/preview.hpp>

#include "util/atomic_file.hpp"
#include <cbostm/core/error.hpp>

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace cbostm::synth {
namespace {

// Polynomial fit of Google's turbo colour map (Mikhailov 2019), t in [0, 1].
std::array<std::uint8_t, 3> turbo(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = 0.13572138 + t * (4.61539260 + t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g = 0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b = 0.10667330 + t * (12.64194608 + t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
  return {byte(r), byte(g), byte(b)};
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<char>((v >> s) & 0xff));
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  put_u32(out, static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()),
                                                static_cast<uInt>(body.size()))));
}

}  // namespace

std::string depth_png(const Frame& frame, double near_m, double far_m) {
  if (!frame.organised() || frame.points.size() != static_cast<std::size_t>(frame.width) * frame.height)
    throw Error(fmt::format("{}: a depth image needs an organised frame", frame.source));
  if (near_m < 0.0) {  // stretch over the image's own depths, ignoring the extreme 1 % on each side
    std::vector<float> z;
    for (const auto& p : frame.points)
      if (std::isfinite(p.z())) z.push_back(p.z());
    near_m = 0.5;
    far_m = 6.0;
    if (z.size() > 100) {
      std::sort(z.begin(), z.end());
      near_m = z[z.size() / 100];
      far_m = std::max(near_m + 0.1, static_cast<double>(z[z.size() - 1 - z.size() / 100]));
    }
  }
  if (!(far_m > near_m)) throw Error(fmt::format("depth image: far {} must exceed near {}", far_m, near_m));
  // Raw scanlines, each led by filter byte 0 (none).
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(frame.height) * (1 + 3 * frame.width));
  for (std::uint32_t v = 0; v < frame.height; ++v) {
    raw.push_back(0);
    for (std::uint32_t u = 0; u < frame.width; ++u) {
      const float z = frame.points[static_cast<std::size_t>(v) * frame.width + u].z();
      const auto c = std::isfinite(z) ? turbo((z - near_m) / (far_m - near_m)) : std::array<std::uint8_t, 3>{0, 0, 0};
      raw.insert(raw.end(), c.begin(), c.end());
    }
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw Error("depth image: zlib compression failed");
  packed.resize(size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  put_u32(header, frame.width);
  put_u32(header, frame.height);
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, no filter, no interlace
  chunk(png, "IHDR", header);
  chunk(png, "IDAT", packed);
  chunk(png, "IEND", "");
  return png;
}

void write_depth_png(const std::filesystem::path& path, const Frame& frame, double near_m, double far_m) {
  write_file_atomically(path, depth_png(frame, near_m, far_m));
}

}  // namespace cbostm::synth
