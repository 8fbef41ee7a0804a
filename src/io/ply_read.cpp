// read_ply: our header parser, then the body decoded here in all three formats (PCL's PLYReader
// aborts on assertions for some valid and some hostile files, so it never sees the input).
// Elements before the vertex element are skipped item by item (lists by their counts); elements
// after it are not read.
#include <cbostm/core/error.hpp>

#include "io/checked_size.hpp"
#include "io/cloud_xyz.hpp"
#include "io/message_text.hpp"
#include "io/ply_header.hpp"
#include "io/read_limits.hpp"
#include "io/readers.hpp"
#include "io/text_fields.hpp"
#include "io/text_number.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm::io {
namespace {

// Which vertex properties are read, in the order x y z [nx ny nz]; npos where not read.
constexpr std::size_t kUnread = static_cast<std::size_t>(-1);

bool is_float_type(PlyType t) { return t == PlyType::float32 || t == PlyType::float64; }

// Walks the binary body: values by type in the file's byte order.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view data, bool big_endian) : data_(data), big_endian_(big_endian) {}

  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] bool skip(std::uint64_t n) {
    if (n > data_.size() - pos_) return false;
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  // A list's entry count (negative when the file says so); nothing at the end of the data.
  [[nodiscard]] std::optional<std::int64_t> count(PlyType t) {
    std::array<unsigned char, 8> b{};
    if (!take(b.data(), ply_type_size(t))) return std::nullopt;
    switch (t) {
      case PlyType::int8: return as<std::int8_t>(b);
      case PlyType::uint8: return as<std::uint8_t>(b);
      case PlyType::int16: return as<std::int16_t>(b);
      case PlyType::uint16: return as<std::uint16_t>(b);
      case PlyType::int32: return as<std::int32_t>(b);
      case PlyType::uint32: return as<std::uint32_t>(b);
      default: return std::nullopt;  // the header refuses float counts
    }
  }
  // A float or double coordinate as the float the frame stores; nothing at the end of the data.
  [[nodiscard]] std::optional<float> coordinate(PlyType t) {
    std::array<unsigned char, 8> b{};
    if (!take(b.data(), ply_type_size(t))) return std::nullopt;
    if (t == PlyType::float32) return as<float>(b);
    const double d = as<double>(b);
    if (!(std::fabs(d) <= std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
    return static_cast<float>(d);
  }

 private:
  bool take(unsigned char* out, std::size_t n) {
    if (n == 0 || n > 8 || n > data_.size() - pos_) return false;
    std::memcpy(out, data_.data() + pos_, n);
    if (big_endian_ != (std::endian::native == std::endian::big)) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(out[i], out[n - 1 - i]);
    }
    pos_ += n;
    return true;
  }
  template <typename T>
  static T as(const std::array<unsigned char, 8>& b) {
    T v;
    std::memcpy(&v, b.data(), sizeof v);
    return v;
  }

  std::string_view data_;
  std::size_t pos_ = 0;
  bool big_endian_ = false;
};

// Walks the ascii body line by line: one element item per line, blank lines skipped.
class AsciiCursor {
 public:
  explicit AsciiCursor(std::string_view data, int line_before) : data_(data), line_(line_before) {}

  [[nodiscard]] int line() const { return line_; }
  // The values of the next non-blank line; false at the end of the data.
  bool next(std::vector<std::string_view>& tok) {
    while (pos_ < data_.size()) {
      const std::size_t nl = data_.find('\n', pos_);
      const std::size_t end = nl == std::string_view::npos ? data_.size() : nl;
      const std::string_view line = data_.substr(pos_, end - pos_);
      pos_ = nl == std::string_view::npos ? data_.size() : nl + 1;
      ++line_;
      tok = split_fields(line);
      if (!tok.empty()) return true;
    }
    return false;
  }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

class PlyBodyReader {
 public:
  PlyBodyReader(const PlyHeader& h, std::string_view body, bool more_follows, const std::string& name)
      : h_(h),
        body_(body),
        more_follows_(more_follows),
        name_(name),
        binary_(body, h.format == PlyFormat::binary_big_endian),
        ascii_(body, h.end_line) {}

  // Reads the vertex element (index v) into `values`, wanted.size() floats per vertex, after
  // skipping the elements before it.
  std::vector<float> read(std::size_t v, const std::vector<std::size_t>& slot_of_property, std::size_t slots) {
    for (std::size_t e = 0; e < v; ++e) skip_element(h_.elements[e]);
    const PlyElement& vertex = h_.elements[v];
    std::vector<float> values(static_cast<std::size_t>(vertex.count) * slots);
    for (std::uint64_t i = 0; i < vertex.count; ++i) {
      item(vertex, i, slot_of_property, values.data() + i * slots);
    }
    return values;
  }

 private:
  [[noreturn]] void ends_early(const PlyElement& e, std::uint64_t i) const {
    if (more_follows_) {
      throw Error(fmt::format("{}: data: element {} item {} of {} lies past the first {} bytes of data: the data is {}",
                              name_, quote_value(e.name), i, e.count, body_.size(),
                              beyond_limit(Limit::data_bytes, body_.size())));
    }
    throw Error(fmt::format("{}: data: the file ends in element {} item {} of {} (file truncated?)", name_,
                            quote_value(e.name), i, e.count));
  }

  void skip_element(const PlyElement& e) {
    if (e.properties.empty()) return;  // items of no properties take no bytes and no lines
    if (h_.format != PlyFormat::ascii && e.fixed_size()) {
      const auto bytes = checked_mul(e.count, e.item_bytes());
      if (!bytes || !binary_.skip(*bytes)) ends_early(e, 0);
      return;
    }
    static const std::vector<std::size_t> none;
    for (std::uint64_t i = 0; i < e.count; ++i) item(e, i, none, nullptr);
  }

  // One item of element e; properties with a slot (slot_of_property[k] != kUnread) go to out.
  void item(const PlyElement& e, std::uint64_t i, const std::vector<std::size_t>& slot_of_property, float* out) {
    const auto slot = [&](std::size_t k) { return k < slot_of_property.size() ? slot_of_property[k] : kUnread; };
    if (h_.format != PlyFormat::ascii) {
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.is_list) {
          const auto n = binary_.count(p.count_type);
          if (!n) ends_early(e, i);
          if (*n < 0) {
            throw Error(fmt::format("{}: data: element {} item {}: list {} has the negative count {}", name_,
                                    quote_value(e.name), i, quote_value(p.name), *n));
          }
          const auto bytes = checked_mul(static_cast<std::uint64_t>(*n), ply_type_size(p.type));
          if (!bytes || !binary_.skip(*bytes)) ends_early(e, i);
        } else if (slot(k) != kUnread) {
          const auto f = binary_.coordinate(p.type);
          if (!f) ends_early(e, i);
          out[slot(k)] = *f;
        } else if (!binary_.skip(ply_type_size(p.type))) {
          ends_early(e, i);
        }
      }
      return;
    }
    if (!ascii_.next(tok_)) ends_early(e, i);
    std::size_t t = 0;
    const auto expected = [&](const std::string& why) {
      throw Error(fmt::format("{}: data: line {}: element {} item {}: {}", name_, ascii_.line(), quote_value(e.name),
                              i, why));
    };
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (t >= tok_.size()) expected(fmt::format("no value for property {}", quote_value(p.name)));
      if (p.is_list) {
        std::uint64_t n = 0;
        const std::string_view c = tok_[t++];
        const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), n);
        if (ec != std::errc() || end != c.data() + c.size()) {
          expected(
              fmt::format("list {} has count {}, not a non-negative integer", quote_value(p.name), quote_value(c)));
        }
        if (n > tok_.size() - t) {
          expected(fmt::format("list {} has {} entries, fewer than its count {}", quote_value(p.name),
                               tok_.size() - t, n));
        }
        t += static_cast<std::size_t>(n);
      } else if (slot(k) != kUnread) {
        const auto f = parse_coordinate(tok_[t], p.type == PlyType::float64);
        if (!f) expected(fmt::format("{} value {} is not a number", p.name, quote_value(tok_[t])));
        out[slot(k)] = *f;
        ++t;
      } else {
        ++t;
      }
    }
    if (t != tok_.size()) expected(fmt::format("{} values, more than its properties take ({})", tok_.size(), t));
  }

  const PlyHeader& h_;
  std::string_view body_;
  bool more_follows_;
  const std::string& name_;
  BinaryCursor binary_;
  AsciiCursor ascii_;
  std::vector<std::string_view> tok_;
};

