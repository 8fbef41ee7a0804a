#include "bag/bag_record_check.hpp"

#include <cbostm/core/error.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

#include <cstring>
#include <fstream>
#include <string_view>
#include <vector>

namespace cbostm::bag {
namespace {

constexpr std::string_view kVersionLine = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpConnection = 0x07;

std::uint32_t u32_at(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

struct HeaderFields {
  std::uint8_t op = 0;
  bool has_op = false;
  std::string compression;
};

// A record header (or a connection record's data): fields of [u32 length]["name=value"], each
// within the header. Returns the fields the check needs.
HeaderFields check_fields(const std::uint8_t* p, std::uint64_t size, const std::string& name, std::uint64_t offset) {
  HeaderFields out;
  std::uint64_t at = 0;
  while (at < size) {
    if (size - at < 4)
      throw Error(fmt::format("{}: not a readable ROS bag: a header field at byte {} is cut off", name, offset + at));
    const std::uint32_t length = u32_at(p + at);
    at += 4;
    if (length > size - at)
      throw Error(fmt::format("{}: not a readable ROS bag: a header field at byte {} claims {} bytes, {} are left", name,
                              offset + at - 4, length, size - at));
    const std::string_view field(reinterpret_cast<const char*>(p + at), length);
    const auto equals = field.find('=');
    if (equals == std::string_view::npos)
      throw Error(fmt::format("{}: not a readable ROS bag: a header field at byte {} has no '='", name, offset + at - 4));
    const std::string_view key = field.substr(0, equals), value = field.substr(equals + 1);
    if (key == "op" && value.size() == 1) {
      out.op = static_cast<std::uint8_t>(value[0]);
      out.has_op = true;
    }
    if (key == "compression") out.compression = std::string(value);
    at += length;
  }
  return out;
}

// The u32 length at `at` in `bytes` (a chunk's records), checked to fit; `at` moves past it.
std::uint32_t length_in(const std::vector<std::uint8_t>& bytes, std::uint64_t& at, const std::string& name,
                        std::uint64_t offset) {
  if (bytes.size() - at < 4)
    throw Error(fmt::format("{}: not a readable ROS bag: a record at byte {} is cut off", name, offset + at));
  const std::uint32_t length = u32_at(bytes.data() + at);
  at += 4;
  if (length > bytes.size() - at)
    throw Error(fmt::format("{}: not a readable ROS bag: a record at byte {} claims {} bytes, {} are left", name,
                            offset + at - 4, length, bytes.size() - at));
  return length;
}

// Records [u32 header length][header][u32 data length][data] one after another in `bytes`
// (a chunk's records); a connection record's data is a header too.
void check_records_in(const std::vector<std::uint8_t>& bytes, const std::string& name, std::uint64_t offset) {
  std::uint64_t at = 0;
  while (at < bytes.size()) {
    const std::uint32_t header_length = length_in(bytes, at, name, offset);
    const HeaderFields header = check_fields(bytes.data() + at, header_length, name, offset + at);
    at += header_length;
    const std::uint32_t data_length = length_in(bytes, at, name, offset);
    if (header.op == kOpConnection) (void)check_fields(bytes.data() + at, data_length, name, offset + at);
    at += data_length;
  }
}

}  // namespace

void check_bag_records(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot be opened", name));
  in.seekg(0, std::ios::end);
  const std::uint64_t file_size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  std::string version(kVersionLine.size(), '\0');
  if (!in.read(version.data(), static_cast<std::streamsize>(version.size())) || version != kVersionLine)
    throw Error(fmt::format("{}: not a readable ROS bag: it does not start with {} (a bag of format 2.0)", name,
                            io::quote_value(kVersionLine.substr(0, kVersionLine.size() - 1))));
  std::uint64_t at = kVersionLine.size();
  std::vector<std::uint8_t> buffer;
  const auto read_length = [&](std::uint64_t record) {
    std::uint8_t b[4];
    if (file_size - at < 4 || !in.read(reinterpret_cast<char*>(b), 4))
      throw Error(fmt::format("{}: not a readable ROS bag: the record at byte {} is cut off (truncated file?)", name,
                              record));
    at += 4;
    const std::uint32_t length = u32_at(b);
    if (length > file_size - at)
      throw Error(fmt::format("{}: not a readable ROS bag: the record at byte {} claims {} bytes, the file has {} more "
                              "(truncated file?)",
                              name, record, length, file_size - at));
    return length;
  };
  while (at < file_size) {
    const std::uint64_t record = at;
    const std::uint32_t header_length = read_length(record);
    buffer.resize(header_length);
    if (!in.read(reinterpret_cast<char*>(buffer.data()), header_length))
      throw Error(fmt::format("{}: not a readable ROS bag: cannot read the record at byte {}", name, record));
    const HeaderFields header = check_fields(buffer.data(), header_length, name, at);
    at += header_length;
    const std::uint32_t data_length = read_length(record);
    // Uncompressed chunks hold records rosbag parses the same way; compressed ones (bz2, lz4) are
    // checked by their decompressor's own bounds, their records not here.
    const bool inner = header.op == kOpChunk && header.compression == "none";
    if (inner || header.op == kOpConnection) {
      buffer.resize(data_length);
      if (!in.read(reinterpret_cast<char*>(buffer.data()), data_length))
        throw Error(fmt::format("{}: not a readable ROS bag: cannot read the record at byte {}", name, record));
      if (inner) check_records_in(buffer, name, at);
      else (void)check_fields(buffer.data(), data_length, name, at);
    } else {
      in.seekg(data_length, std::ios::cur);
    }
    at += data_length;
  }
}

}  // namespace cbostm::bag
