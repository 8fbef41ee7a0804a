#include "io/read_limits.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io/message_text.hpp"

#include <fmt/core.h>

#include <array>
#include <charconv>
#include <cstdlib>
#include <string_view>

namespace cbostm {
namespace {

struct LimitName {
  const char* member;
  const char* variable;
  const char* unit;
};

constexpr std::array<LimitName, 5> kNames = {{
    {"max_points", "CBOSTM_READ_MAX_POINTS", "points"},
    {"max_data_bytes", "CBOSTM_READ_MAX_DATA_BYTES", "bytes of data"},
    {"max_header_bytes", "CBOSTM_READ_MAX_HEADER_BYTES", "header bytes"},
    {"max_header_lines", "CBOSTM_READ_MAX_HEADER_LINES", "header lines"},
    {"max_fields", "CBOSTM_READ_MAX_FIELDS", "fields"},
}};

void from_variable(const char* variable, std::uint64_t& value) {
  const char* text = std::getenv(variable);
  if (text == nullptr) return;
  const std::string_view s(text);
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v == 0) {
    throw Error(fmt::format("environment {}: {} is not a positive integer", variable, io::quote_value(s)));
  }
  value = v;
}

}  // namespace

ReadLimits ReadLimits::from_environment() {
  ReadLimits l;
  from_variable(kNames[0].variable, l.max_points);
  from_variable(kNames[1].variable, l.max_data_bytes);
  from_variable(kNames[2].variable, l.max_header_bytes);
  from_variable(kNames[3].variable, l.max_header_lines);
  from_variable(kNames[4].variable, l.max_fields);
  return l;
}

namespace io {

std::string beyond_limit(Limit which, std::uint64_t value) {
  const LimitName& n = kNames.at(static_cast<std::size_t>(which));
  return fmt::format("more than the limit of {} {} (raise ReadLimits::{} or {})", value, n.unit, n.member,
                     n.variable);
}

}  // namespace io
}  // namespace cbostm