std::size_t property_index(const PlyElement& e, std::string_view name) {
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    if (e.properties[k].name == name) return k;
  }
  return kUnread;
}

}  // namespace

Frame read_ply(InputBytes& in, const std::string& source, const ReadLimits& limits) {
  const std::string& name = in.name();
  const std::uint64_t header_max = std::max<std::uint64_t>(limits.max_header_bytes, 1);
  const std::string text(in.view(0, static_cast<std::size_t>(std::min(in.size(), header_max))));
  const PlyHeader h = parse_ply_header(text, in.size(), name, limits);

  const auto vertex_it =
      std::find_if(h.elements.begin(), h.elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex_it == h.elements.end()) throw Error(fmt::format("{}: no vertex element", name));
  const PlyElement& vertex = *vertex_it;
  if (vertex.count == 0) throw Error(fmt::format("{}: no vertices (element vertex 0)", name));

  // Property index of x, y, z and, when all three of a spelling are there, of the normal.
  std::vector<std::size_t> wanted;
  for (const char* axis : {"x", "y", "z"}) {
    const std::size_t k = property_index(vertex, axis);
    if (k == kUnread) throw Error(fmt::format("{}: no x/y/z fields (missing: {})", name, axis));
    const PlyProperty& p = vertex.properties[k];
    if (p.is_list || !is_float_type(p.type)) {
      throw Error(fmt::format("{}: vertex property '{}' is {}{}; x, y and z must be float or double", name, axis,
                              p.is_list ? "a list of " : "", ply_type_name(p.type)));
    }
    wanted.push_back(k);
  }
  for (const auto& spelling : {std::array<const char*, 3>{"nx", "ny", "nz"},
                               std::array<const char*, 3>{"normal_x", "normal_y", "normal_z"}}) {
    std::array<std::size_t, 3> k{};
    for (std::size_t a = 0; a < 3; ++a) k[a] = property_index(vertex, spelling[a]);
    if (std::find(k.begin(), k.end(), kUnread) != k.end()) continue;
    for (std::size_t a = 0; a < 3; ++a) {
      const PlyProperty& p = vertex.properties[k[a]];
      if (p.is_list || !is_float_type(p.type)) {
        throw Error(fmt::format("{}: vertex property '{}' is {}{}; {}, {} and {} must be float or double", name,
                                spelling[a], p.is_list ? "a list of " : "", ply_type_name(p.type), spelling[0],
                                spelling[1], spelling[2]));
      }
    }
    if (wanted.size() == 3) wanted.insert(wanted.end(), k.begin(), k.end());
  }

  // The vertex count is checked against what the file can hold (each ascii value takes at least
  // two characters, each binary item its fixed bytes) and the limit before anything is allocated.
  const std::uint64_t body = in.size() > h.body_offset ? in.size() - h.body_offset : 0;
  const auto least = checked_mul(vertex.count, h.format == PlyFormat::ascii ? 2 * vertex.properties.size()
                                                                             : vertex.item_bytes());
  if (!least || *least > body) {
    throw Error(fmt::format("{}: data: {} vertices cannot fit in the {} bytes after the header (file truncated?)",
                            name, vertex.count, body));
  }
  if (vertex.count > limits.max_points) {
    throw Error(fmt::format("{}: element vertex: {} vertices is {}", name, vertex.count,
                            beyond_limit(Limit::points, limits.max_points)));
  }
  const std::uint64_t take = std::min(body, limits.max_data_bytes);
  const std::string_view data = in.view(h.body_offset, static_cast<std::size_t>(take));

  std::vector<std::size_t> slot_of_property(vertex.properties.size(), kUnread);
  for (std::size_t s = 0; s < wanted.size(); ++s) slot_of_property[wanted[s]] = s;
  PlyBodyReader reader(h, data, take < body, name);
  const std::vector<float> values =
      reader.read(static_cast<std::size_t>(vertex_it - h.elements.begin()), slot_of_property, wanted.size());

  // A PLY file has no image shape and no viewpoint: one row, already in the world frame.
  Frame frame;
  frame.source = source;
  frame.width = static_cast<std::uint32_t>(vertex.count);
  frame.height = 1;
  const std::size_t stride = wanted.size() * sizeof(float);
  const auto* base = reinterpret_cast<const std::uint8_t*>(values.data());
  const auto column = [&](std::size_t s) { return CoordColumn{base + s * sizeof(float), stride, false}; };
  fill_xyz({column(0), column(1), column(2)}, static_cast<std::size_t>(vertex.count), frame.points);
  if (wanted.size() == 6) {
    fill_xyz({column(3), column(4), column(5)}, static_cast<std::size_t>(vertex.count), frame.normals);
  }
  return frame;
}

}  // namespace cbostm::io
