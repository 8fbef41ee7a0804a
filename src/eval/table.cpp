#include "eval/table.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace cbostm::eval {

std::size_t display_width(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string percent(double fraction) { return fmt::format("{:.2f}", 100.0 * fraction); }

namespace {

std::string pad(const std::string& s, std::size_t width, bool right) {
  const std::size_t w = display_width(s);
  const std::string fill(width > w ? width - w : 0, ' ');
  return right ? fill + s : s + fill;
}

std::vector<std::size_t> widths(const Table& t) {
  std::vector<std::size_t> w(t.header.size(), 0);
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    w[c] = display_width(t.header[c]);
    for (const auto& row : t.rows) w[c] = std::max(w[c], display_width(row[c]));
  }
  return w;
}

bool right_aligned(const Table& t, std::size_t c) { return c < t.right.size() && t.right[c]; }

}  // namespace

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\' || c == '`' || c == '*' || c == '|' || c == '<' || c == '>' || c == '[' || c == ']') out += '\\';
    out += c;
  }
  return out;
}

std::string Table::text(const std::string& over_header, std::size_t over_column) const {
  const auto w = widths(*this);
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) out += "  ";
      out += pad(cells[c], w[c], right_aligned(*this, c));
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + '\n';
  };
  std::string out;
  if (!over_header.empty()) {
    std::size_t indent = 0;
    for (std::size_t c = 0; c < over_column && c < w.size(); ++c) indent += w[c] + 2;
    out += std::string(indent, ' ') + over_header + '\n';
  }
  out += line(header);
  std::size_t total = 0;
  for (std::size_t c = 0; c < w.size(); ++c) total += w[c] + (c > 0 ? 2 : 0);
  out += std::string(total, '-') + '\n';
  for (const auto& row : rows) out += line(row);
  return out;
}

std::string Table::markdown() const {
  std::string out = "|";
  for (const auto& h : header) out += " " + h + " |";
  out += "\n|";
  for (std::size_t c = 0; c < header.size(); ++c) out += right_aligned(*this, c) ? " ---: |" : " :--- |";
  out += '\n';
  for (const auto& row : rows) {
    out += "|";
    for (const auto& cell : row) out += " " + cell + " |";
    out += '\n';
  }
  return out;
}

}  // namespace cbostm::eval
