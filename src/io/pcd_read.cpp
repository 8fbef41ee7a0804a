// read_pcd: our header check, then the data decoded here in all three encodings (PCL's own
// reader spends ~35 ms un-transposing a 640x480 compressed frame where LZF itself takes ~4 ms, and
// its ascii reader crashes on hostile files). Every size is checked before it is allocated.
#include <cbostm/core/error.hpp>

#include "io/checked_size.hpp"
#include "io/cloud_xyz.hpp"
#include "io/pcd_ascii.hpp"
#include "io/pcd_header.hpp"
#include "io/read_limits.hpp"
#include "io/readers.hpp"
#include "io/scratch_buffer.hpp"

#include <fmt/core.h>
#include <pcl/io/lzf.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

namespace cbostm::io {
namespace {

// Bytes read first to find the header; a longer header (only comments make one so) is read
// again up to the header limit.
constexpr std::size_t kHeaderProbe = 64 * 1024;

// LZF's densest encoding is a 3-byte back-reference that copies 264 bytes: no valid block
// decompresses to more than 88 times its size.
constexpr std::uint64_t kLzfMaxExpansion = 88;

std::uint64_t data_section_size(const InputBytes& in, const PcdHeader& h) {
  return in.size() > h.data_offset ? in.size() - h.data_offset : 0;
}

// Binary data: points one after another, each point_step bytes, fields at their offsets.
void decode_binary(const PcdHeader& h, InputBytes& in, Frame& frame) {
  const std::string& name = in.name();
  const std::uint64_t have = data_section_size(in, h);
  const std::uint64_t need = h.data_bytes;
  if (have < need) {
    throw Error(fmt::format("{}: data: binary section has {} bytes but POINTS {} x {} bytes per point = {} are "
                            "needed (file truncated?)",
                            name, have, h.points, h.point_step, need));
  }
  const std::string_view data = in.view(h.data_offset, static_cast<std::size_t>(need));
  if (data.size() != need) throw Error(fmt::format("{}: data: cannot read {} bytes", name, need));
  const auto* base = reinterpret_cast<const std::uint8_t*>(data.data());
  const auto column = [&](std::size_t f) {
    return CoordColumn{base + h.fields[f].offset, h.point_step, h.fields[f].size == 8};
  };
  fill_xyz({column(h.x), column(h.y), column(h.z)}, h.points, frame.points);
  if (h.has_normals) fill_xyz({column(h.nx), column(h.ny), column(h.nz)}, h.points, frame.normals);
}

// binary_compressed data: uint32 compressed size, uint32 uncompressed size, then LZF of the
// fields stored one after another (all values of the first field, then the second, ...).
void decode_compressed(const PcdHeader& h, InputBytes& in, Frame& frame) {
  const std::string& name = in.name();
  const std::uint64_t have = data_section_size(in, h);
  const std::uint64_t need = h.data_bytes;
  if (have < 8) {
    throw Error(fmt::format("{}: data: binary_compressed section has {} bytes, too few for its 8-byte size header "
                            "(file truncated?)",
                            name, have));
  }
  const std::string_view sizes = in.view(h.data_offset, 8);
  if (sizes.size() != 8) throw Error(fmt::format("{}: data: cannot read the 8-byte size header", name));
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, sizes.data(), 4);
  std::memcpy(&uncompressed, sizes.data() + 4, 4);
  if (uncompressed != need) {
    throw Error(fmt::format("{}: data: binary_compressed header says {} uncompressed bytes, but POINTS {} x {} bytes "
                            "per point = {}",
                            name, uncompressed, h.points, h.point_step, need));
  }
  // LZF grows incompressible data by one byte in 32 at most, and shrinks nothing more than 88:1;
  // a figure outside that is a corrupt header (or a decompression bomb), refused before the
  // output is allocated.
  if (compressed == 0 || compressed > need + need / 16 + 64 || std::uint64_t{compressed} * kLzfMaxExpansion < need) {
    throw Error(fmt::format("{}: data: binary_compressed header says {} compressed bytes for {} uncompressed "
                            "(corrupt header: LZF expands at most {}:1)",
                            name, compressed, need, kLzfMaxExpansion));
  }
  if (have - 8 < compressed) {
    throw Error(fmt::format("{}: data: compressed block is {} bytes but only {} follow its header (file "
                            "truncated?)",
                            name, compressed, have - 8));
  }
  const std::string_view packed = in.view(h.data_offset + 8, compressed);
  if (packed.size() != compressed) throw Error(fmt::format("{}: data: cannot read {} bytes", name, compressed));
  ScratchBuffer planar(1, static_cast<std::size_t>(need));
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

// ascii data: the text after the DATA line, at most the data limit of it.
void decode_ascii(const PcdHeader& h, InputBytes& in, const ReadLimits& limits, Frame& frame) {
  const std::uint64_t have = data_section_size(in, h);
  const std::uint64_t take = std::min(have, limits.max_data_bytes);
  const std::string_view text = in.view(h.data_offset, static_cast<std::size_t>(take));
  decode_ascii_pcd(text, take < have, h, in.name(), frame);
}

}  // namespace

Frame read_pcd(InputBytes& in, const std::string& source, const ReadLimits& limits) {
  const std::string& name = in.name();
  const std::uint64_t header_max = std::max<std::uint64_t>(limits.max_header_bytes, 1);
  std::string text(in.view(0, static_cast<std::size_t>(std::min<std::uint64_t>(header_max, kHeaderProbe))));
  const std::size_t data_key = text.find("DATA");
  const bool data_line_complete = data_key != std::string::npos && text.find('\n', data_key) != std::string::npos;
  if (!data_line_complete && in.size() > text.size() && header_max > text.size()) {
    text = std::string(in.view(0, static_cast<std::size_t>(std::min(in.size(), header_max))));
  }
  const PcdHeader h = parse_pcd_header(text, in.size(), name, limits);

  Frame frame;
  frame.source = source;
  frame.W_T_S = h.viewpoint;
  frame.width = h.width;
  frame.height = h.height;
  // An empty cloud is a valid answer by itself, whatever follows the header.
  if (h.points == 0) return frame;
  switch (h.data) {
    case PcdData::ascii:
      decode_ascii(h, in, limits, frame);
      break;
    case PcdData::binary:
      decode_binary(h, in, frame);
      break;
    case PcdData::binary_compressed:
      decode_compressed(h, in, frame);
      break;
  }
  return frame;
}

}  // namespace cbostm::io
