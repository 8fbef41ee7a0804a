#pragma once
// Reading YAML with messages that name the file, the line and the key ("site.yaml:12: grid: ...").
// Private to the library: yaml-cpp never shows in a public header.
#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace cbostm::yaml {

// Parses a whole file; syntax errors become cbostm::Error with the line. A key that appears twice
// in one map is refused with its line and the line of the first one (yaml-cpp keeps both and
// lookups find the first, so the second would be ignored silently).
[[nodiscard]] YAML::Node load_file(const std::filesystem::path& path);

// Throws cbostm::Error naming `file`, the line and the key of the first key repeated in a map
// anywhere under `root`.
void reject_duplicate_keys(const YAML::Node& root, const std::filesystem::path& file);

// A value quoted in a message, cut to its first 80 bytes (at a UTF-8 boundary) + "…" and its size
// when longer, so that a message stays one readable line whatever the file holds.
[[nodiscard]] std::string excerpt(std::string_view value);

class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, std::string_view key, std::string_view what) const;
  [[nodiscard]] int line(const YAML::Node& node) const { return node.Mark().line + 1; }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

  // `map` must be a map holding only `allowed` keys.
  void expect_map(const YAML::Node& map, std::string_view what, std::initializer_list<std::string_view> allowed) const;
  [[nodiscard]] YAML::Node required(const YAML::Node& map, std::string_view key) const;

  [[nodiscard]] std::string string(const YAML::Node& map, std::string_view key) const;
  [[nodiscard]] double number(const YAML::Node& map, std::string_view key) const;
  [[nodiscard]] long integer(const YAML::Node& map, std::string_view key) const;
  [[nodiscard]] bool boolean(const YAML::Node& map, std::string_view key) const;  // true or false only
  [[nodiscard]] Eigen::Vector3d vec3(const YAML::Node& map, std::string_view key) const;
  [[nodiscard]] std::vector<std::string> strings(const YAML::Node& map, std::string_view key) const;

  // Conversions of a node already fetched; `key` is only for the message.
  [[nodiscard]] std::string as_string(const YAML::Node& node, std::string_view key) const;
  [[nodiscard]] double as_number(const YAML::Node& node, std::string_view key) const;
  [[nodiscard]] long as_integer(const YAML::Node& node, std::string_view key) const;

 private:
  std::filesystem::path file_;
};

}  // namespace cbostm::yaml
