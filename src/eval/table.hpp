#pragma once
// A table of strings rendered either as aligned plain text (terminal) or as GitHub Markdown.
// Internal to the eval part of libcbostm.
#include <cstddef>
#include <string>
#include <vector>

namespace cbostm::eval {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as header
  std::vector<bool> right;                     // per column: right-aligned (numbers)

  // Columns padded to their widest cell, two spaces apart, a rule under the header. When
  // `over_header` is given it is printed on a line of its own above column `over_column`.
  [[nodiscard]] std::string text(const std::string& over_header = {}, std::size_t over_column = 0) const;
  // Cells are written as given: escape them with md_escape() first.
  [[nodiscard]] std::string markdown() const;
};

// Width in terminal columns, counting UTF-8 code points.
[[nodiscard]] std::size_t display_width(const std::string& s);

// Text safe inside Markdown (and its tables): characters that would start markup are escaped.
// Underscores are left alone, GitHub does not read them as emphasis inside words like open_22.5.
[[nodiscard]] std::string md_escape(const std::string& s);

// 0.94444 -> "94.44".
[[nodiscard]] std::string percent(double fraction);

}  // namespace cbostm::eval
