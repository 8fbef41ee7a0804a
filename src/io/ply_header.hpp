#pragma once
// The header of a PLY file: format, elements with their item counts, properties with their types,
// in file order. Parsed and checked by us, with the line of every mistake.
#include <cbostm/io/frame_io.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm::io {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

[[nodiscard]] std::size_t ply_type_size(PlyType t);
[[nodiscard]] const char* ply_type_name(PlyType t);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // of the value, or of each list entry
  bool is_list = false;
  PlyType count_type = PlyType::uint8;  // of a list's entry count
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  // Bytes of one item in binary, when no property is a list.
  [[nodiscard]] bool fixed_size() const;
  [[nodiscard]] std::size_t item_bytes() const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // first byte after the end_header line
  int end_line = 0;             // 1-based line number of end_header
};

// Parses the header at the start of `text` (the first bytes of a file of `file_size` bytes).
// Throws cbostm::Error "<name>: header line N: what is wrong", also beyond `limits`.
[[nodiscard]] PlyHeader parse_ply_header(std::string_view text, std::uint64_t file_size, const std::string& name,
                                         const ReadLimits& limits);

}  // namespace cbostm::io
