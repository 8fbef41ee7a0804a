#pragma once
// Text from a file (a value, a key, a file name) quoted in an error message must keep the message
// on one line and short: control characters and bytes that are not UTF-8 are escaped as \xNN (\n,
// \r, \t by name), and a value is cut after kQuotedMax characters with "...".
#include <cstddef>
#include <string>
#include <string_view>

namespace cbostm::io {

constexpr std::size_t kQuotedMax = 80;

// `text` escaped, cut after `max_chars` characters (then "..." appended).
[[nodiscard]] std::string escaped(std::string_view text, std::size_t max_chars);

// A value from the file for a message, in single quotes: 'abc', 'aaaa...'.
[[nodiscard]] std::string quote_value(std::string_view value);

// A file name for the start of a message: escaped, never cut.
[[nodiscard]] inline std::string display_name(std::string_view name) { return escaped(name, std::string_view::npos); }

}  // namespace cbostm::io
