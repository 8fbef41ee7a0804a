// write_pcd: x y z (and normal_x normal_y normal_z when the frame has normals) float32 in any
// of the three PCD encodings, VIEWPOINT = W_T_S, written through write_file_atomically so the
// file appears whole or not at all.
#include "util/atomic_file.hpp"
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include <fmt/core.h>
#include <fmt/format.h>
#include <pcl/io/lzf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace cbostm {
namespace {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points must be packed x y z floats");

std::string header(const Frame& frame, PcdEncoding encoding) {
  const bool normals = !frame.normals.empty();
  const Eigen::Quaterniond q(frame.W_T_S.linear());
  const Eigen::Vector3d t = frame.W_T_S.translation();
  const char* data = encoding == PcdEncoding::ascii    ? "ascii"
                     : encoding == PcdEncoding::binary ? "binary"
                                                       : "binary_compressed";
  return fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z{}\n"
      "SIZE 4 4 4{}\n"
      "TYPE F F F{}\n"
      "COUNT 1 1 1{}\n"
      "WIDTH {}\n"
      "HEIGHT {}\n"
      "VIEWPOINT {} {} {} {} {} {} {}\n"
      "POINTS {}\n"
      "DATA {}\n",
      normals ? " normal_x normal_y normal_z" : "", normals ? " 4 4 4" : "", normals ? " F F F" : "",
      normals ? " 1 1 1" : "", frame.width, frame.height, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(),
      frame.points.size(), data);
}

void append_ascii(std::string& out, const Frame& frame) {
  const bool normals = !frame.normals.empty();
  out.reserve(out.size() + frame.points.size() * (normals ? 72 : 36));
  auto it = std::back_inserter(out);
  // Shortest text that reads back to the same float; every NaN is written as plain "nan", the
  // one spelling PCL's ascii reader checks for.
  const auto value = [&](float v) {
    if (std::isnan(v)) {
      out += "nan";
    } else {
      fmt::format_to(it, "{}", v);
    }
  };
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      value(frame.points[i][a]);
      out += a == 2 && !normals ? '\n' : ' ';
    }
    if (!normals) continue;
    for (int a = 0; a < 3; ++a) {
      value(frame.normals[i][a]);
      out += a == 2 ? '\n' : ' ';
    }
  }
}

// binary: each point's fields one after another (x y z, then normal_x normal_y normal_z).
void append_binary(std::string& out, const Frame& frame) {
  if (frame.normals.empty()) {
    out.append(reinterpret_cast<const char*>(frame.points.data()), frame.points.size() * sizeof(Eigen::Vector3f));
    return;
  }
  const std::size_t start = out.size();
  out.resize(start + frame.points.size() * 2 * sizeof(Eigen::Vector3f));
  char* dst = out.data() + start;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    std::memcpy(dst, frame.points[i].data(), sizeof(Eigen::Vector3f));
    std::memcpy(dst + sizeof(Eigen::Vector3f), frame.normals[i].data(), sizeof(Eigen::Vector3f));
    dst += 2 * sizeof(Eigen::Vector3f);
  }
}

void append_compressed(std::string& out, const Frame& frame, const std::string& name) {
  // binary_compressed stores the fields one after another (all x, all y, all z, then all
  // normal_x, ...), LZF-compressed, behind two uint32: compressed size and uncompressed size.
  const std::size_t n = frame.points.size();
  const std::size_t columns = frame.normals.empty() ? 3 : 6;
  const std::size_t raw_size = n * columns * sizeof(float);
  if (raw_size > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw Error(fmt::format("{}: cannot write: {} points are too many for binary_compressed", name, n));
  }
  std::uint32_t sizes[2] = {0, static_cast<std::uint32_t>(raw_size)};
  if (n == 0) {
    out.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
    return;
  }
  std::vector<float> planar(columns * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) planar[a * n + i] = frame.points[i][a];
  if (columns == 6)
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) planar[(3 + a) * n + i] = frame.normals[i][a];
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
  if (!frame.normals.empty() && frame.normals.size() != frame.points.size()) {
    throw Error(fmt::format("{}: cannot write: frame has {} normals for {} points (normals must be empty or one per "
                            "point)",
                            name, frame.normals.size(), frame.points.size()));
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
      append_binary(out, frame);
      break;
    case PcdEncoding::binary_compressed:
      append_compressed(out, frame, name);
      break;
  }
  write_file_atomically(path, out);
}

}  // namespace cbostm
