// read_pcd: our header check, then binary and binary_compressed data decoded here (PCL's
// own reader spends ~35 ms un-transposing a 640x480 compressed frame; LZF itself takes ~4 ms),
// ascii data handed to PCL's PCDReader once every line has been checked.
#include <cbostm/core/error.hpp>

#include "io/cloud_xyz.hpp"
#include "io/pcd_header.hpp"
#include "io/pcl_quiet.hpp"
#include "io/pcl_read.hpp"
#include "io/readers.hpp"
#include "io/scratch_buffer.hpp"

#include <fmt/core.h>
#include <pcl/io/lzf.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm::io {
namespace {

// Bytes read to find the header; a header longer than this (only comments could make it so) is
// read again with the larger limit.
constexpr std::size_t kHeaderProbe = 64 * 1024;
constexpr std::size_t kHeaderMax = 4 * 1024 * 1024;

std::string read_bytes(const std::filesystem::path& path, std::size_t offset, std::size_t n, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
  in.seekg(static_cast<std::streamoff>(offset));
  std::string buf(n, '\0');
  in.read(buf.data(), static_cast<std::streamsize>(n));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

bool is_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  float v = 0.0f;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  // Out of range still is a number (PCL reads it as inf or 0, which we then treat as such).
  return (ec == std::errc() || ec == std::errc::result_out_of_range) && p == s.data() + s.size();
}

// PCL's ascii reader reports a missing line only on its console and reads a short line as zeros
// after a warning, so every point line is counted and checked here first.
void check_ascii(const std::string& text, const PcdHeader& h, const std::string& name) {
  const std::size_t per_point = h.values_per_point();
  // The fields whose values must be numbers: x, y, z and, when read, the normal's three.
  std::vector<std::size_t> checked = {h.x, h.y, h.z};
  if (h.has_normals) checked.insert(checked.end(), {h.nx, h.ny, h.nz});
  std::vector<std::size_t> col(checked.size());
  {
    std::size_t c = 0;
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
      for (std::size_t k = 0; k < checked.size(); ++k)
        if (i == checked[k]) col[k] = c;
      c += h.fields[i].count;
    }
  }
  std::uint64_t seen = 0;
  int line_no = h.data_line;
  std::size_t pos = h.data_offset;
  std::vector<std::string_view> tok;
  tok.reserve(per_point + 1);
  while (seen < h.points && pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    const std::string_view line(text.data() + pos, end - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++line_no;
    tok.clear();
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
      if (i > start) tok.push_back(line.substr(start, i - start));
    }
    if (tok.empty()) continue;
    if (tok.size() != per_point) {
      throw Error(fmt::format("{}: data: line {}: {} values, expected {} (sum of COUNT)", name, line_no, tok.size(),
                              per_point));
    }
    for (std::size_t k = 0; k < col.size(); ++k) {
      if (!is_number(tok[col[k]])) {
        throw Error(fmt::format("{}: data: line {}: {} value '{}' is not a number", name, line_no,
                                h.fields[checked[k]].name, tok[col[k]].substr(0, 32)));
      }
    }
    ++seen;
  }
  if (seen < h.points) {
    throw Error(fmt::format("{}: data: POINTS says {} but the ascii data has only {} point lines (file truncated?)",
                            name, h.points, seen));
  }
}

// Reads n bytes at offset into `out`.
void read_block(const std::filesystem::path& path, std::uint64_t offset, std::size_t n, std::uint8_t* out,
                const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
  if (!in || static_cast<std::size_t>(in.gcount()) != n) {
    throw Error(fmt::format("{}: data: cannot read {} bytes at offset {}", name, n, offset));
  }
}

// Binary data: points one after another, each point_step bytes, fields at their offsets.
void decode_binary(const PcdHeader& h, std::uintmax_t file_size, const std::filesystem::path& path,
                   const std::string& name, Frame& frame) {
  const std::uint64_t have = file_size > h.data_offset ? file_size - h.data_offset : 0;
  const std::uint64_t need = h.points * h.point_step;
  if (have < need) {
    throw Error(fmt::format("{}: data: binary section has {} bytes but POINTS {} x {} bytes per point = {} are "
                            "needed (file truncated?)",
                            name, have, h.points, h.point_step, need));
  }
  ScratchBuffer buf(0, need);
  read_block(path, h.data_offset, need, buf.data(), name);
  const auto column = [&](std::size_t f) {
    return CoordColumn{buf.data() + h.fields[f].offset, h.point_step, h.fields[f].size == 8};
  };
  fill_xyz({column(h.x), column(h.y), column(h.z)}, h.points, frame.points);
  if (h.has_normals) fill_xyz({column(h.nx), column(h.ny), column(h.nz)}, h.points, frame.normals);
}

