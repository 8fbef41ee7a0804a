#pragma once
// A small streaming JSON writer for the CLI's --json lines, metrics.json and reports.
// Writing only; the library never needs to parse JSON.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(double d);  // non-finite numbers become null
  // With `decimals` digits after the point: a time in seconds since the epoch keeps its
  // nanoseconds, which value()'s ten significant digits would round away.
  JsonWriter& value_fixed(double d, int decimals);
  JsonWriter& value(std::int64_t i);
  JsonWriter& value(std::size_t u) { return value(static_cast<std::int64_t>(u)); }
  JsonWriter& value(int i) { return value(static_cast<std::int64_t>(i)); }
  JsonWriter& value(bool b);
  JsonWriter& null();
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  void separate();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

// The body of a JSON string for any bytes: valid UTF-8 is kept as is, quotes, backslashes and
// control characters are escaped, and each byte that is not part of valid UTF-8 (a file name or
// label in Latin-1, a truncated sequence, an overlong form, a surrogate) becomes \ufffd, so the
// output is always valid JSON.
[[nodiscard]] std::string json_escape(std::string_view s);

}  // namespace cbostm
