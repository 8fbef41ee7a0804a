#include "io/ply_header.hpp"

#include <cbostm/core/error.hpp>

#include "io/message_text.hpp"
#include "io/read_limits.hpp"
#include "io/text_fields.hpp"

#include <fmt/core.h>

#include <array>
#include <charconv>
#include <optional>
#include <utility>

namespace cbostm::io {
namespace {

constexpr std::array<std::pair<std::string_view, PlyType>, 16> kTypes = {{
    {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
    {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
    {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
    {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
    {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
    {"float64", PlyType::float64},
}};

std::optional<PlyType> type_of(std::string_view s) {
  for (const auto& [name, type] : kTypes) {
    if (name == s) return type;
  }
  return std::nullopt;
}

}  // namespace

std::size_t ply_type_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

const char* ply_type_name(PlyType t) {
  for (const auto& [name, type] : kTypes) {
    if (type == t) return name.data();
  }
  return "?";
}

bool PlyElement::fixed_size() const {
  for (const auto& p : properties) {
    if (p.is_list) return false;
  }
  return true;
}

std::size_t PlyElement::item_bytes() const {
  std::size_t n = 0;
  for (const auto& p : properties) n += p.is_list ? ply_type_size(p.count_type) : ply_type_size(p.type);
  return n;
}

PlyHeader parse_ply_header(std::string_view text, std::uint64_t file_size, const std::string& name,
                           const ReadLimits& limits) {
  const auto fail = [&](int line, const std::string& what) {
    throw Error(fmt::format("{}: header line {}: {}", name, line, what));
  };
  PlyHeader h;
  bool have_format = false;
  std::uint64_t properties = 0;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) break;
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (static_cast<std::uint64_t>(line_no) > limits.max_header_lines) {
      fail(line_no, "no end_header yet: " + beyond_limit(Limit::header_lines, limits.max_header_lines));
    }
    const auto tok = split_fields(line);
    if (line_no == 1) {
      if (tok.size() != 1 || tok[0] != "ply") fail(1, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (have_format) fail(line_no, "format: given twice");
      if (tok.size() != 3) {
        fail(line_no, "format: expected ascii, binary_little_endian or binary_big_endian with a version");
      }
      if (tok[1] == "ascii") {
        h.format = PlyFormat::ascii;
      } else if (tok[1] == "binary_little_endian") {
        h.format = PlyFormat::binary_little_endian;
      } else if (tok[1] == "binary_big_endian") {
        h.format = PlyFormat::binary_big_endian;
      } else {
        fail(line_no, fmt::format("format: unknown format {} (expected ascii, binary_little_endian or "
                                  "binary_big_endian)",
                                  quote_value(tok[1])));
      }
      have_format = true;
    } else if (tok[0] == "element") {
      std::uint64_t n = 0;
      if (tok.size() != 3 || std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), n).ptr !=
                                 tok[2].data() + tok[2].size()) {
        fail(line_no, "element: expected 'element <name> <count>'");
      }
      if (n > 0xffffffffu) fail(line_no, fmt::format("element: count {} is too large", n));
      for (const auto& e : h.elements) {
        if (e.name == tok[1]) fail(line_no, fmt::format("element: {} given twice", quote_value(tok[1])));
      }
      h.elements.push_back({std::string(tok[1]), n, {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) fail(line_no, "property: comes before any element");
      if (++properties > limits.max_fields) {
        fail(line_no, "property: " + beyond_limit(Limit::fields, limits.max_fields));
      }
      PlyElement& e = h.elements.back();
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        const auto count_type = type_of(tok[2]);
        const auto type = type_of(tok[3]);
        if (!count_type || !type) {
          fail(line_no, fmt::format("property: unknown list type {} {}", quote_value(tok[2]), quote_value(tok[3])));
        }
        if (*count_type == PlyType::float32 || *count_type == PlyType::float64) {
          fail(line_no, fmt::format("property: a list's count must be an integer type, not {}", quote_value(tok[2])));
        }
        p = {std::string(tok[4]), *type, true, *count_type};
      } else if (tok.size() == 3) {
        const auto type = type_of(tok[1]);
        if (!type) fail(line_no, fmt::format("property: unknown type {}", quote_value(tok[1])));
        p = {std::string(tok[2]), *type, false, PlyType::uint8};
      } else {
        fail(line_no, "property: expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      for (const auto& q : e.properties) {
        if (q.name == p.name) {
          fail(line_no,
               fmt::format("property: {} given twice in element {}", quote_value(p.name), quote_value(e.name)));
        }
      }
      e.properties.push_back(std::move(p));
    } else if (tok[0] == "end_header") {
      if (!have_format) fail(line_no, "end_header: no format line");
      h.body_offset = pos;
      h.end_line = line_no;
      return h;
    } else {
      fail(line_no, fmt::format("unknown keyword {}", quote_value(tok[0])));
    }
  }
  if (text.size() < file_size) {
    throw Error(fmt::format("{}: header: no end_header line in the first {} bytes: the header is {}", name,
                            text.size(), beyond_limit(Limit::header_bytes, limits.max_header_bytes)));
  }
  throw Error(fmt::format("{}: header: no end_header line", name));
}

}  // namespace cbostm::io