// binary_compressed data: uint32 compressed size, uint32 uncompressed size, then LZF of the
// fields stored one after another (all values of the first field, then the second, ...).
void decode_compressed(const PcdHeader& h, std::uintmax_t file_size, const std::filesystem::path& path,
                       const std::string& name, Frame& frame) {
  const std::uint64_t have = file_size > h.data_offset ? file_size - h.data_offset : 0;
  const std::uint64_t need = h.points * h.point_step;
  if (have < 8) {
    throw Error(fmt::format("{}: data: binary_compressed section has {} bytes, too few for its 8-byte size header "
                            "(file truncated?)",
                            name, have));
  }
  std::uint8_t sizes[8];
  read_block(path, h.data_offset, 8, sizes, name);
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, sizes, 4);
  std::memcpy(&uncompressed, sizes + 4, 4);
  if (uncompressed != need) {
    throw Error(fmt::format("{}: data: binary_compressed header says {} uncompressed bytes, but POINTS {} x {} bytes "
                            "per point = {}",
                            name, uncompressed, h.points, h.point_step, need));
  }
  // LZF never grows data by more than a few percent, nor shrinks it more than 88:1 (3 bytes per
  // 264-byte back-reference); a figure outside that is a corrupt header, and must not make us
  // allocate gigabytes for a small file.
  if (compressed == 0 || compressed > need + need / 16 + 64 || std::uint64_t{compressed} * 100 < need) {
    throw Error(fmt::format("{}: data: binary_compressed header says {} compressed bytes for {} uncompressed "
                            "(corrupt header)",
                            name, compressed, need));
  }
  if (have - 8 < compressed) {
    throw Error(fmt::format("{}: data: compressed block is {} bytes but only {} follow its header (file "
                            "truncated?)",
                            name, compressed, have - 8));
  }
  ScratchBuffer packed(0, compressed);
  read_block(path, h.data_offset + 8, compressed, packed.data(), name);
  ScratchBuffer planar(1, need);
  const unsigned got = pcl::lzfDecompress(packed.data(), compressed, planar.data(), static_cast<unsigned>(need));
  if (got != need) {
    throw Error(fmt::format("{}: data: the LZF-compressed data is corrupt (decoded {} of {} bytes)", name, got, need));
  }
  const auto column = [&](std::size_t f) {
    const PcdField& fd = h.fields[f];
    return CoordColumn{planar.data() + h.points * fd.offset, fd.size, fd.size == 8};
  };
  fill_xyz({column(h.x), column(h.y), column(h.z)}, h.points, frame.points);
  if (h.has_normals) fill_xyz({column(h.nx), column(h.ny), column(h.nz)}, h.points, frame.normals);
}

// ascii data goes through PCL's reader, after check_ascii made sure it cannot trip over it.
void decode_ascii_with_pcl(const PcdHeader& h, const std::string& name, Frame& frame) {
  pcl::PCLPointCloud2 cloud = read_with_pcl<pcl::PCDReader>(name, "data: PCL failed to read the ascii data",
                                                             "data: PCL could not read the ascii data");
  if (cloud.width != h.width || cloud.height != h.height) {
    throw Error(fmt::format("{}: data: PCL read {} x {} points where the header says {} x {}", name, cloud.width,
                            cloud.height, h.width, h.height));
  }
  // The blob has the header's fields, so it holds normals exactly when h.has_normals.
  xyz_from_cloud(cloud, frame, name);
}

}  // namespace

Frame read_pcd(const std::filesystem::path& path, std::uintmax_t file_size) {
  const std::string name = path.string();
  std::string text = read_bytes(path, 0, std::min<std::uintmax_t>(file_size, kHeaderProbe), name);
  if (text.find("DATA") == std::string::npos && file_size > text.size()) {
    text = read_bytes(path, 0, std::min<std::uintmax_t>(file_size, kHeaderMax), name);
  }
  const PcdHeader h = parse_pcd_header(text, name);

  Frame frame;
  frame.source = name;
  frame.W_T_S = h.viewpoint;
  frame.width = h.width;
  frame.height = h.height;
  // An empty cloud is a valid answer by itself, whatever follows the header.
  if (h.points == 0) return frame;
  switch (h.data) {
    case PcdData::ascii:
      if (file_size > text.size()) text = read_bytes(path, 0, file_size, name);
      check_ascii(text, h, name);
      decode_ascii_with_pcl(h, name, frame);
      break;
    case PcdData::binary:
      decode_binary(h, file_size, path, name, frame);
      break;
    case PcdData::binary_compressed:
      decode_compressed(h, file_size, path, name, frame);
      break;
  }
  return frame;
}

}  // namespace cbostm::io
