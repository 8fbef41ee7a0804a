// read_ply: our header scan for the checks and messages, then PCL's PLYReader into a blob.

#include <cbostm/core/error.hpp>

#include "io/cloud_xyz.hpp"
#include "io/pcl_quiet.hpp"
#include "io/pcl_read.hpp"
#include "io/readers.hpp"
#include "io/text_fields.hpp"

#include <fmt/core.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm::io {
namespace {

constexpr std::size_t kHeaderMax = 1024 * 1024;

// What we need from a PLY header to check PCL's answer: the vertex count and layout.
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::size_t stride = 0;   // bytes per item in binary, when no list property
  bool has_list = false;
  std::vector<std::pair<std::string, std::string>> properties;  // name, type
};

struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
};

std::optional<std::size_t> type_size(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return std::nullopt;
}

PlyHeader parse_header(std::string_view text, const std::string& name) {
  const auto fail = [&](int line, const std::string& what) {
    throw Error(fmt::format("{}: header line {}: {}", name, line, what));
  };
  PlyHeader h;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) break;
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const auto tok = split_fields(line);
    if (line_no == 1) {
      if (tok.size() != 1 || tok[0] != "ply") fail(1, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() != 3 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian")) {
        fail(line_no, "format: expected ascii, binary_little_endian or binary_big_endian with a version");
      }
      h.format = std::string(tok[1]);
    } else if (tok[0] == "element") {
      std::uint64_t n = 0;
      if (tok.size() != 3 || std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), n).ptr !=
                                 tok[2].data() + tok[2].size()) {
        fail(line_no, "element: expected 'element <name> <count>'");
      }
      if (n > 0xffffffffu) fail(line_no, fmt::format("element: count {} is too large", n));
      h.elements.push_back({std::string(tok[1]), n, 0, false, {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail(line_no, "property: comes before any element");
      PlyElement& e = h.elements.back();
      if (tok.size() == 5 && tok[1] == "list") {
        if (!type_size(tok[2]) || !type_size(tok[3])) fail(line_no, "property: unknown list type");
        e.has_list = true;
        e.properties.emplace_back(std::string(tok[4]), "list");
      } else if (tok.size() == 3) {
        const auto s = type_size(tok[1]);
        if (!s) fail(line_no, fmt::format("property: unknown type '{}'", tok[1].substr(0, 32)));
        e.stride += *s;
        e.properties.emplace_back(std::string(tok[2]), std::string(tok[1]));
      } else {
        fail(line_no, "property: expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
    } else if (tok[0] == "end_header") {
      if (h.format.empty()) fail(line_no, "end_header: no format line");
      h.body_offset = pos;
      return h;
    } else {
      fail(line_no, fmt::format("unknown keyword '{}'", tok[0].substr(0, 32)));
    }
  }
  throw Error(fmt::format("{}: header: no end_header line", name));
}

}  // namespace

Frame read_ply(const std::filesystem::path& path, std::uintmax_t file_size) {
  const std::string name = path.string();
  std::string text(std::min<std::uintmax_t>(file_size, kHeaderMax), '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
  }
  const PlyHeader h = parse_header(text, name);

  const PlyElement* vertex = nullptr;
  std::uint64_t bytes_before = 0;
  bool fixed_before = true;
  for (const auto& e : h.elements) {
    if (e.name == "vertex") {
      vertex = &e;
      break;
    }
    fixed_before = fixed_before && !e.has_list;
    bytes_before += e.count * e.stride;
  }
  if (!vertex) throw Error(fmt::format("{}: no vertex element", name));
  if (vertex->count == 0) throw Error(fmt::format("{}: no vertices (element vertex 0)", name));
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find_if(vertex->properties.begin(), vertex->properties.end(),
                                 [&](const auto& p) { return p.first == axis; });
    if (it == vertex->properties.end()) throw Error(fmt::format("{}: no x/y/z fields (missing: {})", name, axis));
    if (it->second != "float" && it->second != "float32" && it->second != "double" && it->second != "float64") {
      throw Error(fmt::format("{}: vertex property '{}' is {}; x, y and z must be float or double", name, axis,
                              it->second));
    }
  }
  // Normals, as PCL reads them: nx/ny/nz (PCL renames them normal_x/y/z) or normal_x/y/z, all
  // three or none; then float like x/y/z.
  const auto property = [&](std::string_view p) {
    return std::find_if(vertex->properties.begin(), vertex->properties.end(),
                        [&](const auto& q) { return q.first == p; });
  };
  for (const auto& spelling : {std::array<const char*, 3>{"nx", "ny", "nz"},
                               std::array<const char*, 3>{"normal_x", "normal_y", "normal_z"}}) {
    const auto present = [&](const char* p) { return property(p) != vertex->properties.end(); };
    if (!std::all_of(spelling.begin(), spelling.end(), present)) continue;
    for (const char* p : spelling) {
      const std::string& type = property(p)->second;
      if (type != "float" && type != "float32" && type != "double" && type != "float64") {
        throw Error(fmt::format("{}: vertex property '{}' is {}; {}, {} and {} must be float or double", name, p, type,
                                spelling[0], spelling[1], spelling[2]));
      }
    }
  }
  // PCL allocates the whole vertex blob up front, so a count the file cannot hold (each ascii
  // value takes at least two characters) is refused before PCL sees it.
  const std::uint64_t body = file_size > h.body_offset ? file_size - h.body_offset : 0;
  const std::uint64_t least = vertex->count * (h.format == "ascii" ? 2 * vertex->properties.size() : vertex->stride);
  if (least > body) {
    throw Error(fmt::format("{}: data: {} vertices cannot fit in the {} bytes after the header (file truncated?)",
                            name, vertex->count, body));
  }
  if (h.format != "ascii" && fixed_before && !vertex->has_list) {
    const std::uint64_t need = h.body_offset + bytes_before + vertex->count * vertex->stride;
    if (file_size < need) {
      throw Error(fmt::format("{}: data: {} vertices need {} bytes but the file has {} (file truncated?)", name,
                              vertex->count, need, file_size));
    }
  }

  pcl::PCLPointCloud2 cloud = read_with_pcl<pcl::PLYReader>(name, "PCL failed to read the PLY file",
                                                             "PCL could not parse the PLY file (corrupt or truncated?)");
  const std::uint64_t got = std::uint64_t{cloud.width} * cloud.height;
  if (got != vertex->count) {
    throw Error(fmt::format("{}: data: PCL read {} vertices where the header declares {} (file truncated?)", name, got,
                            vertex->count));
  }
  // A PLY file has no image shape and no viewpoint: one row, already in the world frame.
  cloud.width = static_cast<std::uint32_t>(got);
  cloud.height = 1;
  cloud.row_step = cloud.width * cloud.point_step;
  Frame frame;
  frame.source = name;
  xyz_from_cloud(cloud, frame, name);
  return frame;
}

}  // namespace cbostm::io
