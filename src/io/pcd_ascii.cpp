#include "io/pcd_ascii.hpp"

#include <cbostm/core/error.hpp>

#include "io/cloud_xyz.hpp"
#include "io/message_text.hpp"
#include "io/read_limits.hpp"
#include "io/text_number.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <vector>

namespace cbostm::io {

void decode_ascii_pcd(std::string_view data, bool more_follows, const PcdHeader& h, const std::string& name,
                      Frame& frame) {
  const std::size_t limit_bytes = data.size();
  // Cut at the data limit: the last, partial line is not judged.
  if (more_follows) data = data.substr(0, data.rfind('\n') == std::string_view::npos ? 0 : data.rfind('\n') + 1);
  const std::size_t per_point = h.values_per_point();
  // The fields read: x, y, z and, when present, the normal's three; their column on a line.
  std::vector<std::size_t> wanted = {h.x, h.y, h.z};
  if (h.has_normals) wanted.insert(wanted.end(), {h.nx, h.ny, h.nz});
  std::vector<std::size_t> column(wanted.size());
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    std::size_t c = 0;
    for (std::size_t i = 0; i < wanted[k]; ++i) c += h.fields[i].count;
    column[k] = c;
  }
  // Each value takes at least two bytes (a digit and a blank or newline): no more points than
  // that are reserved, whatever POINTS claims.
  const std::uint64_t could_fit = data.size() / (2 * per_point) + 1;
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(h.points, could_fit)) * wanted.size());

  std::uint64_t seen = 0;
  int line_no = h.data_line;
  std::size_t pos = 0;
  std::vector<std::string_view> tok;
  tok.reserve(std::min<std::size_t>(per_point, 4096) + 1);
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (seen < h.points && pos < data.size()) {
    const std::size_t nl = data.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? data.size() : nl;
    const std::string_view line = data.substr(pos, end - pos);
    pos = nl == std::string_view::npos ? data.size() : nl + 1;
    ++line_no;
    tok.clear();
    std::size_t i = 0;
    // Only as many values as a point has (one more shows the line is too long).
    while (i < line.size() && tok.size() <= per_point) {
      while (i < line.size() && blank(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !blank(line[i])) ++i;
      if (i > start) tok.push_back(line.substr(start, i - start));
    }
    if (tok.empty()) continue;
    if (tok.size() != per_point) {
      throw Error(fmt::format("{}: data: line {}: {} values, expected {} (sum of COUNT)", name, line_no,
                              tok.size() > per_point ? "more than " + std::to_string(per_point)
                                                     : std::to_string(tok.size()),
                              per_point));
    }
    for (std::size_t k = 0; k < wanted.size(); ++k) {
      const PcdField& f = h.fields[wanted[k]];
      const auto v = parse_coordinate(tok[column[k]], f.size == 8);
      if (!v) {
        throw Error(fmt::format("{}: data: line {}: {} value {} is not a number", name, line_no, f.name,
                                quote_value(tok[column[k]])));
      }
      values.push_back(*v);
    }
    ++seen;
  }
  if (seen < h.points) {
    if (more_follows) {
      throw Error(fmt::format("{}: data: the first {} bytes of ascii data hold only {} of POINTS {}: the data is {}",
                              name, limit_bytes, seen, h.points, beyond_limit(Limit::data_bytes, limit_bytes)));
    }
    throw Error(fmt::format("{}: data: POINTS says {} but the ascii data has only {} point lines (file truncated?)",
                            name, h.points, seen));
  }
  const std::size_t stride = wanted.size() * sizeof(float);
  const auto* base = reinterpret_cast<const std::uint8_t*>(values.data());
  const auto column_of = [&](std::size_t k) { return CoordColumn{base + k * sizeof(float), stride, false}; };
  fill_xyz({column_of(0), column_of(1), column_of(2)}, values.size() / wanted.size(), frame.points);
  if (h.has_normals) fill_xyz({column_of(3), column_of(4), column_of(5)}, values.size() / wanted.size(), frame.normals);
}

}  // namespace cbostm::io
