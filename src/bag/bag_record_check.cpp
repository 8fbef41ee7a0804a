#include "bag/bag_record_check.hpp"

#include <cbostm/core/error.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <string_view>
#include <vector>

namespace cbostm::bag {
namespace {

constexpr std::string_view kVersionLine = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;
constexpr std::uint64_t kIndexEntryBytes = 12;  // index data version 1: u32 sec, u32 nsec, u32 offset

std::uint32_t u32_at(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

struct HeaderFields {
  std::uint8_t op = 0;
  bool has_op = false;
  std::string compression;
  std::uint64_t size = 0;       // a chunk's uncompressed size
  std::uint64_t chunk_pos = 0;  // a chunk info's chunk
};

// A little-endian integer field value of 4 or 8 bytes.
std::uint64_t integer_of(std::string_view value) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < value.size() && i < 8; ++i) v |= std::uint64_t{static_cast<std::uint8_t>(value[i])} << (8 * i);
  return v;
}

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
    if (key == "size") out.size = integer_of(value);
    if (key == "chunk_pos") out.chunk_pos = integer_of(value);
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
// (a chunk's records); a connection record's data is a header too. Returns where each starts.
std::set<std::uint64_t> check_records_in(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                         std::uint64_t offset) {
  std::set<std::uint64_t> starts;
  std::uint64_t at = 0;
  while (at < bytes.size()) {
    starts.insert(at);
    const std::uint32_t header_length = length_in(bytes, at, name, offset);
    const HeaderFields header = check_fields(bytes.data() + at, header_length, name, offset + at);
    at += header_length;
    const std::uint32_t data_length = length_in(bytes, at, name, offset);
    if (header.op == kOpConnection) (void)check_fields(bytes.data() + at, data_length, name, offset + at);
    at += data_length;
  }
  return starts;
}

// The records of the chunk last read, which the index data records after it point into.
struct LastChunk {
  bool seen = false;
  std::uint64_t size = 0;               // uncompressed
  bool uncompressed = false;
  std::set<std::uint64_t> record_starts;  // when uncompressed
};

// Index data: entries of (time, offset of a message record in the last chunk); rosbag reads a
// record header at each offset without checking it.
void check_index(const std::vector<std::uint8_t>& data, const LastChunk& chunk, const std::string& name,
                 std::uint64_t offset) {
  if (!chunk.seen) throw Error(fmt::format("{}: not a readable ROS bag: index data at byte {} before any chunk", name, offset));
  if (data.size() % kIndexEntryBytes != 0)
    throw Error(fmt::format("{}: not a readable ROS bag: index data at byte {} is not whole entries", name, offset));
  for (std::size_t e = 0; e < data.size(); e += kIndexEntryBytes) {
    const std::uint32_t at = u32_at(data.data() + e + 8);
    const bool inside = chunk.uncompressed ? chunk.record_starts.count(at) > 0 : at + std::uint64_t{8} <= chunk.size;
    if (!inside)
      throw Error(fmt::format("{}: not a readable ROS bag: index data at byte {} points at {}, not a record of its "
                              "chunk",
                              name, offset + e, at));
  }
}

// Where the records come from: a file, read and seeked over (message data is not loaded), or
// bytes in memory (fuzz_bag_messages). Both are read by check_records below, the one check.
class FileSource {
 public:
  explicit FileSource(const std::filesystem::path& path) : in_(path, std::ios::binary) {
    if (in_) {
      in_.seekg(0, std::ios::end);
      size_ = static_cast<std::uint64_t>(in_.tellg());
      in_.seekg(0);
    }
  }
  [[nodiscard]] bool opened() const { return static_cast<bool>(in_); }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  bool read(std::uint8_t* to, std::uint64_t n) {
    return static_cast<bool>(in_.read(reinterpret_cast<char*>(to), static_cast<std::streamsize>(n)));
  }
  void skip(std::uint64_t n) { in_.seekg(static_cast<std::streamoff>(n), std::ios::cur); }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

class MemorySource {
 public:
  MemorySource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] std::uint64_t size() const { return size_; }
  bool read(std::uint8_t* to, std::uint64_t n) {
    if (n > size_ - at_) return false;
    if (n > 0) std::memcpy(to, data_ + at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return true;
  }
  void skip(std::uint64_t n) { at_ += static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - at_)); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

template <typename Source>
void check_records(Source& in, const std::string& name) {
  const std::uint64_t file_size = in.size();
  std::uint8_t version[kVersionLine.size()];
  if (!in.read(version, sizeof version) ||
      std::string_view(reinterpret_cast<const char*>(version), sizeof version) != kVersionLine)
    throw Error(fmt::format("{}: not a readable ROS bag: it does not start with {} (a bag of format 2.0)", name,
                            io::quote_value(kVersionLine.substr(0, kVersionLine.size() - 1))));
  std::uint64_t at = kVersionLine.size();
  std::vector<std::uint8_t> buffer;
  std::set<std::uint64_t> chunk_positions;
  LastChunk chunk;
  const auto read_length = [&](std::uint64_t record) {
    std::uint8_t b[4];
    if (file_size - at < 4 || !in.read(b, 4))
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
    if (!in.read(buffer.data(), header_length))
      throw Error(fmt::format("{}: not a readable ROS bag: cannot read the record at byte {}", name, record));
    const HeaderFields header = check_fields(buffer.data(), header_length, name, at);
    at += header_length;
    const std::uint32_t data_length = read_length(record);
    // Uncompressed chunks hold records rosbag parses the same way; compressed ones (bz2, lz4) are
    // checked by their decompressor's own bounds, their records not here.
    const bool inner = header.op == kOpChunk && header.compression == "none";
    if (header.op == kOpChunk) {
      chunk_positions.insert(record);
      chunk = LastChunk{true, header.size, inner, {}};
      if (inner && header.size != data_length)
        throw Error(fmt::format("{}: not a readable ROS bag: the chunk at byte {} says {} bytes and holds {}", name,
                                record, header.size, data_length));
    }
    if (header.op == kOpChunkInfo && chunk_positions.count(header.chunk_pos) == 0)
      throw Error(fmt::format("{}: not a readable ROS bag: chunk info at byte {} names a chunk at byte {}, where there "
                              "is none",
                              name, record, header.chunk_pos));
    if (inner || header.op == kOpConnection || header.op == kOpIndexData) {
      buffer.resize(data_length);
      if (!in.read(buffer.data(), data_length))
        throw Error(fmt::format("{}: not a readable ROS bag: cannot read the record at byte {}", name, record));
      if (inner) chunk.record_starts = check_records_in(buffer, name, at);
      else if (header.op == kOpIndexData) check_index(buffer, chunk, name, at);
      else (void)check_fields(buffer.data(), data_length, name, at);
    } else {
      in.skip(data_length);
    }
    at += data_length;
  }
}

}  // namespace

void check_bag_records(const std::filesystem::path& path, const std::string& name) {
  FileSource in(path);
  if (!in.opened()) throw Error(fmt::format("{}: cannot be opened", name));
  check_records(in, name);
}

void check_bag_record_bytes(const std::uint8_t* data, std::size_t size, const std::string& name) {
  MemorySource in(data, size);
  check_records(in, name);
}

}  // namespace cbostm::bag
