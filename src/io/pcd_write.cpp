// write_pcd: x y z float32 in any of the three PCD encodings, VIEWPOINT = W_T_S, written
// through write_file_atomically so the file appears whole or not at all.
#include <cbostm/atomic_file.hpp>
#include <cbostm/error.hpp>
#include <cbostm/io.hpp>

#include <fmt/core.h>
#include <fmt/format.h>
#include <pcl/io/lzf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>

namespace cbostm {
namespace {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points must be packed x y z floats");

std::string header(const Frame& frame, PcdEncoding encoding) {
  const Eigen::Quaterniond q(frame.W_T_S.linear());
  const Eigen::Vector3d t = frame.W_T_S.translation();
  const char* data = encoding == PcdEncoding::ascii    ? "ascii"
                     : encoding == PcdEncoding::binary ? "binary"
                                                       : "binary_compressed";
  return fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z\n"
      "SIZE 4 4 4\n"
      "TYPE F F F\n"
      "COUNT 1 1 1\n"
      "WIDTH {}\n"
      "HEIGHT {}\n"
      "VIEWPOINT {} {} {} {} {} {} {}\n"
      "POINTS {}\n"
      "DATA {}\n",
      frame.width, frame.height, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(), frame.points.size(), data);
}

void append_ascii(std::string& out, const Frame& frame) {
  out.reserve(out.size() + frame.points.size() * 36);
  auto it = std::back_inserter(out);
  for (const auto& p : frame.points) {
    // Shortest text that reads back to the same float; every NaN is written as plain "nan",
    // the one spelling PCL's ascii reader checks for.
    for (int a = 0; a < 3; ++a) {
      if (std::isnan(p[a])) {
        out += "nan";
      } else {
        fmt::format_to(it, "{}", p[a]);
      }
      out += a == 2 ? '\n' : ' ';
    }
  }
}

void append_compressed(std::string& out, const Frame& frame, const std::string& name) {
  // binary_compressed stores the fields one after another (all x, all y, all z), LZF-compressed,
  // behind two uint32: compressed size and uncompressed size.
  const std::size_t n = frame.points.size();
  const std::size_t raw_size = n * 3 * sizeof(float);
  if (raw_size > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw Error(fmt::format("{}: cannot write: {} points are too many for binary_compressed", name, n));
  }
  std::uint32_t sizes[2] = {0, static_cast<std::uint32_t>(raw_size)};
  if (n == 0) {
    out.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
    return;
  }
  std::vector<float> planar(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    planar[i] = frame.points[i].x();
    planar[n + i] = frame.points[i].y();
    planar[2 * n + i] = frame.points[i].z();
  }
  // LZF grows incompressible input by at most about 3 %.
  const std::size_t cap = raw_size + raw_size / 16 + 64;
  const std::size_t start = out.size();
  out.resize(start + 8 + cap);
  sizes[0] = pcl::lzfCompress(planar.data(), static_cast<unsigned>(raw_size), out.data() + start + 8,
                              static_cast<unsigned>(cap));
  if (sizes[0] == 0) throw Error(fmt::format("{}: cannot write: LZF compression failed", name));
  std::memcpy(out.data() + start, sizes, sizeof sizes);
  out.resize(start + 8 + sizes[0]);
}

void check_frame(const Frame& frame, const std::string& name) {
  const std::uint64_t wh = std::uint64_t{frame.width} * frame.height;
  if (wh != frame.points.size()) {
    throw Error(fmt::format("{}: cannot write: frame has {} points but width x height = {} x {} = {}", name,
                            frame.points.size(), frame.width, frame.height, wh));
  }
  const Eigen::Matrix3d R = frame.W_T_S.linear();
  const bool rigid = R.allFinite() && frame.W_T_S.translation().allFinite() &&
                     (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
                     R.determinant() > 0.0;
  if (!rigid) throw Error(fmt::format("{}: cannot write: W_T_S is not a finite rigid transform", name));
}

}  // namespace

void write_pcd(const std::filesystem::path& path, const Frame& frame, PcdEncoding encoding) {
  const std::string name = path.string();
  check_frame(frame, name);
  std::string out = header(frame, encoding);
  switch (encoding) {
    case PcdEncoding::ascii:
      append_ascii(out, frame);
      break;
    case PcdEncoding::binary:
      out.append(reinterpret_cast<const char*>(frame.points.data()), frame.points.size() * sizeof(Eigen::Vector3f));
      break;
    case PcdEncoding::binary_compressed:
      append_compressed(out, frame, name);
      break;
  }
  write_file_atomically(path, out);
}

}  // namespace cbostm
