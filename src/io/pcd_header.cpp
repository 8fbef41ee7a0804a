#include "io/pcd_header.hpp"

#include <cbostm/core/error.hpp>

#include "io/checked_size.hpp"
#include "io/message_text.hpp"
#include "io/read_limits.hpp"
#include "io/text_fields.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

namespace cbostm::io {
namespace {

constexpr std::array<std::string_view, 11> kKeys = {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT",
                                                     "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

bool printable(std::string_view s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\t' && c != '\r') return false;
    if (u >= 0x7f) return false;
  }
  return true;
}

std::optional<std::uint64_t> to_uint(std::string_view s) {
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<double> to_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

bool size_fits_type(char type, unsigned size) {
  if (type == 'F') return size == 4 || size == 8;
  return size == 1 || size == 2 || size == 4 || size == 8;
}

// Collects what the header says, remembering the line of each key for later messages.
class HeaderParser {
 public:
  HeaderParser(const std::string& name, const ReadLimits& limits) : name_(name), limits_(limits) {}

  [[noreturn]] void fail(int line, std::string_view key, const std::string& what) const {
    throw Error(fmt::format("{}: header line {}: {}: {}", name_, line, escaped(key, 32), what));
  }

  PcdHeader parse(std::string_view text, std::uint64_t file_size) {
    std::size_t pos = 0;
    int line_no = 0;
    while (pos < text.size()) {
      if (static_cast<std::uint64_t>(line_no) >= limits_.max_header_lines) {
        fail(line_no + 1, "header",
             "no DATA line yet: " + beyond_limit(Limit::header_lines, limits_.max_header_lines));
      }
      const std::size_t nl = text.find('\n', pos);
      // A line cut where the header limit cut the text is not judged: the limit is the error.
      if (nl == std::string_view::npos && text.size() < file_size) break;
      const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
      const std::string_view line = text.substr(pos, end - pos);
      pos = nl == std::string_view::npos ? text.size() : nl + 1;
      ++line_no;
      const std::vector<std::string_view> tok = split_fields(line);
      if (tok.empty() || tok.front().front() == '#') continue;
      if (!printable(line)) {
        fail(line_no, "header", "not a PCD header line (unreadable bytes; is this a PCD file?)");
      }
      if (key_line(tok, line_no)) {
        h_.data_offset = pos;
        h_.data_line = line_no;
        if (nl == std::string_view::npos) h_.data_offset = text.size();
        finish();
        return h_;
      }
    }
    if (text.size() < file_size) {
      fail(line_no, "DATA",
           "no DATA line in the first " + std::to_string(text.size()) +
               " bytes: the header is " + beyond_limit(Limit::header_bytes, limits_.max_header_bytes));
    }
    fail(line_no, "DATA", "the header has no DATA line");
  }

 private:
  // Handles one header line; returns true at the DATA line.
  bool key_line(const std::vector<std::string_view>& tok, int line_no) {
    const std::string_view key = tok.front();
    const std::size_t n = tok.size() - 1;
    bool known = false;
    for (const auto k : kKeys) known = known || key == k;
    if (!known) {
      fail(line_no, key,
           "unknown header key (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS "
           "or DATA)");
    }
    const std::string canonical = key == "COLUMNS" ? "FIELDS" : std::string(key);
    for (const auto& [k, l] : seen_) {
      if (k == canonical) fail(line_no, key, fmt::format("given twice (first on line {})", l));
    }
    seen_.emplace_back(canonical, line_no);
    if (canonical == "VERSION") {
      if (n != 1) fail(line_no, key, "needs one value");
      const std::string_view v = tok[1];
      if (v != "0.7" && v != ".7" && v != "0.6" && v != ".6" && v != "0.5" && v != ".5") {
        fail(line_no, key, fmt::format("unsupported version {} (expected 0.5, 0.6 or 0.7)", quote_value(v)));
      }
    } else if (canonical == "FIELDS") {
      if (n == 0) fail(line_no, key, "no field names");
      if (n > limits_.max_fields) {
        fail(line_no, key, fmt::format("{} fields is {}", n, beyond_limit(Limit::fields, limits_.max_fields)));
      }
      fields_line_ = line_no;
      for (std::size_t i = 1; i < tok.size(); ++i) {
        PcdField f;
        f.name = std::string(tok[i]);
        if (f.name != "_") {
          for (const auto& g : h_.fields) {
            if (g.name == f.name) fail(line_no, key, fmt::format("field {} appears twice", quote_value(f.name)));
          }
        }
        h_.fields.push_back(std::move(f));
      }
    } else if (canonical == "SIZE" || canonical == "TYPE" || canonical == "COUNT") {
      per_field(canonical, tok, line_no);
    } else if (canonical == "WIDTH" || canonical == "HEIGHT" || canonical == "POINTS") {
      if (n != 1) fail(line_no, key, fmt::format("needs one value, has {}", n));
      const auto v = to_uint(tok[1]);
      if (!v) fail(line_no, key, fmt::format("{} is not a non-negative integer", quote_value(tok[1])));
      if (canonical != "POINTS" && *v > std::numeric_limits<std::uint32_t>::max()) {
        fail(line_no, key, fmt::format("{} is too large", *v));
      }
      if (canonical == "WIDTH") width_ = static_cast<std::uint32_t>(*v), width_line_ = line_no;
      if (canonical == "HEIGHT") height_ = static_cast<std::uint32_t>(*v), height_line_ = line_no;
      if (canonical == "POINTS") h_.points = *v, points_line_ = line_no;
    } else if (canonical == "VIEWPOINT") {
      viewpoint(tok, line_no);
    } else if (canonical == "DATA") {
      if (n != 1) fail(line_no, key, "needs one value: ascii, binary or binary_compressed");
      if (tok[1] == "ascii") {
        h_.data = PcdData::ascii;
      } else if (tok[1] == "binary") {
        h_.data = PcdData::binary;
      } else if (tok[1] == "binary_compressed") {
        h_.data = PcdData::binary_compressed;
      } else {
        fail(line_no, key,
             fmt::format("unknown encoding {} (expected ascii, binary or binary_compressed)", quote_value(tok[1])));
      }
      return true;
    }
    return false;
  }

  void per_field(const std::string& key, const std::vector<std::string_view>& tok, int line_no) {
    const std::size_t n = tok.size() - 1;
    if (fields_line_ == 0) fail(line_no, key, "comes before FIELDS");
    if (key == "TYPE" && size_line_ == 0) fail(line_no, key, "comes before SIZE");
    if (key == "COUNT" && (size_line_ == 0 || type_line_ == 0)) fail(line_no, key, "comes before SIZE or TYPE");
    if (n != h_.fields.size()) {
      fail(line_no, key,
           fmt::format("{} entries but FIELDS (line {}) has {}", n, fields_line_, h_.fields.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      PcdField& f = h_.fields[i];
      const std::string_view t = tok[i + 1];
      if (key == "SIZE") {
        const auto v = to_uint(t);
        if (!v || (*v != 1 && *v != 2 && *v != 4 && *v != 8)) {
          fail(line_no, key,
               fmt::format("field {} has size {} (expected 1, 2, 4 or 8)", quote_value(f.name), quote_value(t)));
        }
        f.size = static_cast<unsigned>(*v);
      } else if (key == "TYPE") {
        const char c = t.size() == 1 ? static_cast<char>(std::toupper(static_cast<unsigned char>(t[0]))) : '?';
        if (c != 'I' && c != 'U' && c != 'F') {
          fail(line_no, key,
               fmt::format("field {} has type {} (expected I, U or F)", quote_value(f.name), quote_value(t)));
        }
        // Padding ("_") is skipped by every reader, so only real fields must make sense.
        if (f.name != "_" && !size_fits_type(c, f.size)) {
          fail(line_no, key,
               fmt::format("field {} is {} with SIZE {} (F needs 4 or 8; I and U need 1, 2, 4 or 8)",
                           quote_value(f.name), c, f.size));
        }
        f.type = c;
      } else {
        const auto v = to_uint(t);
        if (!v || *v == 0 || *v > 1'000'000) {
          fail(line_no, key,
               fmt::format("field {} has count {} (expected an integer from 1 to 1000000)", quote_value(f.name),
                           quote_value(t)));
        }
        f.count = static_cast<unsigned>(*v);
      }
    }
    if (key == "SIZE") size_line_ = line_no;
    if (key == "TYPE") type_line_ = line_no;
    if (key == "COUNT") count_line_ = line_no;
  }

  void viewpoint(const std::vector<std::string_view>& tok, int line_no) {
    if (tok.size() != 8) {
      fail(line_no, "VIEWPOINT",
           fmt::format("needs 7 values (tx ty tz qw qx qy qz), has {}", tok.size() - 1));
    }
    std::array<double, 7> v{};
    for (std::size_t i = 0; i < 7; ++i) {
      const auto d = to_double(tok[i + 1]);
      if (!d || !std::isfinite(*d)) {
        fail(line_no, "VIEWPOINT", fmt::format("{} is not a finite number", quote_value(tok[i + 1])));
      }
      v[i] = *d;
    }
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (q.norm() < 1e-9) fail(line_no, "VIEWPOINT", "the quaternion qw qx qy qz is zero");
    h_.viewpoint = Eigen::Isometry3d::Identity();
    h_.viewpoint.linear() = q.normalized().toRotationMatrix();
    h_.viewpoint.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  }

  // Checks that need the whole header: required keys, shape, x/y/z.
  void finish() {
    const int dl = h_.data_line;
    if (fields_line_ == 0) fail(dl, "FIELDS", "missing before DATA");
    if (size_line_ == 0) fail(dl, "SIZE", "missing before DATA");
    if (type_line_ == 0) fail(dl, "TYPE", "missing before DATA");
    if (points_line_ == 0) fail(dl, "POINTS", "missing before DATA");
    if (width_line_ == 0 && height_line_ != 0) fail(height_line_, "HEIGHT", "given without WIDTH");
    // PCD v0.5 files may leave out WIDTH/HEIGHT: then the cloud is unorganised.
    if (width_line_ == 0) width_ = static_cast<std::uint32_t>(h_.points);
    const std::uint64_t wh = std::uint64_t{width_} * height_;
    if (wh != h_.points) {
      fail(points_line_, "POINTS",
           fmt::format("{} points, but WIDTH x HEIGHT = {} x {} = {}", h_.points, width_, height_, wh));
    }
    if (h_.points == 0) {
      h_.width = 0;
      h_.height = 1;
    } else {
      h_.width = width_;
      h_.height = height_;
    }

    // Every size below comes from numbers in the file: computed with overflow checks, and
    // held to the limits before any reader allocates for them.
    std::uint64_t offset = 0;
    for (auto& f : h_.fields) {
      f.offset = static_cast<std::size_t>(offset);
      const auto next = checked_add(offset, std::uint64_t{f.size} * f.count);
      if (!next || *next > std::numeric_limits<std::size_t>::max()) {
        fail(count_line_ ? count_line_ : size_line_, count_line_ ? "COUNT" : "SIZE", "the point size overflows");
      }
      offset = *next;
    }
    h_.point_step = static_cast<std::size_t>(offset);
    if (h_.points > limits_.max_points) {
      fail(points_line_, "POINTS",
           fmt::format("{} points is {}", h_.points, beyond_limit(Limit::points, limits_.max_points)));
    }
    const auto data_bytes = checked_mul(h_.points, h_.point_step);
    if (h_.data != PcdData::ascii && (!data_bytes || *data_bytes > limits_.max_data_bytes)) {
      fail(points_line_, "POINTS",
           fmt::format("{} points of {} bytes ({} bytes) is {}", h_.points, h_.point_step,
                       data_bytes ? std::to_string(*data_bytes) : std::string("more than 2^64"),
                       beyond_limit(Limit::data_bytes, limits_.max_data_bytes)));
    }
    h_.data_bytes = data_bytes.value_or(0);

    std::vector<std::string> missing;
    std::array<std::size_t*, 3> idx = {&h_.x, &h_.y, &h_.z};
    const std::array<const char*, 3> names = {"x", "y", "z"};
    for (std::size_t a = 0; a < 3; ++a) {
      bool found = false;
      for (std::size_t i = 0; i < h_.fields.size(); ++i) {
        if (h_.fields[i].name == names[a]) *idx[a] = i, found = true;
      }
      if (!found) missing.emplace_back(names[a]);
    }
    if (!missing.empty()) {
      std::string have;
      for (const auto& f : h_.fields) have += (have.empty() ? "" : " ") + f.name;
      fail(fields_line_, "FIELDS",
           fmt::format("no x/y/z fields (missing: {}; the fields are: {})", fmt::join(missing, " "),
                       escaped(have, kQuotedMax)));
    }
    for (const std::size_t i : {h_.x, h_.y, h_.z}) {
      const PcdField& f = h_.fields[i];
      if (f.type != 'F') {
        fail(type_line_, "TYPE",
             fmt::format("field '{}' is {} {}; x, y and z must be F (float32 or float64)", f.name, f.type, f.size));
      }
      if (f.count != 1) {
        fail(count_line_, "COUNT", fmt::format("field '{}' has COUNT {}; x, y and z need COUNT 1", f.name, f.count));
      }
    }
    normal_fields();
    // PCL unpacks binary_compressed data field by field using each field's type, so a padding
    // field whose TYPE/SIZE pair PCL does not know would shift every field after it.
    if (h_.data == PcdData::binary_compressed) {
      for (const auto& f : h_.fields) {
        if (!size_fits_type(f.type, f.size)) {
          fail(type_line_, "TYPE",
               fmt::format("padding field {} is {} with SIZE {}, which PCL cannot unpack from binary_compressed "
                           "data",
                           quote_value(f.name), f.type, f.size));
        }
      }
    }
  }

  // normal_x/y/z count as normals only all together (a lone normal_x is just another field, as
  // it was before normals were read); then they must be single floats like x/y/z.
  void normal_fields() {
    const std::array<const char*, 3> names = {"normal_x", "normal_y", "normal_z"};
    std::array<std::size_t*, 3> idx = {&h_.nx, &h_.ny, &h_.nz};
    for (std::size_t a = 0; a < 3; ++a) {
      const auto it =
          std::find_if(h_.fields.begin(), h_.fields.end(), [&](const PcdField& f) { return f.name == names[a]; });
      if (it == h_.fields.end()) return;
      *idx[a] = static_cast<std::size_t>(it - h_.fields.begin());
    }
    for (const std::size_t i : {h_.nx, h_.ny, h_.nz}) {
      const PcdField& f = h_.fields[i];
      if (f.type != 'F') {
        fail(type_line_, "TYPE",
             fmt::format("field '{}' is {} {}; normal_x, normal_y and normal_z must be F (float32 or float64)", f.name,
                         f.type, f.size));
      }
      if (f.count != 1) {
        fail(count_line_, "COUNT",
             fmt::format("field '{}' has COUNT {}; normal_x, normal_y and normal_z need COUNT 1", f.name, f.count));
      }
    }
    h_.has_normals = true;
  }

  const std::string& name_;
  const ReadLimits& limits_;
  PcdHeader h_;
  std::vector<std::pair<std::string, int>> seen_;
  int fields_line_ = 0, size_line_ = 0, type_line_ = 0, count_line_ = 0;
  int width_line_ = 0, height_line_ = 0, points_line_ = 0;
  std::uint32_t width_ = 0, height_ = 1;
};

}  // namespace

std::size_t PcdHeader::values_per_point() const {
  std::size_t n = 0;
  for (const auto& f : fields) n += f.count;
  return n;
}

PcdHeader parse_pcd_header(std::string_view text, std::uint64_t file_size, const std::string& name,
                           const ReadLimits& limits) {
  return HeaderParser(name, limits).parse(text, file_size);
}

}  // namespace cbostm::io
