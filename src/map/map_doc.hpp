#pragma once
// A small typed document tree, so the map's export is built once and written as JSON or as YAML
// with the same keys and types.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace cbostm::map_detail {

struct Doc {
  enum class Kind { null, boolean, integer, real, text, list, map };
  Kind kind = Kind::null;
  bool b = false;
  std::int64_t i = 0;
  double d = 0.0;
  std::string s;
  std::vector<Doc> items;                           // list
  std::vector<std::pair<std::string, Doc>> entries;  // map, in insertion order

  Doc() = default;
  Doc(bool v) : kind(Kind::boolean), b(v) {}
  Doc(int v) : kind(Kind::integer), i(v) {}
  Doc(std::int64_t v) : kind(Kind::integer), i(v) {}
  Doc(std::size_t v) : kind(Kind::integer), i(static_cast<std::int64_t>(v)) {}
  Doc(double v) : kind(Kind::real), d(v) {}
  Doc(const char* v) : kind(Kind::text), s(v) {}
  Doc(std::string v) : kind(Kind::text), s(std::move(v)) {}

  [[nodiscard]] static Doc list() {
    Doc x;
    x.kind = Kind::list;
    return x;
  }
  [[nodiscard]] static Doc map() {
    Doc x;
    x.kind = Kind::map;
    return x;
  }
  Doc& add(Doc item) {
    items.push_back(std::move(item));
    return *this;
  }
  Doc& set(std::string key, Doc item) {
    entries.emplace_back(std::move(key), std::move(item));
    return *this;
  }
};

[[nodiscard]] std::string to_json(const Doc& d);
[[nodiscard]] std::string to_yaml(const Doc& d);

}  // namespace cbostm::map_detail
